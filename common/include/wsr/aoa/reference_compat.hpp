#pragma once
// The published toolbox's peak and variance rules, bugs included (docs/reference-algorithm.md §9–§10),
// for compat mode only. They work on a planar profile (one value per azimuth) that the reference
// replicates over 'n_polar_ref' identical polar columns.

#include <vector>

#include "wsr/aoa/bartlett_profile.hpp"

namespace wsr::aoa::compat {

// AOA_max: the reference's descending stable argsort puts the largest flat index first among ties.
int MaximumRow(const std::vector<double>& row_values);

// Top-N azimuth rows (§9, "Top-N, planar"): asymmetric [−r, r) windows, its negative-wrap bug, strict
// greater-neighbour test. Returns row indices, the maximum first.
std::vector<int> TopPeakRows(const std::vector<double>& row_values, int max_peaks, int radius_bins);

// Number of peaks (the first included) whose magnitude reaches 'threshold_percent' of the maximum.
int PeaksAboveThreshold(const std::vector<double>& row_values, const std::vector<int>& rows, double threshold_percent);

// Profile variance (§10) of the reference's n_az × n_polar_ref grid (rows replicated), index units,
// 360-bin wrap, peak at column n_polar_ref − 1.
double ProfileVariance(const std::vector<double>& row_values, int n_polar_ref);

}  // namespace wsr::aoa::compat
