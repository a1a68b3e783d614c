// Near-field steering (wsr/aoa/near_field.hpp) against physical models: the plane-wave limit, the
// double-precision direct sum, and synthetic spherical waves from known points.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "wsr/aoa/bartlett_profile.hpp"
#include "wsr/aoa/fast_bartlett.hpp"
#include "wsr/aoa/near_field.hpp"
#include "wsr/aoa/peaks.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/constants.hpp"

using namespace wsr;
using namespace wsr::aoa;

namespace {

const double kKappa = TwoWayWavenumberRadPerM(ChannelCentreHz(108));

// The dataset's aperture: a semicircle of radius 0.32 m (1 m of arc) starting at the origin, with a
// few mm of height wobble when 'spatial'.
std::vector<Eigen::Vector3d> Semicircle(int n, double radius_m, bool spatial) {
  std::vector<Eigen::Vector3d> d;
  for (int t = 0; t < n; ++t) {
    const double a = kPi * t / (n - 1);
    d.emplace_back(radius_m * std::sin(a), radius_m * (1.0 - std::cos(a)), spatial ? 0.004 * std::sin(7.0 * a) : 0.0);
  }
  return d;
}

// h_t = e^{−jκ|q − d_t|}: the two-way channel of a point source q (unit amplitude), 'channels' copies
// (the slope-removed subcarriers all carry the carrier phase).
ApertureData SphericalWave(const std::vector<Eigen::Vector3d>& d, const Eigen::Vector3d& q, int channels) {
  ApertureData data;
  data.displacement_m = d;
  for (int c = 0; c < channels; ++c) {
    SubcarrierChannel ch;
    ch.wavenumber_rad_per_m = kKappa;
    for (const Eigen::Vector3d& p : d) ch.values.push_back(std::polar(1.0, -kKappa * (q - p).norm()));
    data.channels.push_back(ch);
  }
  return data;
}

Eigen::Vector3d Centroid(const std::vector<Eigen::Vector3d>& d) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (const auto& p : d) s += p;
  return s / static_cast<double>(d.size());
}

double AzimuthDeg(const Eigen::Vector3d& v) { return RadToDeg(std::atan2(v.y(), v.x())); }

}  // namespace

TEST_CASE("Near-field powers at infinite range are the plane-wave profile") {
  // s = 0 turns the spherical phase (s|D|² − 2u·D)/(√(1 − 2s u·D + s²|D|²) + 1) into −u·D exactly.
  const auto d = Semicircle(300, 0.32, true);
  ApertureData data = SphericalWave(d, Eigen::Vector3d(3.0, 2.0, 0.4), 3);
  data.channels[1].wavenumber_rad_per_m *= 1.01;  // a second wavenumber group
  for (ProfileDimension dim : {ProfileDimension::kPlanar, ProfileDimension::kSpatial}) {
    ProfileOptions options;
    options.dimension = dim;
    options.normalize_max = false;
    const AngleGrid grid{72, 6, -180.0, 180.0, 60.0, 120.0, false};
    const AoaProfile plane = ComputeProfileDirect(data, grid, options);
    std::vector<NearFieldCell> cells;
    for (int k = 0; k < plane.grid.n_polar; ++k) {
      for (int i = 0; i < plane.grid.n_azimuth; ++i) {
        cells.push_back(NearFieldCell{plane.grid.AzimuthDeg(i), plane.grid.PolarDeg(k), 0.0});
      }
    }
    const std::vector<double> direct = NearFieldPowersDirect(data, Eigen::Vector3d::Zero(), cells, options);
    const std::vector<double> fast = NearFieldPowers(data, Eigen::Vector3d::Zero(), cells, options);
    REQUIRE(direct.size() == plane.values.size());
    for (std::size_t j = 0; j < cells.size(); ++j) {
      // Double against double: rounding only. Float kernels: the fast engine's documented 1e-5.
      CHECK(direct[j] == Approx(plane.values[j]).margin(1e-9 * plane.raw_max));
      CHECK(fast[j] == Approx(plane.values[j]).margin(1e-5 * plane.raw_max));
    }
  }
}

TEST_CASE("The fast near-field powers equal the direct sum at finite ranges, on every kernel") {
  const auto d = Semicircle(500, 0.32, true);
  const ApertureData data = SphericalWave(d, Eigen::Vector3d(-2.0, 3.0, 0.5), 30);
  std::vector<NearFieldCell> cells;
  for (double s : {1.0, 0.5, 0.25, 0.1, 0.03}) {
    for (int i = 0; i < 37; ++i) cells.push_back(NearFieldCell{-180.0 + 10.0 * i, 70.0 + i % 5 * 10.0, s});
  }
  ProfileOptions options;
  options.normalize_max = false;
  const std::vector<double> direct = NearFieldPowersDirect(data, Eigen::Vector3d(0.1, 0.0, 0.0), cells, options);
  const double max = *std::max_element(direct.begin(), direct.end());
  for (const std::string& isa : AvailableFastIsas()) {
    INFO(isa);
    const std::vector<double> fast = NearFieldPowers(data, Eigen::Vector3d(0.1, 0.0, 0.0), cells, options, isa);
    for (std::size_t j = 0; j < cells.size(); ++j) CHECK(fast[j] == Approx(direct[j]).margin(1e-5 * max));
  }
}

