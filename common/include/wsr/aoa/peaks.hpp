#pragma once
// Peaks and quality of an AOA profile: the maximum, the top-N distinct peaks (multipaths), the
// profile variance (the paper's spread metric) and the outlier decision.

#include <vector>

#include "wsr/aoa/bartlett_profile.hpp"

namespace wsr::aoa {

struct ProfilePeak {
  int azimuth_index = 0;
  int polar_index = 0;
  double azimuth_deg = 0.0;
  double polar_deg = 90.0;  // polar angle from +z; 90° for planar profiles
  double magnitude = 0.0;   // normalized profile value (max = 1)
};

struct PeakOptions {
  int max_count = 5;                    // N: at most this many peaks are reported
  double min_relative_magnitude = 0.4;  // K: a peak must reach this fraction of the maximum
  double min_separation_deg = 4.0;      // α: peaks closer than this (per axis) are one peak
};

// Global maximum (lowest flat index among exact ties).
ProfilePeak FindMaximum(const AoaProfile& profile);

// Local maxima of 'profile' over a (2r+1)×(2r+1) window (azimuth wraps when the grid wraps, polar is
// clamped), greedily accepted from the largest, each at least α from every accepted peak.
std::vector<ProfilePeak> FindTopPeaks(const AoaProfile& profile, const PeakOptions& options);

// Profile variance about the maximum (0 = a delta, ≈1 = flat): the second moment about the peak
// divided by that of a uniform profile, in grid-index units with azimuth distance wrapped.
// kAzimuth: on the azimuth marginal (max over polar per azimuth), the default for planar motion;
// kFull: over the whole (φ, θ) grid.
enum class VarianceDomain { kAzimuth, kFull, kSphere };  // kSphere: kFull of a full-sphere profile
const char* ToString(VarianceDomain d);                  // "azimuth", "full", "sphere"
double ProfileVariance(const AoaProfile& profile, VarianceDomain domain);

// Outlier decision: reject when variance ≥ τ.
inline bool RejectByVariance(double variance, double threshold = 0.9) { return variance >= threshold; }

}  // namespace wsr::aoa
