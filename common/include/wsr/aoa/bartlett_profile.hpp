#pragma once
// Bartlett angle-of-arrival profile of a synthetic aperture:
//   B(φ, θ) = | Σ_t h_t · exp(−j κ d_t·u(φ, θ)) |²,  u = (sinθ cosφ, sinθ sinφ, s_z·cosθ)
// with d_t the antenna displacement from the start pose (m), h_t the CFO-free channel value of
// packet t, κ = 4πf/c the two-way wavenumber, s_z = +1 (correct) or −1 (the reference's mirrored
// elevation, compat mode). With the model h_t ∝ e^{+jκ d_t·û}, B peaks at u = û: φ is the azimuth of
// the neighbour, CCW from +x of the trajectory frame.

#include <complex>
#include <vector>

#include <Eigen/Core>

#include "wsr/aoa/angle_grid.hpp"

namespace wsr::aoa {

// One channel value per packet at one wavenumber.
struct SubcarrierChannel {
  double wavenumber_rad_per_m = 0.0;         // κ
  std::vector<std::complex<double>> values;  // h_t, one per displacement
};

// The input of a profile: packet displacements and one or more channels over them.
struct ApertureData {
  std::vector<Eigen::Vector3d> displacement_m;  // d_t, relative to the start pose
  std::vector<SubcarrierChannel> channels;      // usually one (centre value); up to 30
};

enum class ProfileDimension {
  kPlanar,   // 2D: u = (cosφ, sinφ, 0); the profile has one polar row (θ = 90°)
  kSpatial,  // 3D: full u(φ, θ)
};

// How the profiles of several channels combine.
enum class ChannelCombine {
  kSum,      // incoherent sum of the per-channel profiles (robust; the default)
  kProduct,  // element-wise product (the reference's multi-subcarrier mode)
};

struct ProfileOptions {
  ProfileDimension dimension = ProfileDimension::kSpatial;
  double z_sign = 1.0;  // −1 reproduces the reference's mirrored elevation
  ChannelCombine combine = ChannelCombine::kSum;
  bool normalize_max = true;  // scale so that max B = 1 (else raw power)
  int threads = 1;            // worker threads for the fast engine (≥ 1)
  // ComputeProfile only: the largest error, as a fraction of the profile's maximum, that the
  // eigen-channel compression (channel_compression.hpp) may add to a sum of channels of one
  // wavenumber; 0 computes every channel.
  double tolerance = 0.0;
};

// values[k·n_azimuth + i] for azimuth i, polar k (φ fastest). For kPlanar n_polar is 1.
struct AoaProfile {
  AngleGrid grid;
  std::vector<double> values;
  double raw_max = 0.0;       // max of the un-normalized profile (power units of |h|²)
  int channels_computed = 0;  // channel profiles summed: the input's, or fewer eigen-channels

  double At(int i, int k) const { return values[static_cast<std::size_t>(k) * grid.n_azimuth + i]; }
};

// The grid of the profile computed over 'grid': itself in 3D, its single horizon row (θ = 90°) in 2D.
AngleGrid ProfileGrid(const AngleGrid& grid, ProfileDimension dimension);

// Straightforward double-precision direct sum over cells × packets (memory O(grid + packets)).
// This is the reference implementation that the fast engine is checked against.
AoaProfile ComputeProfileDirect(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options);

// The production entry point: the fast engine (fast_bartlett.hpp) when it supports the request,
// the direct sum otherwise; with options.tolerance > 0, a sum of channels of one wavenumber is
// computed over its leading eigen-channels (channel_compression.hpp). Every caller (CLI, services)
// uses this.
AoaProfile ComputeProfile(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options);

}  // namespace wsr::aoa
