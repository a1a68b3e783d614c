#include "wsr/aoa/near_field.hpp"

#include <algorithm>
#include <cmath>

#include "wsr/core/angles.hpp"

namespace wsr::aoa {
namespace {

Eigen::Vector3d Direction(double azimuth_deg, double polar_deg, bool planar, double z_sign) {
  const double phi = DegToRad(azimuth_deg), theta = DegToRad(polar_deg);
  const double sin_t = planar ? 1.0 : std::sin(theta), cos_t = planar ? 0.0 : std::cos(theta);
  return Eigen::Vector3d(sin_t * std::cos(phi), sin_t * std::sin(phi), z_sign * cos_t);
}

// (|r·u − D| − r) without cancellation, in the units of D: (s|D|² − 2u·D) / (√(1 − 2s u·D + s²|D|²) + 1).
double PathDifference(const Eigen::Vector3d& u, double s, const Eigen::Vector3d& d) {
  const double dot = u.dot(d), dd = d.squaredNorm();
  return (s * dd - 2.0 * dot) / (std::sqrt(std::max(0.0, 1.0 - 2.0 * s * dot + s * s * dd)) + 1.0);
}

}  // namespace

std::vector<double> NearFieldPowersDirect(const ApertureData& data, const Eigen::Vector3d& origin_m,
                                          const std::vector<NearFieldCell>& cells, const ProfileOptions& options) {
  const bool planar = options.dimension == ProfileDimension::kPlanar;
  std::vector<double> powers(cells.size(), 0.0);
  std::vector<double> path(data.displacement_m.size());
  for (std::size_t j = 0; j < cells.size(); ++j) {
    const Eigen::Vector3d u = Direction(cells[j].azimuth_deg, cells[j].polar_deg, planar, options.z_sign);
    for (std::size_t t = 0; t < path.size(); ++t) {
      path[t] = PathDifference(u, cells[j].inverse_range_per_m, data.displacement_m[t] - origin_m);
    }
    bool first = true;
    for (const SubcarrierChannel& ch : data.channels) {
      std::complex<double> sum = 0.0;
      for (std::size_t t = 0; t < path.size(); ++t) {
        sum += ch.values[t] * std::polar(1.0, ch.wavenumber_rad_per_m * path[t]);
      }
      const double p = std::norm(sum);
      if (first) {
        powers[j] = p;
      } else {
        powers[j] = options.combine == ChannelCombine::kSum ? powers[j] + p : powers[j] * p;
      }
      first = false;
    }
  }
  return powers;
}

std::vector<double> NearFieldInverseRanges(const NearFieldSearch& search) {
  std::vector<double> s;
  const int n = std::max(1, search.range_bins);
  const double lo = std::max(1e-3, search.range_min_m), hi = std::max(lo, search.range_max_m);
  for (int i = 0; i < n; ++i) {
    const double r = n == 1 ? lo : lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1));
    s.push_back(1.0 / r);
  }
  s.push_back(0.0);
  return s;
}