TEST_CASE("A spherical wave from a known point gives its bearing and range from the start pose") {
  const auto d = Semicircle(900, 0.32, false);
  const Eigen::Vector3d c = Centroid(d);
  NearFieldSearch search;
  // The range grid's ratio between neighbouring ranges: the posterior median falls within one bin.
  const double q = std::pow(search.range_max_m / search.range_min_m, 1.0 / (search.range_bins - 1));
  // Directions across the semicircle's chord (along +y): there its curvature is widest.
  for (double truth_az : {30.0, -20.0, 160.0}) {
    for (double range : {2.5, 4.0}) {
      INFO("azimuth " << truth_az << " range " << range);
      const Eigen::Vector3d q_m =
          range * Eigen::Vector3d(std::cos(DegToRad(truth_az)), std::sin(DegToRad(truth_az)), 0);
      const ApertureData data = SphericalWave(d, q_m, 30);
      ProfileOptions options;
      options.dimension = ProfileDimension::kPlanar;
      const AoaProfile plane = ComputeProfile(data, FullSphereGrid(720, 1), options);
      const ProfilePeak peak = FindMaximum(plane);
      // The plane wave measures from about the centroid: the start pose sees the source this far off.
      const double parallax_deg = WrapDeg180(AzimuthDeg(q_m - c) - truth_az);
      const NearFieldEstimate est =
          FitNearField(data, Eigen::Vector3d::Zero(), c, peak.azimuth_deg, 90.0, search, options);
      REQUIRE(est.valid);
      CHECK(est.range_resolved);
      CHECK(est.range_m >= range / q);
      CHECK(est.range_m <= range * q);
      // One bin of range error moves the bearing by at most the parallax times (q − 1).
      CHECK(std::abs(WrapDeg180(est.azimuth_deg - truth_az)) <= std::abs(parallax_deg) * (q - 1.0) + 0.1);
      CHECK(std::abs(parallax_deg) > 2.0);  // so the check above tells the two origins apart
      CHECK(est.range_low_m <= range);
      CHECK(est.range_high_m >= range / q);
    }
  }
}

TEST_CASE("A far source is unresolved and keeps the plane-wave bearing") {
  const auto d = Semicircle(900, 0.32, false);
  const Eigen::Vector3d q_m = 400.0 * Eigen::Vector3d(std::cos(DegToRad(50.0)), std::sin(DegToRad(50.0)), 0.0);
  const ApertureData data = SphericalWave(d, q_m, 1);
  ProfileOptions options;
  options.dimension = ProfileDimension::kPlanar;
  const ProfilePeak peak = FindMaximum(ComputeProfile(data, FullSphereGrid(720, 1), options));
  const NearFieldEstimate est =
      FitNearField(data, Eigen::Vector3d::Zero(), Centroid(d), peak.azimuth_deg, 90.0, NearFieldSearch{}, options);
  REQUIRE(est.valid);
  CHECK_FALSE(est.range_resolved);
  // Unresolved, the bearing is taken at the posterior's mean inverse range, which for a far source
  // is the prior's over the far bins: its parallax, at most the centroid's offset across the ray
  // seen from the interval's near end, is the bias (at 400 m the true parallax is 0.05°).
  const Eigen::Vector3d c = Centroid(d);
  const Eigen::Vector3d u(std::cos(DegToRad(50.0)), std::sin(DegToRad(50.0)), 0.0);
  const double offset_m = (c - c.dot(u) * u).norm();
  CHECK(std::abs(WrapDeg180(est.azimuth_deg - 50.0)) <= RadToDeg(offset_m / est.range_low_m) + 0.1);
}

TEST_CASE("A short aperture cannot resolve a neighbour at 8 m") {
  // Curvature across a 10 cm arc at 8 m: κ·L²/(8r) ≈ 0.04 rad, far below anything measurable.
  const auto d = Semicircle(900, 0.032, false);
  const Eigen::Vector3d q_m(8.0, 0.0, 0.0);
  const ApertureData data = SphericalWave(d, q_m, 1);
  ProfileOptions options;
  options.dimension = ProfileDimension::kPlanar;
  const ProfilePeak peak = FindMaximum(ComputeProfile(data, FullSphereGrid(720, 1), options));
  const NearFieldEstimate est =
      FitNearField(data, Eigen::Vector3d::Zero(), Centroid(d), peak.azimuth_deg, 90.0, NearFieldSearch{}, options);
  CHECK_FALSE(est.range_resolved);
}

TEST_CASE("A 3D aperture gives the polar angle and range of a source above it") {
  // A helix-like aperture (the drone scenario): semicircle with 1 m of climb.
  std::vector<Eigen::Vector3d> d = Semicircle(900, 0.32, false);
  for (std::size_t t = 0; t < d.size(); ++t) d[t].z() = 1.0 * static_cast<double>(t) / (d.size() - 1);
  const Eigen::Vector3d q_m(2.0, 2.5, 1.5);
  const ApertureData data = SphericalWave(d, q_m, 30);
  ProfileOptions options;
  options.dimension = ProfileDimension::kSpatial;
  const ProfilePeak peak = FindMaximum(ComputeProfile(data, FullSphereGrid(360, 180), options));
  NearFieldSearch search;
  search.polar_step_deg = 1.0;
  const NearFieldEstimate est =
      FitNearField(data, Eigen::Vector3d::Zero(), Centroid(d), peak.azimuth_deg, peak.polar_deg, search, options);
  REQUIRE(est.valid);
  CHECK(est.range_resolved);
  const double range = q_m.norm();
  const double q = std::pow(search.range_max_m / search.range_min_m, 1.0 / (search.range_bins - 1));
  CHECK(est.range_m >= range / q);
  CHECK(est.range_m <= range * q);
  CHECK(std::abs(WrapDeg180(est.azimuth_deg - AzimuthDeg(q_m))) <= 1.0);
  const double truth_polar = RadToDeg(std::atan2(q_m.head<2>().norm(), q_m.z()));
  CHECK(std::abs(est.polar_deg - truth_polar) <= 1.5);  // the polar search's step is 1°, its fine step 0.5°
}
