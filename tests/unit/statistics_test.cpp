// The one percentile rule against values worked out by hand from its definition: sorted x_0..x_{n−1},
// h = q·(n − 1), P(q) = x_⌊h⌋ + (h − ⌊h⌋)·(x_⌊h⌋+1 − x_⌊h⌋). (Python's
// statistics.quantiles(method="inclusive") and numpy.percentile's default give the same numbers.)
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "wsr/core/statistics.hpp"

TEST_CASE("Percentile interpolates linearly between order statistics, odd count") {
  // Sorted: 1 1 3 4 5 (n = 5, h = 4q).
  const std::vector<double> v{3, 1, 4, 1, 5};
  CHECK(wsr::Percentile(v, 0.0) == 1.0);          // h = 0: the minimum
  CHECK(wsr::Percentile(v, 0.1) == Approx(1.0));  // h = 0.4: between x0 = 1 and x1 = 1
  CHECK(wsr::Percentile(v, 0.25) == 1.0);         // h = 1: x1
  CHECK(wsr::Percentile(v, 0.5) == 3.0);          // h = 2: the middle value
  CHECK(wsr::Percentile(v, 0.6) == Approx(3.4));  // h = 2.4: 3 + 0.4·(4 − 3)
  CHECK(wsr::Percentile(v, 0.75) == 4.0);         // h = 3: x3
  CHECK(wsr::Percentile(v, 0.9) == Approx(4.6));  // h = 3.6: 4 + 0.6·(5 − 4)
  CHECK(wsr::Percentile(v, 1.0) == 5.0);          // h = 4: the maximum
  CHECK(wsr::Median(v) == 3.0);
}

TEST_CASE("Percentile interpolates linearly between order statistics, even count") {
  // Sorted: 10 20 30 40 (n = 4, h = 3q).
  const std::vector<double> v{40, 10, 30, 20};
  CHECK(wsr::Percentile(v, 0.1) == Approx(13.0));  // h = 0.3: 10 + 0.3·10
  CHECK(wsr::Percentile(v, 0.5) == Approx(25.0));  // h = 1.5: the mean of the two middle values
  CHECK(wsr::Percentile(v, 0.9) == Approx(37.0));  // h = 2.7: 30 + 0.7·10
  CHECK(wsr::Median(v) == Approx(25.0));
}

TEST_CASE("Percentile of 50 timings: p10 lies 0.9 of the way from the 5th to the 6th smallest") {
  // h = 0.1·49 = 4.9 (0-based): x4 + 0.9·(x5 − x4). With x_i = i + 1 ms that is 5.9 ms; the
  // nearest-rank rule used before took x4 = 5 ms.
  std::vector<double> v;
  for (int i = 50; i >= 1; --i) v.push_back(i);
  CHECK(wsr::Percentile(v, 0.1) == Approx(5.9));
  CHECK(wsr::Median(v) == Approx(25.5));  // h = 24.5: (25 + 26) / 2
}

TEST_CASE("Percentile edge cases: one value, q outside [0, 1], no values") {
  CHECK(wsr::Percentile({7.0}, 0.0) == 7.0);
  CHECK(wsr::Percentile({7.0}, 0.37) == 7.0);
  CHECK(wsr::Percentile({7.0}, 1.0) == 7.0);
  CHECK(wsr::Percentile({2.0, 8.0}, -0.5) == 2.0);  // clamped to q = 0
  CHECK(wsr::Percentile({2.0, 8.0}, 1.5) == 8.0);   // clamped to q = 1
  CHECK(std::isnan(wsr::Percentile({}, 0.5)));
  CHECK(std::isnan(wsr::Median({})));
  CHECK(std::isnan(wsr::Mean({})));
  CHECK(std::isnan(wsr::PercentileRank(0, 0.5)));
  CHECK(wsr::PercentileRank(11, 0.3) == Approx(3.0));
}

TEST_CASE("Summarize: count, mean, median and p90 of a sample") {
  // Sorted 1 2 3 4 100: mean 110 / 5 = 22; median x2 = 3; p90 h = 3.6: 4 + 0.6·96 = 61.6.
  const wsr::SummaryStats s = wsr::Summarize({100, 3, 1, 4, 2});
  CHECK(s.n == 5);
  CHECK(s.mean == Approx(22.0));
  CHECK(s.median == 3.0);
  CHECK(s.p90 == Approx(61.6));
  const wsr::SummaryStats empty = wsr::Summarize({});
  CHECK(empty.n == 0);
  CHECK(std::isnan(empty.mean));
  CHECK(std::isnan(empty.median));
  CHECK(std::isnan(empty.p90));
}
