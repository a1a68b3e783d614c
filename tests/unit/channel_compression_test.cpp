// Eigen-channel compression (aoa/channel_compression.hpp) against the all-subcarrier sum: a physical
// multipath model whose rank is known, incoherent channels where the bound must hold anyway, and the
// requests it must leave alone.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>

#include "wsr/aoa/bartlett_profile.hpp"
#include "wsr/aoa/channel_compression.hpp"
#include "wsr/aoa/peaks.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/constants.hpp"

namespace {

using wsr::aoa::ApertureData;
using wsr::aoa::ProfileOptions;

constexpr double kKappa = wsr::TwoWayWavenumberRadPerM(5.54e9);
constexpr int kSubcarriers = 30;
constexpr double kSubcarrierSpacingHz = 2 * 312.5e3;  // every other 20 MHz subcarrier, as the Intel 5300 reports

struct Path {
  double azimuth_deg;
  double amplitude;
  double delay_s;  // excess delay: a phase ramp across the subcarriers
};

// A 0.3 m-radius semicircle (floor robot, z = 'rise_m' · t/n) receiving plane waves; subcarrier k of
// packet t is Σ_p α_p e^{+jκ d_t·û_p} e^{−j2π f_k τ_p} (+ complex Gaussian noise of std 'noise').
// Every subcarrier steers with the carrier's κ, as all_slope_removed does: the profile is their sum.
ApertureData Multipath(const std::vector<Path>& paths, int n, double noise, double rise_m, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise / std::sqrt(2.0));
  ApertureData d;
  d.channels.resize(kSubcarriers);
  for (auto& c : d.channels) c.wavenumber_rad_per_m = kKappa;
  for (int t = 0; t < n; ++t) {
    const double a = wsr::kPi * t / n;
    const Eigen::Vector3d p(0.3 * std::cos(a) - 0.3, 0.3 * std::sin(a), rise_m * t / n);
    d.displacement_m.push_back(p);
    for (int k = 0; k < kSubcarriers; ++k) {
      const double f_hz = (k - kSubcarriers / 2) * kSubcarrierSpacingHz;
      std::complex<double> h(gauss(rng), gauss(rng));
      for (const Path& path : paths) {
        const double az = wsr::DegToRad(path.azimuth_deg);
        const Eigen::Vector3d u(std::cos(az), std::sin(az), 0.0);
        h += path.amplitude * std::polar(1.0, kKappa * p.dot(u) - 2 * wsr::kPi * f_hz * path.delay_s);
      }
      d.channels[k].values.push_back(h);
    }
  }
  return d;
}

double MaxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// The default profile's shape: θ 65–115° (planar_free_scale), 1° cells.
wsr::aoa::AngleGrid Window() {
  wsr::aoa::AngleGrid g = wsr::aoa::FullSphereGrid(360, 180);
  g.polar_min_deg = 65;
  g.polar_max_deg = 115;
  g.n_polar = 50;
  return g;
}

// The fast engine's own float32 rounding against the double sum (fast_bartlett_test asserts 1e-5).
constexpr double kEngineRounding = 1e-5;

}  // namespace

TEST_CASE("Three noise-free paths need three eigen-channels and lose nothing") {
  // Rank: each path contributes one packets-vector times one subcarrier-vector, so HᴴH has rank 3.
  const ApertureData data = Multipath({{40, 1.0, 0}, {-70, 0.6, 30e-9}, {150, 0.4, 80e-9}}, 600, 0.0, 0.0, 1);
  const std::vector<double> energy = wsr::aoa::EigenChannelEnergies(data);
  REQUIRE(energy.size() == 30);
  CHECK(std::is_sorted(energy.rbegin(), energy.rend()));
  CHECK(energy[2] > 1e-3 * energy[0]);
  CHECK(energy[3] <= 1e-12 * energy[0]);
  // Σλ_i = ‖H‖²_F (the trace is invariant).
  double frobenius = 0.0, sum = 0.0;
  for (const auto& c : data.channels) {
    for (const auto& v : c.values) frobenius += std::norm(v);
  }
  for (double e : energy) sum += e;
  CHECK(sum == Approx(frobenius).epsilon(1e-9));

  ProfileOptions exact, compressed;
  compressed.tolerance = 1e-3;
  const auto a = wsr::aoa::ComputeProfile(data, Window(), exact);
  const auto b = wsr::aoa::ComputeProfile(data, Window(), compressed);
  CHECK(a.channels_computed == 30);
  CHECK(b.channels_computed == 3);
  CHECK(MaxAbsDiff(a.values, b.values) <= kEngineRounding);
  CHECK(b.raw_max == Approx(a.raw_max).epsilon(1e-5));
  const auto top = wsr::aoa::FindMaximum(b);
  CHECK(top.azimuth_index == wsr::aoa::FindMaximum(a).azimuth_index);
  CHECK(top.azimuth_deg == Approx(40).margin(1.0));
}