NearFieldEstimate FitNearField(const ApertureData& data, const Eigen::Vector3d& origin_m,
                               const Eigen::Vector3d& plane_origin_m, double plane_azimuth_deg, double plane_polar_deg,
                               const NearFieldSearch& search, const ProfileOptions& options) {
  NearFieldEstimate est;
  if (data.displacement_m.empty() || data.channels.empty()) return est;
  const bool planar = options.dimension == ProfileDimension::kPlanar;
  const bool search_polar = !planar && search.polar_step_deg > 0.0;
  const Eigen::Vector3d u0 = Direction(plane_azimuth_deg, planar ? 90.0 : plane_polar_deg, planar, 1.0);
  const Eigen::Vector3d c = plane_origin_m - origin_m;
  const std::vector<double> inverse = NearFieldInverseRanges(search);

  // Coarse grid: per range, a window around the bearing the plane-wave ray predicts from the origin.
  std::vector<NearFieldCell> cells;
  std::vector<int> range_of;
  const int n_az = std::max(0, static_cast<int>(std::floor(search.azimuth_window_deg / search.azimuth_step_deg)));
  const int n_pol =
      search_polar ? std::max(0, static_cast<int>(std::floor(search.polar_window_deg / search.polar_step_deg))) : 0;
  for (std::size_t k = 0; k < inverse.size(); ++k) {
    Eigen::Vector3d p = u0;
    if (inverse[k] > 0.0) {
      const double r = 1.0 / inverse[k];
      const double b = c.dot(u0);
      const double disc = b * b - c.squaredNorm() + r * r;
      const double rho = disc >= 0.0 ? -b + std::sqrt(disc) : std::max(0.0, -b);
      p = c + rho * u0;
      if (p.norm() < 1e-9) p = u0;
    }
    const double az = RadToDeg(std::atan2(p.y(), p.x()));
    const double pol = planar ? 90.0 : RadToDeg(std::atan2(std::hypot(p.x(), p.y()), p.z()));
    for (int kp = -n_pol; kp <= n_pol; ++kp) {
      const double theta = pol + kp * search.polar_step_deg;
      if (search_polar && (theta < search.polar_min_deg - 1e-9 || theta > search.polar_max_deg + 1e-9)) continue;
      for (int i = -n_az; i <= n_az; ++i) {
        cells.push_back(NearFieldCell{WrapDeg180(az + i * search.azimuth_step_deg), theta, inverse[k]});
        range_of.push_back(static_cast<int>(k));
      }
    }
  }
  if (cells.empty()) return est;
  const std::vector<double> coarse = NearFieldPowers(data, origin_m, cells, options);
  std::vector<double> ridge(inverse.size(), -1.0), ridge_az(inverse.size(), 0.0);
  std::size_t best = 0;
  for (std::size_t j = 0; j < cells.size(); ++j) {
    const int k = range_of[j];
    if (coarse[j] > ridge[k]) {
      ridge[k] = coarse[j];
      ridge_az[k] = cells[j].azimuth_deg;
    }
    if (coarse[j] > coarse[best]) best = j;
  }

  const double top_coarse = coarse[best];
  if (!(top_coarse > 0.0)) return est;

  // Posterior over the coarse ranges: an equal prior per bin (log-uniform in r, plus r = ∞) and the
  // likelihood exp(−(1 − P)/T) of the ridge's normalized power P. The range is its median and the
  // 1σ interval its 16–84 % quantiles; the bearing is taken at its mean inverse range (the bearing
  // from the origin moves about linearly with 1/r), refined there.
  const std::size_t n_bins = inverse.size();
  std::vector<double> weight(n_bins, 0.0);
  double total = 0.0, mean_s = 0.0;
  for (std::size_t k = 0; k < n_bins; ++k) {
    weight[k] = ridge[k] >= 0.0 ? std::exp(-(1.0 - ridge[k] / top_coarse) / search.posterior_temperature) : 0.0;
    total += weight[k];
    mean_s += weight[k] * inverse[k];
  }
  mean_s /= total;
  // Bins are nearest first (ascending r, ∞ last): the q-quantile of r, interpolated in log r.
  const auto quantile = [&](double q) {
    double cum = 0.0;
    for (std::size_t k = 0; k < n_bins; ++k) {
      const double next = cum + weight[k] / total;
      if (next >= q) {
        if (inverse[k] <= 0.0) return std::numeric_limits<double>::infinity();
        if (k == 0) return 1.0 / inverse[0];
        const double f = (q - cum) / std::max(1e-300, next - cum);
        // The CDF is linear in log r between neighbouring bins.
        const double la = std::log(1.0 / inverse[k - 1]), lb = std::log(1.0 / inverse[k]);
        return std::exp(la + (lb - la) * f);
      }
      cum = next;
    }
    return std::numeric_limits<double>::infinity();
  };
  est.range_m = quantile(0.5);
  est.range_low_m = quantile(0.1587);
  est.range_high_m = quantile(0.8413);
  est.range_sigma_m = 0.5 * (est.range_high_m - est.range_low_m);
  est.range_resolved = std::isfinite(est.range_high_m) && std::isfinite(quantile(0.9772)) &&
                       est.range_high_m <= search.range_max_m &&
                       est.range_sigma_m <= search.max_relative_sigma * est.range_m;

  // The ridge's bearing at the mean inverse range (bins are in descending s), then a fine scan there.
  double az_at = ridge_az[n_bins - 1];
  double pol_at = cells[best].polar_deg;
  for (std::size_t k = 0; k + 1 < n_bins; ++k) {
    if (mean_s <= inverse[k] && mean_s >= inverse[k + 1]) {
      const double f = (inverse[k] - mean_s) / std::max(1e-300, inverse[k] - inverse[k + 1]);
      az_at = WrapDeg180(ridge_az[k] + f * WrapDeg180(ridge_az[k + 1] - ridge_az[k]));
      break;
    }
  }
  std::vector<NearFieldCell> fine;
  for (int kp = search_polar ? -2 : 0; kp <= (search_polar ? 2 : 0); ++kp) {
    const double theta = pol_at + 0.5 * kp * search.polar_step_deg;
    if (search_polar && (theta < search.polar_min_deg - 1e-9 || theta > search.polar_max_deg + 1e-9)) continue;
    for (int i = -20; i <= 20; ++i) fine.push_back(NearFieldCell{WrapDeg180(az_at + i * 0.05), theta, mean_s});
  }
  const std::vector<double> fine_power = NearFieldPowers(data, origin_m, fine, options);
  std::size_t top = 0;
  for (std::size_t j = 0; j < fine.size(); ++j) {
    if (fine_power[j] > fine_power[top]) top = j;
  }
  est.valid = fine_power[top] > 0.0;
  est.azimuth_deg = fine[top].azimuth_deg;
  est.polar_deg = planar ? 90.0 : fine[top].polar_deg;
  est.peak_power = top_coarse;
  const double top_power = top_coarse;
  for (std::size_t k = 0; k < inverse.size(); ++k) {
    est.ridge_inverse_range_per_m.push_back(inverse[k]);
    est.ridge_power.push_back(ridge[k] / top_power);
    est.ridge_azimuth_deg.push_back(ridge_az[k]);
  }
  return est;
}

}  // namespace wsr::aoa
