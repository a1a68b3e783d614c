// Peaks, wrap-around, variance and the reference's compat rules.
#include <catch2/catch.hpp>

#include <cmath>

#include "wsr/aoa/peaks.hpp"
#include "wsr/aoa/reference_compat.hpp"

namespace {

// A planar profile with Gaussian bumps at given azimuths (deg) and heights.
wsr::aoa::AoaProfile Bumps(const std::vector<std::pair<double, double>>& bumps, double width_deg = 3.0) {
  wsr::aoa::AoaProfile p;
  p.grid = wsr::aoa::FullSphereGrid(360, 1);
  p.grid.polar_min_deg = p.grid.polar_max_deg = 90;
  p.values.assign(360, 0.0);
  for (int i = 0; i < 360; ++i) {
    const double az = p.grid.AzimuthDeg(i);
    for (auto [c, h] : bumps) {
      double d = std::abs(az - c);
      d = std::min(d, 360 - d);
      p.values[i] += h * std::exp(-0.5 * d * d / (width_deg * width_deg));
    }
  }
  return p;
}

}  // namespace

TEST_CASE("Top peaks are distinct, ordered, above K, and wrap around ±180°") {
  const auto p = Bumps({{179.0, 1.0}, {-178.0, 0.6}, {30.0, 0.7}, {-60.0, 0.3}}, 1.0);
  wsr::aoa::PeakOptions opt;
  opt.min_relative_magnitude = 0.4;
  opt.min_separation_deg = 4.0;
  const auto peaks = wsr::aoa::FindTopPeaks(p, opt);
  // 179° and −178° are 3° apart across the wrap: one peak. −60° is below 40 %.
  REQUIRE(peaks.size() == 2);
  CHECK(peaks[0].azimuth_deg == Approx(179.0));
  CHECK(peaks[1].azimuth_deg == Approx(30.0));
  CHECK(peaks[1].magnitude == Approx(0.7).margin(0.01));
  opt.min_separation_deg = 2.0;
  const auto finer = wsr::aoa::FindTopPeaks(p, opt);
  REQUIRE(finer.size() == 3);
  CHECK(finer[1].azimuth_deg == Approx(30.0));
  CHECK(finer[2].azimuth_deg == Approx(-178.0));
}

TEST_CASE("Profile variance: 0 for a delta, ~1 for a flat profile, grows with spread") {
  const auto delta = Bumps({{10.0, 1.0}}, 0.01);
  const auto narrow = Bumps({{10.0, 1.0}}, 3.0);
  const auto wide = Bumps({{10.0, 1.0}}, 30.0);
  auto flat = delta;
  std::fill(flat.values.begin(), flat.values.end(), 1.0);
  CHECK(wsr::aoa::ProfileVariance(delta, wsr::aoa::VarianceDomain::kAzimuth) < 1e-6);
  const double vn = wsr::aoa::ProfileVariance(narrow, wsr::aoa::VarianceDomain::kAzimuth);
  const double vw = wsr::aoa::ProfileVariance(wide, wsr::aoa::VarianceDomain::kAzimuth);
  // Gaussian of σ bins: second moment σ²; uniform on ±180 bins: 180²/3 → ratio 3σ²/180².
  CHECK(vn == Approx(3 * 9.0 / (180.0 * 180.0)).epsilon(0.02));
  CHECK(vw > vn);
  CHECK(wsr::aoa::ProfileVariance(flat, wsr::aoa::VarianceDomain::kAzimuth) == Approx(1.0).epsilon(1e-3));
  CHECK(wsr::aoa::RejectByVariance(0.95));
  CHECK_FALSE(wsr::aoa::RejectByVariance(0.5));
}

TEST_CASE("The reference's compat top-N has its asymmetric window and wrap bug") {
  // 360 rows; peaks at rows 2 (max), 100, 103 (too close: window [−4, 4)), 200.
  std::vector<double> v(360, 0.0);
  v[2] = 1.0;
  v[100] = 0.8;
  v[103] = 0.7;
  v[200] = 0.5;
  const auto rows = wsr::aoa::compat::TopPeakRows(v, 5, 4);
  REQUIRE(rows.size() >= 3);
  CHECK(rows[0] == 2);
  CHECK(rows[1] == 100);
  CHECK(rows[2] == 200);
  // Ties: the largest index first, as the reversed stable argsort gives.
  std::vector<double> tie(10, 0.0);
  tie[3] = tie[7] = 1.0;
  CHECK(wsr::aoa::compat::MaximumRow(tie) == 7);
  CHECK(wsr::aoa::compat::PeaksAboveThreshold(v, rows, 60) == 2);  // 1.0 and 0.8 ≥ 60 %; 0.5 not (103 was merged)
}

TEST_CASE("The reference's 2D variance has the flat-polar floor 0.498 for 180 columns") {
  // A delta in azimuth: only the polar term remains, E_k[(k−k*)²]/(E_i[D²] + E_k[(k−k*)²]).
  std::vector<double> v(360, 0.0);
  v[50] = 1.0;
  double ek = 0, ei = 0;
  for (int k = 0; k < 180; ++k) ek += (k - 179.0) * (k - 179.0) / 180;
  for (int i = 0; i < 360; ++i) {
    double d = i - 50;
    if (d > 180) d -= 360;
    if (d < -180) d += 360;
    ei += d * d / 360;
  }
  CHECK(wsr::aoa::compat::ProfileVariance(v, 180) == Approx(ek / (ei + ek)).epsilon(1e-6));
  CHECK(wsr::aoa::compat::ProfileVariance(v, 180) == Approx(0.498).margin(0.001));
  CHECK(wsr::aoa::compat::ProfileVariance(v, 90) == Approx(0.197).margin(0.001));
}
