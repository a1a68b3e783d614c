#include "wsr/aoa/bartlett_profile.hpp"

#include <algorithm>
#include <cmath>

#include "wsr/aoa/channel_compression.hpp"
#include "wsr/aoa/fast_bartlett.hpp"
#include "wsr/core/angles.hpp"

namespace wsr::aoa {
namespace {

// Combines per-channel profiles and normalizes; shared by every engine.
void Accumulate(std::vector<double>& total, const std::vector<double>& one, ChannelCombine combine, bool first) {
  if (first) {
    total = one;
    return;
  }
  for (std::size_t c = 0; c < total.size(); ++c) {
    total[c] = combine == ChannelCombine::kSum ? total[c] + one[c] : total[c] * one[c];
  }
}

}  // namespace

AngleGrid ProfileGrid(const AngleGrid& grid, ProfileDimension dimension) {
  if (dimension == ProfileDimension::kSpatial) return grid;
  AngleGrid planar = grid;
  planar.n_polar = 1;
  planar.polar_min_deg = 90.0;
  planar.polar_max_deg = 90.0;
  return planar;
}

void FinishProfile(AoaProfile& profile, bool normalize_max) {
  profile.raw_max = profile.values.empty() ? 0.0 : *std::max_element(profile.values.begin(), profile.values.end());
  if (normalize_max && profile.raw_max > 0.0) {
    const double inv = 1.0 / profile.raw_max;
    for (double& v : profile.values) v *= inv;
  }
}

AoaProfile ComputeProfileDirect(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options) {
  AoaProfile profile;
  profile.grid = ProfileGrid(grid, options.dimension);
  const int n_az = profile.grid.n_azimuth;
  const int n_pol = profile.grid.n_polar;
  const std::size_t n_packets = data.displacement_m.size();
  std::vector<double> one(static_cast<std::size_t>(n_az) * n_pol, 0.0);
  bool first = true;
  for (const SubcarrierChannel& channel : data.channels) {
    const double kappa = channel.wavenumber_rad_per_m;
    for (int k = 0; k < n_pol; ++k) {
      const double theta = DegToRad(profile.grid.PolarDeg(k));
      const double sin_t = options.dimension == ProfileDimension::kPlanar ? 1.0 : std::sin(theta);
      const double cos_t = options.dimension == ProfileDimension::kPlanar ? 0.0 : std::cos(theta);
      for (int i = 0; i < n_az; ++i) {
        const double phi = DegToRad(profile.grid.AzimuthDeg(i));
        const Eigen::Vector3d u(sin_t * std::cos(phi), sin_t * std::sin(phi), options.z_sign * cos_t);
        double re = 0.0, im = 0.0;
        for (std::size_t t = 0; t < n_packets; ++t) {
          const double phase = -kappa * data.displacement_m[t].dot(u);
          const double c = std::cos(phase), s = std::sin(phase);
          const std::complex<double>& h = channel.values[t];
          re += h.real() * c - h.imag() * s;
          im += h.real() * s + h.imag() * c;
        }
        one[static_cast<std::size_t>(k) * n_az + i] = re * re + im * im;
      }
    }
    Accumulate(profile.values, one, options.combine, first);
    first = false;
  }
  if (first) profile.values.assign(one.size(), 0.0);
  profile.channels_computed = static_cast<int>(data.channels.size());
  FinishProfile(profile, options.normalize_max);
  return profile;
}

AoaProfile ComputeProfile(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options) {
  if (CompressionApplies(data, options)) return ComputeProfileCompressed(data, grid, options);
  if (FastEngineSupports(data, grid, options)) return ComputeProfileFast(data, grid, options);
  return ComputeProfileDirect(data, grid, options);
}

}  // namespace wsr::aoa