TEST_CASE("With noise every cell stays within the tolerance of the all-subcarrier profile") {
  const double tolerance = GENERATE(1e-2, 3e-3, 1e-4);
  const double rise_m = GENERATE(0.0, 0.05);  // planar (mirror rows reused) and with height
  const ApertureData data =
      Multipath({{-120, 1.0, 0}, {10, 0.7, 45e-9}, {95, 0.5, 120e-9}, {-30, 0.3, 200e-9}}, 500, 0.3, rise_m, 7);
  ProfileOptions exact, compressed;
  compressed.tolerance = tolerance;
  const auto a = wsr::aoa::ComputeProfile(data, Window(), exact);
  const auto b = wsr::aoa::ComputeProfile(data, Window(), compressed);
  INFO("tolerance " << tolerance << " rise " << rise_m << " channels " << b.channels_computed);
  // Four paths over a noise floor (SNR 13 dB per subcarrier): N·λ_noise ≈ 0.4 % of max B, so at 1 %
  // the four paths suffice (plus at most the first guess's margin of 6); below that the floor itself
  // exceeds the bound and most channels are kept.
  if (tolerance == 1e-2) CHECK(b.channels_computed <= 4 + 6);
  CHECK(MaxAbsDiff(a.values, b.values) <= tolerance + kEngineRounding);
  // Dropping channels only removes power: the raw maximum never grows.
  CHECK(b.raw_max <= a.raw_max * (1 + kEngineRounding));
}

TEST_CASE("Channel values of any magnitude give the same normalized profile and raw power in their units") {
  // The decomposition works on values scaled to a largest |h| of 1: magnitudes far from 1 give the same
  // normalized profile, the same rank, and the raw power in the input's units (factor² · that of 1).
  const ApertureData unit = Multipath({{40, 1.0, 0}, {-70, 0.6, 30e-9}}, 300, 0.05, 0.0, 11);
  ProfileOptions compressed;
  compressed.tolerance = 1e-2;
  const auto reference = wsr::aoa::ComputeProfile(unit, Window(), compressed);
  for (const double factor : {1e150, 1e-150}) {
    INFO("factor " << factor);
    ApertureData scaled = unit;
    for (auto& c : scaled.channels) {
      for (auto& v : c.values) v *= factor;
    }
    const auto p = wsr::aoa::ComputeProfile(scaled, Window(), compressed);
    CHECK(p.channels_computed == reference.channels_computed);
    CHECK(MaxAbsDiff(p.values, reference.values) <= 1e-12);
    CHECK(p.raw_max / (factor * factor) == Approx(reference.raw_max).epsilon(1e-12));
  }
}

TEST_CASE("Incoherent channels keep the bound by keeping the channels") {
  // Pure noise: no direction is coherent (max B ≪ N·λ_0), so the test N·λ_r ≤ ε·max B needs almost
  // every channel; whatever rank it picks, the bound holds.
  const ApertureData data = Multipath({}, 400, 1.0, 0.02, 3);
  ProfileOptions exact, compressed;
  compressed.tolerance = 1e-2;
  const auto a = wsr::aoa::ComputeProfile(data, Window(), exact);
  const auto b = wsr::aoa::ComputeProfile(data, Window(), compressed);
  CHECK(b.channels_computed > 20);
  CHECK(MaxAbsDiff(a.values, b.values) <= 1e-2 + kEngineRounding);
}

TEST_CASE("Products, distinct wavenumbers, one channel and tolerance 0 are computed channel by channel") {
  ApertureData data = Multipath({{40, 1.0, 0}, {-70, 0.6, 30e-9}}, 200, 0.1, 0.0, 5);
  ProfileOptions compressed;
  compressed.tolerance = 1e-2;
  CHECK(wsr::aoa::CompressionApplies(data, compressed));
  SECTION("product") {
    compressed.combine = wsr::aoa::ChannelCombine::kProduct;
    CHECK_FALSE(wsr::aoa::CompressionApplies(data, compressed));
    CHECK(wsr::aoa::ComputeProfile(data, Window(), compressed).channels_computed == 30);
  }
  SECTION("distinct wavenumbers") {
    data.channels[7].wavenumber_rad_per_m *= 1.001;
    CHECK_FALSE(wsr::aoa::CompressionApplies(data, compressed));
    CHECK(wsr::aoa::ComputeProfile(data, Window(), compressed).channels_computed == 30);
  }
  SECTION("one channel") {
    data.channels.resize(1);
    CHECK_FALSE(wsr::aoa::CompressionApplies(data, compressed));
  }
  SECTION("tolerance 0") {
    compressed.tolerance = 0.0;
    CHECK_FALSE(wsr::aoa::CompressionApplies(data, compressed));
  }
  SECTION("a non-finite value goes to the engines that reject it") {
    data.channels[3].values[10] = {std::nan(""), 0.0};
    CHECK_FALSE(wsr::aoa::CompressionApplies(data, compressed));
  }
}
