// The Bartlett profile against the physics: a plane wave from a known direction peaks there.
#include <catch2/catch.hpp>

#include <cmath>

#include "wsr/aoa/bartlett_profile.hpp"
#include "wsr/aoa/peaks.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/constants.hpp"

namespace {

constexpr double kKappa = wsr::TwoWayWavenumberRadPerM(5.54e9);

// A helix (radius 0.3 m, rise 0.3 m) sampled at 'n' packets; channel h_t = e^{+jκ d_t·û}.
wsr::aoa::ApertureData PlaneWave(double az_deg, double polar_deg, int n, double rise_m = 0.3) {
  const double az = wsr::DegToRad(az_deg), pol = wsr::DegToRad(polar_deg);
  const Eigen::Vector3d u(std::sin(pol) * std::cos(az), std::sin(pol) * std::sin(az), std::cos(pol));
  wsr::aoa::ApertureData d;
  d.channels.resize(1);
  d.channels[0].wavenumber_rad_per_m = kKappa;
  for (int t = 0; t < n; ++t) {
    const double a = 2 * wsr::kPi * t / n;
    const Eigen::Vector3d p(0.3 * std::cos(a) - 0.3, 0.3 * std::sin(a), rise_m * t / n);
    d.displacement_m.push_back(p);
    d.channels[0].values.push_back(std::polar(1.0, kKappa * p.dot(u)));
  }
  return d;
}

}  // namespace

TEST_CASE("A 3D plane wave peaks at its azimuth and polar angle, with the correct elevation sign") {
  const auto data = PlaneWave(40.0, 70.0, 300);
  wsr::aoa::ProfileOptions opt;
  const auto p = wsr::aoa::ComputeProfileDirect(data, wsr::aoa::FullSphereGrid(), opt);
  const auto top = wsr::aoa::FindMaximum(p);
  CHECK(top.azimuth_deg == Approx(40.0).margin(1.0));
  CHECK(top.polar_deg == Approx(70.0).margin(1.0));
  CHECK(top.magnitude == Approx(1.0));
  // The reference's sign (z_sign −1) mirrors the elevation: the peak moves to 180° − 70° = 110°.
  opt.z_sign = -1;
  const auto mirrored = wsr::aoa::FindMaximum(wsr::aoa::ComputeProfileDirect(data, wsr::aoa::FullSphereGrid(), opt));
  CHECK(mirrored.polar_deg == Approx(110.0).margin(1.0));
}

TEST_CASE("Planar steering on a planar aperture finds the azimuth, one polar row") {
  const auto data = PlaneWave(-135.0, 90.0, 200, 0.0);
  wsr::aoa::ProfileOptions opt;
  opt.dimension = wsr::aoa::ProfileDimension::kPlanar;
  const auto p = wsr::aoa::ComputeProfileDirect(data, wsr::aoa::FullSphereGrid(), opt);
  CHECK(p.grid.n_polar == 1);
  CHECK(p.values.size() == 360);
  CHECK(wsr::aoa::FindMaximum(p).azimuth_deg == Approx(-135.0).margin(1.0));
}

TEST_CASE("The half-open grid has no duplicated endpoint and the compat grid has 360 by 359 steps") {
  const wsr::aoa::AngleGrid g = wsr::aoa::FullSphereGrid();
  CHECK(g.AzimuthDeg(0) == -180.0);
  CHECK(g.AzimuthDeg(359) == Approx(179.0));
  CHECK(g.AzimuthWraps());
  wsr::aoa::AngleGrid ref{360, 90, -180, 180, 0, 90, true};
  CHECK(ref.AzimuthStepDeg() == Approx(360.0 / 359.0));
  CHECK(ref.AzimuthDeg(359) == Approx(180.0));
  CHECK(ref.PolarStepDeg() == Approx(90.0 / 89.0));
  CHECK_FALSE(ref.AzimuthWraps());
}

TEST_CASE("Channel combination: sum and product of per-channel profiles") {
  auto a = PlaneWave(40, 90, 100, 0.0);
  auto b = PlaneWave(40, 90, 100, 0.0);
  wsr::aoa::ApertureData two = a;
  two.channels.push_back(b.channels[0]);
  wsr::aoa::ProfileOptions opt;
  opt.dimension = wsr::aoa::ProfileDimension::kPlanar;
  opt.normalize_max = false;
  const auto one = wsr::aoa::ComputeProfileDirect(a, wsr::aoa::FullSphereGrid(), opt);
  const auto sum = wsr::aoa::ComputeProfileDirect(two, wsr::aoa::FullSphereGrid(), opt);
  opt.combine = wsr::aoa::ChannelCombine::kProduct;
  const auto prod = wsr::aoa::ComputeProfileDirect(two, wsr::aoa::FullSphereGrid(), opt);
  for (std::size_t c = 0; c < one.values.size(); c += 37) {
    CHECK(sum.values[c] == Approx(2 * one.values[c]));
    CHECK(prod.values[c] == Approx(one.values[c] * one.values[c]));
  }
  // N unit phasors aligned at the peak: |Σ|² = N².
  CHECK(one.raw_max == Approx(100.0 * 100.0).epsilon(1e-3));
}

TEST_CASE("ComputeProfile (the engine everyone uses) agrees with the direct sum") {
  const auto data = PlaneWave(12.0, 95.0, 150);
  wsr::aoa::ProfileOptions opt;
  const auto grid = wsr::aoa::FullSphereGrid(180, 90);
  const auto direct = wsr::aoa::ComputeProfileDirect(data, grid, opt);
  const auto used = wsr::aoa::ComputeProfile(data, grid, opt);
  REQUIRE(used.values.size() == direct.values.size());
  double max_diff = 0;
  for (std::size_t c = 0; c < used.values.size(); ++c)
    max_diff = std::max(max_diff, std::abs(used.values[c] - direct.values[c]));
  CHECK(max_diff < 1e-4);
}
