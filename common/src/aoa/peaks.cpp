#include "wsr/aoa/peaks.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace wsr::aoa {
namespace {

ProfilePeak MakePeak(const AoaProfile& p, int i, int k) {
  ProfilePeak peak;
  peak.azimuth_index = i;
  peak.polar_index = k;
  peak.azimuth_deg = p.grid.AzimuthDeg(i);
  peak.polar_deg =
      p.grid.n_polar == 1 && p.grid.polar_min_deg == p.grid.polar_max_deg ? p.grid.polar_min_deg : p.grid.PolarDeg(k);
  peak.magnitude = p.At(i, k);
  return peak;
}

double WrappedAzimuthDistanceDeg(const AngleGrid& g, double a, double b) {
  double d = std::abs(a - b);
  if (g.AzimuthWraps()) d = std::min(d, 360.0 - d);
  return d;
}

// Azimuth index distance, wrapped when the grid covers the circle.
double AzimuthIndexDistance(const AngleGrid& g, int i, int center) {
  double d = i - center;
  if (g.AzimuthWraps()) {
    const double n = g.n_azimuth;
    if (d > n / 2) d -= n;
    if (d < -n / 2) d += n;
  }
  return d;
}

}  // namespace

ProfilePeak FindMaximum(const AoaProfile& profile) {
  const auto it = std::max_element(profile.values.begin(), profile.values.end());
  const std::size_t flat = static_cast<std::size_t>(it - profile.values.begin());
  const int n_az = profile.grid.n_azimuth;
  return MakePeak(profile, static_cast<int>(flat % n_az), static_cast<int>(flat / n_az));
}

std::vector<ProfilePeak> FindTopPeaks(const AoaProfile& profile, const PeakOptions& options) {
  const AngleGrid& g = profile.grid;
  const int n_az = g.n_azimuth, n_pol = g.n_polar;
  const double max_value =
      profile.values.empty() ? 0.0 : *std::max_element(profile.values.begin(), profile.values.end());
  std::vector<ProfilePeak> candidates;
  if (max_value <= 0.0) return candidates;
  const bool wraps = g.AzimuthWraps();
  for (int k = 0; k < n_pol; ++k) {
    for (int i = 0; i < n_az; ++i) {
      const double v = profile.At(i, k);
      if (v < options.min_relative_magnitude * max_value) continue;
      // Local maximum over the 8-neighbourhood; on a plateau the lowest flat index wins.
      bool is_max = true;
      for (int dk = -1; dk <= 1 && is_max; ++dk) {
        for (int di = -1; di <= 1 && is_max; ++di) {
          if (di == 0 && dk == 0) continue;
          const int kk = k + dk;
          int ii = i + di;
          if (kk < 0 || kk >= n_pol) continue;
          if (ii < 0 || ii >= n_az) {
            if (!wraps) continue;
            ii = (ii + n_az) % n_az;
          }
          const double w = profile.At(ii, kk);
          const long flat_n = static_cast<long>(kk) * n_az + ii, flat_c = static_cast<long>(k) * n_az + i;
          if (w > v || (w == v && flat_n < flat_c)) is_max = false;
        }
      }
      if (is_max) candidates.push_back(MakePeak(profile, i, k));
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const ProfilePeak& a, const ProfilePeak& b) { return a.magnitude > b.magnitude; });
  std::vector<ProfilePeak> accepted;
  for (const ProfilePeak& c : candidates) {
    if (static_cast<int>(accepted.size()) >= options.max_count) break;
    bool separated = true;
    for (const ProfilePeak& a : accepted) {
      const double daz = WrappedAzimuthDistanceDeg(g, c.azimuth_deg, a.azimuth_deg);
      const double dpol = std::abs(c.polar_deg - a.polar_deg);
      if (std::max(daz, dpol) < options.min_separation_deg) separated = false;
    }
    if (separated) accepted.push_back(c);
  }
  for (ProfilePeak& p : accepted) p.magnitude /= max_value;
  return accepted;
}

const char* ToString(VarianceDomain d) {
  switch (d) {
    case VarianceDomain::kAzimuth:
      return "azimuth";
    case VarianceDomain::kFull:
      return "full";
    case VarianceDomain::kSphere:
      return "sphere";
  }
  return "unknown";
}

double ProfileVariance(const AoaProfile& profile, VarianceDomain domain) {
  const AngleGrid& g = profile.grid;
  const int n_az = g.n_azimuth, n_pol = g.n_polar;
  if (profile.values.empty()) return 1.0;
  if (domain == VarianceDomain::kAzimuth || n_pol == 1) {
    std::vector<double> m(static_cast<std::size_t>(n_az), 0.0);
    for (int k = 0; k < n_pol; ++k) {
      for (int i = 0; i < n_az; ++i) m[i] = std::max(m[i], profile.At(i, k));
    }
    const double sum = std::accumulate(m.begin(), m.end(), 0.0);
    if (sum <= 0.0) return 1.0;
    const int center = static_cast<int>(std::max_element(m.begin(), m.end()) - m.begin());
    double moment = 0.0, uniform = 0.0;
    for (int i = 0; i < n_az; ++i) {
      const double d = AzimuthIndexDistance(g, i, center);
      moment += m[i] / sum * d * d;
      uniform += d * d / n_az;
    }
    return uniform > 0.0 ? moment / uniform : 1.0;
  }
  const double sum = std::accumulate(profile.values.begin(), profile.values.end(), 0.0);
  if (sum <= 0.0) return 1.0;
  const ProfilePeak top = FindMaximum(profile);
  double moment = 0.0, uniform = 0.0;
  const double cells = static_cast<double>(n_az) * n_pol;
  for (int k = 0; k < n_pol; ++k) {
    const double dk = k - top.polar_index;
    for (int i = 0; i < n_az; ++i) {
      const double di = AzimuthIndexDistance(g, i, top.azimuth_index);
      const double w = di * di + dk * dk;
      moment += profile.At(i, k) / sum * w;
      uniform += w / cells;
    }
  }
  return uniform > 0.0 ? moment / uniform : 1.0;
}

}  // namespace wsr::aoa
