#pragma once
// Near-field (spherical-wave) Bartlett steering: the neighbour is a point j = o + r·u(φ, θ) at range
// r from a chosen origin o (in the displacement frame), and packet t is steered with the exact
// two-way path difference:
//   B(φ, θ, r) = Σ_c | Σ_t h_ct · exp(+j κ_c (|j − d_t| − |j − o|)) |²
// With the model h_t ∝ e^{−jκ|j − d_t|} it peaks at the neighbour itself, so the bearing it gives is
// the bearing from o (whatever o is) and r is the distance from o. As r → ∞ the steering becomes the
// plane wave of bartlett_profile.hpp, exp(−jκ (d_t − o)·u), whose bearing refers to the aperture's
// centroid instead: over a 1 m aperture at 4 m the two differ by several degrees.
// Cells are given by inverse range s = 1/r (0 = plane wave): the wavefront curvature, and with it
// the resolution, is uniform in s.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wsr/aoa/bartlett_profile.hpp"

namespace wsr::aoa {

struct NearFieldCell {
  double azimuth_deg = 0.0;
  double polar_deg = 90.0;  // ignored (90°) for ProfileDimension::kPlanar
  double inverse_range_per_m = 0.0;
};

// Raw Bartlett power (not normalized) of each cell, channels combined as options.combine
// (options.z_sign mirrors u_z as in the plane-wave profile). NearFieldPowers uses the fast kernels
// (float, shared sin/cos across channels, options.threads) when the phases about 'origin_m' stay
// within kFastMaxApertureTurns, the double-precision direct sum otherwise; 'isa' as for
// ComputeProfileFast.
std::vector<double> NearFieldPowers(const ApertureData& data, const Eigen::Vector3d& origin_m,
                                    const std::vector<NearFieldCell>& cells, const ProfileOptions& options,
                                    const std::string& isa = "auto");
std::vector<double> NearFieldPowersDirect(const ApertureData& data, const Eigen::Vector3d& origin_m,
                                          const std::vector<NearFieldCell>& cells, const ProfileOptions& options);

// The coarse-to-fine search around a plane-wave peak.
struct NearFieldSearch {
  // Range grid: range_bins log-spaced ranges in [range_min_m, range_max_m] plus r = ∞.
  double range_min_m = 1.0;
  double range_max_m = 30.0;
  int range_bins = 24;
  // At each range the bearing is searched around the one the plane-wave peak predicts from there
  // (the plane-wave ray from the aperture centroid, seen from the origin at that range).
  double azimuth_window_deg = 3.0;
  double azimuth_step_deg = 0.25;
  // Polar search (free aperture scale or 3D): ± this around the plane-wave peak's polar angle, within
  // [polar_min_deg, polar_max_deg]. A step of 0 keeps the polar angle fixed. Wide on purpose: a
  // plane wave fitted to a curved wavefront compensates with its scale (sinθ), so the near-field
  // peak's polar angle can lie 10–15° from the plane wave's (the whole free-scale window is searched).
  double polar_window_deg = 30.0;
  double polar_step_deg = 2.0;
  double polar_min_deg = 0.0;
  double polar_max_deg = 180.0;
  // The posterior over the range bins weighs bin k by exp(−(1 − P_k)/T), P_k the ridge's power
  // normalized to its maximum. T is an empirical calibration (the real data's errors come from
  // multipath and displacement errors, not from receiver noise): set so that the 1σ interval covers
  // the truth about as often as it should on the real data (docs/accuracy.md).
  double posterior_temperature = 0.05;
  // Resolved: the 84 % and 97.7 % quantiles are finite ranges of the grid and σ ≤ this · range.
  double max_relative_sigma = 0.5;
};

struct NearFieldEstimate {
  bool valid = false;
  double azimuth_deg = 0.0;
  double polar_deg = 90.0;
  // The posterior median (m; ∞ when the plane wave is as likely as not).
  double range_m = std::numeric_limits<double>::infinity();
  // 1σ: half the 16–84 % interval (m); the interval itself, in m (high may be ∞).
  double range_sigma_m = std::numeric_limits<double>::infinity();
  double range_low_m = 0.0;
  double range_high_m = std::numeric_limits<double>::infinity();
  // The data tell the range: the interval is finite, excludes r = ∞ and is not wider than
  // max_relative_sigma of the range.
  bool range_resolved = false;
  double peak_power = 0.0;  // raw power of the best coarse cell
  // The ridge over the coarse grid, nearest first (the last entry is r = ∞): per range, the best
  // power normalized to the maximum and the azimuth where it is reached.
  std::vector<double> ridge_inverse_range_per_m, ridge_power, ridge_azimuth_deg;
};

// Searches the near-field profile around a plane-wave peak (plane_azimuth_deg, plane_polar_deg)
// measured from 'plane_origin_m' (usually the aperture centroid) and returns the bearing and range
// from 'origin_m'. The polar angle is searched only in ProfileDimension::kSpatial.
NearFieldEstimate FitNearField(const ApertureData& data, const Eigen::Vector3d& origin_m,
                               const Eigen::Vector3d& plane_origin_m, double plane_azimuth_deg, double plane_polar_deg,
                               const NearFieldSearch& search, const ProfileOptions& options);

// The inverse ranges of the coarse grid, nearest first, ending with 0 (r = ∞).
std::vector<double> NearFieldInverseRanges(const NearFieldSearch& search);

}  // namespace wsr::aoa
