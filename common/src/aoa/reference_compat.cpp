#include "wsr/aoa/reference_compat.hpp"

#include <algorithm>
#include <numeric>

namespace wsr::aoa::compat {

int MaximumRow(const std::vector<double>& v) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(v.size()); ++i) {
    if (v[i] >= v[best]) best = i;  // ties: the largest index, as the reversed stable argsort gives
  }
  return best;
}

std::vector<int> TopPeakRows(const std::vector<double>& v, int max_peaks, int radius_bins) {
  const int n = static_cast<int>(v.size());
  std::vector<int> rows;
  if (n == 0) return rows;
  std::vector<bool> claimed(static_cast<std::size_t>(n), false);
  auto wrap = [n](int i, int d) {
    const int j = i + d;
    if (j < 0) return n + d;  // the reference's bug: should be n + i + d
    return j % n;
  };
  auto claim = [&](int i) {
    for (int d = -radius_bins; d < radius_bins; ++d) {
      const int j = wrap(i, d);
      if (j >= 0 && j < n) claimed[j] = true;
    }
  };
  const int top = MaximumRow(v);
  rows.push_back(top);
  claim(top);
  const double max_value = v[top];
  // Descending order of rows; among equal values the larger index first.
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (v[a] != v[b]) return v[a] > v[b];
    return a > b;
  });
  for (int i : order) {
    if (static_cast<int>(rows.size()) >= max_peaks) break;
    if (max_value > 0.0 && 100.0 * v[i] / max_value < 5e-7) continue;
    bool ok = true;
    for (int d = -radius_bins; d < radius_bins && ok; ++d) {
      const int j = wrap(i, d);
      if (j < 0 || j >= n) continue;
      if (claimed[j] || v[j] > v[i]) ok = false;
    }
    if (!ok) continue;
    rows.push_back(i);
    claim(i);
  }
  return rows;
}

int PeaksAboveThreshold(const std::vector<double>& v, const std::vector<int>& rows, double threshold_percent) {
  if (rows.empty()) return 0;
  const double max_value = v[rows[0]];
  int count = 1;
  for (std::size_t p = 1; p < rows.size(); ++p) {
    if (max_value > 0.0 && 100.0 * v[rows[p]] / max_value >= threshold_percent) ++count;
  }
  return count;
}

double ProfileVariance(const std::vector<double>& v, int n_polar_ref) {
  const int n = static_cast<int>(v.size());
  const double row_sum = std::accumulate(v.begin(), v.end(), 0.0);
  if (n == 0 || row_sum <= 0.0 || n_polar_ref < 1) return 1.0;
  // Normalized as the reference does: B(i,k) = v_i / (n_polar · Σv), so Σ B = 1.
  const int i_star = MaximumRow(v);
  const int k_star = n_polar_ref - 1;
  float s = 0.0f;  // the reference accumulates S in float32
  for (int i = 0; i < n; ++i) s += static_cast<float>(n_polar_ref * (v[i] / (n_polar_ref * row_sum)));
  auto wrap360 = [](double x) { return x > 180 ? x - 360 : (x < -180 ? x + 360 : x); };
  double num = 0.0, den = 0.0;
  const double cells = static_cast<double>(n) * n_polar_ref;
  for (int i = 0; i < n; ++i) {
    const double di = wrap360(i - i_star);
    const double b = v[i] / (n_polar_ref * row_sum);
    for (int k = 0; k < n_polar_ref; ++k) {
      const double w = di * di + static_cast<double>(k - k_star) * (k - k_star);
      num += w * b / s;
      den += w * s / cells;
    }
  }
  return den > 0.0 ? num / den : 1.0;
}

}  // namespace wsr::aoa::compat
