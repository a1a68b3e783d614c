#pragma once
// Sample statistics: the one percentile definition of the project (evaluation tables, benchmark
// figures, test tables) and the mean / median / p90 summary that 'wsr eval' prints.
//
// Percentile q of n values: sort them, x_0 ≤ … ≤ x_{n−1}, take the fractional rank h = q·(n − 1)
// and interpolate linearly between the neighbouring order statistics,
//   P(q) = x_⌊h⌋ + (h − ⌊h⌋)·(x_⌊h⌋+1 − x_⌊h⌋).
// This is numpy's default ("linear", Hyndman–Fan type 7): P(0) is the minimum, P(1) the maximum,
// and P(0.5) the usual median (the middle value, or the mean of the two middle values).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace wsr {

// The fractional rank h = q·(n − 1) of percentile q among n sorted values (0-based); q is clamped
// to [0, 1]. Shared with estimators that only know counts (e.g. a histogram).
inline double PercentileRank(std::size_t n, double q) {
  if (n == 0) return NAN;
  return std::clamp(q, 0.0, 1.0) * static_cast<double>(n - 1);
}

// Percentile q ∈ [0, 1] of values already sorted ascending; NaN when empty.
inline double PercentileOfSorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const double h = PercentileRank(sorted.size(), q);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(sorted.size() - 1, lo + 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

// Percentile q ∈ [0, 1] of 'values' (any order); NaN when empty.
inline double Percentile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return PercentileOfSorted(values, q);
}

inline double Median(std::vector<double> values) { return Percentile(std::move(values), 0.5); }

// Arithmetic mean; NaN when empty.
inline double Mean(const std::vector<double>& values) {
  if (values.empty()) return NAN;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

// The summary 'wsr eval' prints per group (of absolute errors, in their own unit).
struct SummaryStats {
  std::size_t n = 0;
  double mean = NAN;
  double median = NAN;
  double p90 = NAN;
};

inline SummaryStats Summarize(const std::vector<double>& values) {
  SummaryStats s;
  s.n = values.size();
  if (values.empty()) return s;
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  s.mean = Mean(values);
  s.median = PercentileOfSorted(sorted, 0.5);
  s.p90 = PercentileOfSorted(sorted, 0.9);
  return s;
}

}  // namespace wsr
