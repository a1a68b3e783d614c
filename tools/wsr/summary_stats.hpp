#pragma once
// Summary statistics of absolute errors, as printed by 'wsr eval'.

#include <algorithm>
#include <cmath>
#include <vector>

namespace wsr::cli {

struct ErrorStats {
  std::size_t n = 0;
  double mean = NAN, median = NAN, p90 = NAN;
};

// Percentile by linear interpolation between order statistics (numpy's default).
inline double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

inline ErrorStats Stats(const std::vector<double>& abs_errors) {
  ErrorStats s;
  s.n = abs_errors.size();
  if (abs_errors.empty()) return s;
  double sum = 0;
  for (double e : abs_errors) sum += e;
  s.mean = sum / abs_errors.size();
  s.median = Percentile(abs_errors, 0.5);
  s.p90 = Percentile(abs_errors, 0.9);
  return s;
}

}  // namespace wsr::cli
