// The fast Bartlett engine against the double-precision direct sum (ComputeProfileDirect), on
// synthetic plane waves: every kernel this machine runs, one and two threads, the grid conventions
// (half-open and the reference's inclusive grid, planar and spatial, both z signs), several
// channels, odd grids, tiny and empty apertures, and the incremental builder. The physical check:
// a plane wave h_t = e^{+jκ d_t·û} peaks at û (docs/reference-algorithm.md §6). No timing here.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "wsr/aoa/fast_bartlett.hpp"
#include "wsr/aoa/peaks.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/constants.hpp"

namespace wsr {
namespace {

const double kKappa = TwoWayWavenumberRadPerM(5.54e9);

Eigen::Vector3d Direction(double azimuth_deg, double polar_deg) {
  const double az = DegToRad(azimuth_deg), pol = DegToRad(polar_deg);
  return {std::sin(pol) * std::cos(az), std::sin(pol) * std::sin(az), std::cos(pol)};
}

// The benchmark's helix: radius 0.3 m, rise 0.3 m, one turn, relative to the first pose.
std::vector<Eigen::Vector3d> Helix(int n, double radius_m = 0.3, double rise_m = 0.3) {
  std::vector<Eigen::Vector3d> d;
  for (int i = 0; i < n; ++i) {
    const double s = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
    d.emplace_back(radius_m * (std::cos(2 * kPi * s) - 1.0), radius_m * std::sin(2 * kPi * s), rise_m * s);
  }
  return d;
}

std::vector<Eigen::Vector3d> RandomAperture(int n, unsigned seed, double size_m, bool planar) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-size_m / 2, size_m / 2);
  std::vector<Eigen::Vector3d> d;
  for (int i = 0; i < n; ++i) d.emplace_back(u(rng), u(rng), planar ? 0.0 : u(rng));
  return d;
}

aoa::SubcarrierChannel PlaneWave(const std::vector<Eigen::Vector3d>& d, double kappa, const Eigen::Vector3d& u,
                                 double amplitude = 1.0, double noise = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  aoa::SubcarrierChannel ch;
  ch.wavenumber_rad_per_m = kappa;
  for (const Eigen::Vector3d& p : d) {
    ch.values.push_back(std::polar(amplitude, kappa * p.dot(u)) + noise * std::complex<double>(n01(rng), n01(rng)));
  }
  return ch;
}

double MaxAbsDiffRel(const aoa::AoaProfile& a, const aoa::AoaProfile& ref) {
  REQUIRE(a.values.size() == ref.values.size());
  const double scale = *std::max_element(ref.values.begin(), ref.values.end());
  double m = 0.0;
  for (std::size_t i = 0; i < a.values.size(); ++i) m = std::max(m, std::abs(a.values[i] - ref.values[i]));
  return scale > 0.0 ? m / scale : m;
}

std::vector<int> Threads() { return {1, 2}; }

// The fast engine against the double direct sum, per channel power, relative to its maximum. The hot
// loops' sin/cos are within e = 7.9e-6 of e^{jα} (fast_bartlett_kernel_impl.hpp), so a channel's power
// |Σ g P|² moves by ≤ (2e + e²)(Σ|g|)², 1.6e-5 of a plane wave's maximum; the float32 rounding of the
// phases and sums adds ≤ 1e-5 on these tests' apertures (the whole bound while the sin/cos were exact
// to float).
constexpr double kSinCosPowerError = 1.6e-5;
constexpr double kEngineTolerance = kSinCosPowerError + 1e-5;

// Every kernel and thread count against the direct sum: kEngineTolerance of the maximum, the same
// maximum cell, the same top peaks, the same grid and raw maximum.
void CheckAgainstDirect(const aoa::ApertureData& data, const aoa::AngleGrid& grid, aoa::ProfileOptions options,
                        double tolerance = kEngineTolerance) {
  REQUIRE(aoa::FastEngineSupports(data, grid, options));
  const aoa::AoaProfile ref = aoa::ComputeProfileDirect(data, grid, options);
  const aoa::ProfilePeak ref_max = aoa::FindMaximum(ref);
  const std::vector<aoa::ProfilePeak> ref_peaks = aoa::FindTopPeaks(ref, aoa::PeakOptions{});
  for (const std::string& isa : aoa::AvailableFastIsas()) {
    for (int threads : Threads()) {
      options.threads = threads;
      INFO("isa " << isa << ", threads " << threads);
      const aoa::AoaProfile fast = aoa::ComputeProfileFast(data, grid, options, isa);
      REQUIRE(fast.grid.n_azimuth == ref.grid.n_azimuth);
      REQUIRE(fast.grid.n_polar == ref.grid.n_polar);
      CHECK(fast.grid.PolarDeg(0) == ref.grid.PolarDeg(0));
      CHECK(MaxAbsDiffRel(fast, ref) <= tolerance);
      CHECK(fast.raw_max == Approx(ref.raw_max).epsilon(tolerance).margin(1e-300));
      const aoa::ProfilePeak fast_max = aoa::FindMaximum(fast);
      CHECK(fast_max.azimuth_index == ref_max.azimuth_index);
      CHECK(fast_max.polar_index == ref_max.polar_index);
      const std::vector<aoa::ProfilePeak> fast_peaks = aoa::FindTopPeaks(fast, aoa::PeakOptions{});
      REQUIRE(fast_peaks.size() == ref_peaks.size());
      for (std::size_t p = 0; p < ref_peaks.size(); ++p) {
        CHECK(fast_peaks[p].azimuth_index == ref_peaks[p].azimuth_index);
        CHECK(fast_peaks[p].polar_index == ref_peaks[p].polar_index);
      }
    }
  }
}

// Channels sharing one wavenumber per run: runs[i] channels at kappas[i], each its own plane wave
// amplitude, phase and noise (as after the delay slope is removed: one κ, different values).
void AddChannelRuns(aoa::ApertureData& data, const std::vector<double>& kappas, const std::vector<int>& runs,
                    const Eigen::Vector3d& u) {
  for (std::size_t i = 0; i < runs.size(); ++i) {
    for (int r = 0; r < runs[i]; ++r) {
      const int s = static_cast<int>(data.channels.size());
      aoa::SubcarrierChannel ch = PlaneWave(data.displacement_m, kappas[i], u, 1.0 + 0.1 * (s % 7), 0.2, 50 + s);
      for (std::complex<double>& h : ch.values) h *= std::polar(1.0, 0.37 * s);
      data.channels.push_back(std::move(ch));
    }
  }
}

// The fast profile of several channels is bitwise the combination, in channel order, of the fast
// profiles of each channel alone (the single-channel path has no sharing): sharing sin/cos across
// channels of one wavenumber changes no rounding.
void CheckEqualsPerChannel(const aoa::ApertureData& data, const aoa::AngleGrid& grid, aoa::ProfileOptions options) {
  options.normalize_max = false;
  for (const std::string& isa : aoa::AvailableFastIsas()) {
    INFO("isa " << isa);
    std::vector<double> combined;
    for (std::size_t c = 0; c < data.channels.size(); ++c) {
      const aoa::AoaProfile one =
          aoa::ComputeProfileFast(aoa::ApertureData{data.displacement_m, {data.channels[c]}}, grid, options, isa);
      if (c == 0) {
        combined = one.values;
        continue;
      }
      for (std::size_t i = 0; i < combined.size(); ++i) {
        if (options.combine == aoa::ChannelCombine::kSum) {
          combined[i] += one.values[i];
        } else {
          combined[i] *= one.values[i];
        }
      }
    }
    for (int threads : Threads()) {
      options.threads = threads;
      CHECK(aoa::ComputeProfileFast(data, grid, options, isa).values == combined);
    }
  }
}

// The row of 180° − θ_k in the grid, or −1.
int MirrorRow(const aoa::AngleGrid& g, int k) {
  for (int m = 0; m < g.n_polar; ++m) {
    if (m != k && std::abs(g.PolarDeg(m) - (180.0 - g.PolarDeg(k))) < 1e-9) return m;
  }
  return -1;
}

// A planar aperture in 3D: B(θ) = B(180° − θ). The fast engine computes both rows from the same sums
// (bitwise equal rows) and its maximum is the lower row of the pair; the direct sum breaks the tie by
// rounding noise, so its maximum may be either row.
void CheckPlanarSpatial(const aoa::AoaProfile& fast, const aoa::AoaProfile& ref, double tolerance = kEngineTolerance) {
  const aoa::AngleGrid& g = fast.grid;
  REQUIRE(fast.values.size() == ref.values.size());
  CHECK(MaxAbsDiffRel(fast, ref) <= tolerance);
  for (int k = 0; k < g.n_polar; ++k) {
    const int m = MirrorRow(g, k);
    if (m < 0) continue;
    INFO("rows " << k << ", " << m);
    CHECK(std::equal(fast.values.begin() + static_cast<long>(k) * g.n_azimuth,
                     fast.values.begin() + static_cast<long>(k + 1) * g.n_azimuth,
                     fast.values.begin() + static_cast<long>(m) * g.n_azimuth));
  }
  const aoa::ProfilePeak fast_max = aoa::FindMaximum(fast), ref_max = aoa::FindMaximum(ref);
  CHECK(fast_max.azimuth_index == ref_max.azimuth_index);
  const int ref_mirror = MirrorRow(g, ref_max.polar_index);
  CHECK(fast_max.polar_index == (ref_mirror >= 0 ? std::min(ref_max.polar_index, ref_mirror) : ref_max.polar_index));
}

// A product of n channel powers carries n relative errors, each the sin/cos bound plus a float32
// rounding (1–2.5·10⁻⁶ each, measured): the bound grows with n.
double Tolerance(aoa::ChannelCombine combine, std::size_t n_channels) {
  return combine == aoa::ChannelCombine::kProduct
             ? std::max(kEngineTolerance, (kSinCosPowerError + 4e-6) * static_cast<double>(n_channels))
             : kEngineTolerance;
}

// The default bearing profile's grid: 360/5 azimuths, polar window 65..115° (mirror rows 66..114°).
aoa::AngleGrid PlanarFreeScaleGrid() { return aoa::AngleGrid{72, 50, -180.0, 180.0, 65.0, 115.0, false}; }

TEST_CASE("fast engine: the portable kernel is always available, auto is one of the list") {
  const std::vector<std::string> isas = aoa::AvailableFastIsas();
  REQUIRE(!isas.empty());
  CHECK(isas.front() == "portable");
  CHECK(std::find(isas.begin(), isas.end(), aoa::ActiveFastIsa()) != isas.end());
  // CI forces a kernel with WSR_AOA_ISA; when it names one this CPU runs, auto must use it.
  const char* env = std::getenv("WSR_AOA_ISA");
  if (env != nullptr && std::find(isas.begin(), isas.end(), std::string(env)) != isas.end()) {
    CHECK(aoa::ActiveFastIsa() == env);
  }
  aoa::ApertureData data;
  CHECK_THROWS_AS(aoa::ComputeProfileFast(data, aoa::FullSphereGrid(8, 4), aoa::ProfileOptions{}, "sse9"),
                  std::invalid_argument);
}

TEST_CASE("fast engine: helix, full sphere 360x180, both z signs, peak at the simulated direction") {
  aoa::ApertureData data;
  data.displacement_m = Helix(220);
  data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(40.0, 70.0)));
  for (double z_sign : {1.0, -1.0}) {
    INFO("z_sign " << z_sign);
    aoa::ProfileOptions options;
    options.z_sign = z_sign;
    CheckAgainstDirect(data, aoa::FullSphereGrid(), options);
    const aoa::ProfilePeak top = aoa::FindMaximum(aoa::ComputeProfileFast(data, aoa::FullSphereGrid(), options));
    CHECK(top.azimuth_deg == Approx(40.0).margin(1e-9));
    // s_z = −1 mirrors the elevation (the reference's quirk, docs/reference-algorithm.md §6).
    CHECK(top.polar_deg == Approx(z_sign > 0 ? 70.0 : 110.0).margin(1e-9));
  }
}

TEST_CASE("fast engine: random 3D apertures and directions, noisy channels") {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    INFO("seed " << seed);
    std::mt19937 rng(seed * 7919u);
    std::uniform_real_distribution<double> az(-180.0, 180.0), pol(5.0, 175.0);
    aoa::ApertureData data;
    data.displacement_m = RandomAperture(150 + 37 * static_cast<int>(seed), seed, 0.6, false);
    data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(az(rng), pol(rng)), 0.01, 0.003, seed));
    CheckAgainstDirect(data, aoa::FullSphereGrid(120, 60), aoa::ProfileOptions{});
  }
}

TEST_CASE("fast engine: planar dimension (2D) on a planar aperture, peak at the azimuth") {
  aoa::ApertureData data;
  data.displacement_m = Helix(300, 0.3, 0.0);
  data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(-125.0, 90.0)));
  aoa::ProfileOptions options;
  options.dimension = aoa::ProfileDimension::kPlanar;
  CheckAgainstDirect(data, aoa::FullSphereGrid(), options);
  const aoa::AoaProfile fast = aoa::ComputeProfileFast(data, aoa::FullSphereGrid(), options);
  CHECK(fast.grid.n_polar == 1);
  CHECK(aoa::FindMaximum(fast).azimuth_deg == Approx(-125.0).margin(1e-9));
  // 2D of a 3D aperture too (the z term is dropped by definition).
  data.displacement_m = RandomAperture(200, 11, 0.5, false);
  data.channels[0] = PlaneWave(data.displacement_m, kKappa, Direction(33.0, 80.0));
  CheckAgainstDirect(data, aoa::FullSphereGrid(720, 360), options);
}

TEST_CASE("fast engine: the reference's inclusive (compat) grid, no azimuth partners") {
  aoa::ApertureData data;
  data.displacement_m = Helix(200);
  data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(-36.6, 111.0)));
  aoa::AngleGrid compat{360, 180, -180.0, 180.0, 0.0, 180.0, true};
  aoa::ProfileOptions options;
  options.z_sign = -1.0;
  CheckAgainstDirect(data, compat, options);
  options.dimension = aoa::ProfileDimension::kPlanar;
  CheckAgainstDirect(data, compat, options);
  // 360×90 over 0..90 (the reference's other 3D grid): no polar mirrors inside the grid.
  CheckAgainstDirect(data, aoa::AngleGrid{360, 90, -180.0, 180.0, 0.0, 90.0, true}, aoa::ProfileOptions{});
}

TEST_CASE("fast engine: several channels combined by sum and by product") {
  aoa::ApertureData data;
  data.displacement_m = Helix(160);
  const Eigen::Vector3d u = Direction(75.0, 60.0);
  for (int s = 0; s < 5; ++s) {
    const double f = 5.54e9 + SubcarrierOffsetHz(s * 6);
    data.channels.push_back(PlaneWave(data.displacement_m, TwoWayWavenumberRadPerM(f), u, 1.0 + 0.3 * s, 0.05, s + 1));
  }
  for (aoa::ChannelCombine combine : {aoa::ChannelCombine::kSum, aoa::ChannelCombine::kProduct}) {
    aoa::ProfileOptions options;
    options.combine = combine;
    CheckAgainstDirect(data, aoa::FullSphereGrid(90, 45), options);
    options.dimension = aoa::ProfileDimension::kPlanar;
    CheckAgainstDirect(data, aoa::FullSphereGrid(), options);
  }
}

TEST_CASE("fast engine: channels of one wavenumber (1, 3, 5, 30, 31), sum and product, 3D aperture") {
  const Eigen::Vector3d u = Direction(-50.0, 75.0);
  for (int n_channels : {1, 3, 5, 30, 31}) {
    INFO(n_channels << " channels");
    aoa::ApertureData data;
    data.displacement_m = RandomAperture(130 + n_channels, 20 + n_channels, 0.5, false);
    AddChannelRuns(data, {kKappa}, {n_channels}, u);
    for (aoa::ChannelCombine combine : {aoa::ChannelCombine::kSum, aoa::ChannelCombine::kProduct}) {
      INFO("combine " << static_cast<int>(combine));
      aoa::ProfileOptions options;
      options.combine = combine;
      const aoa::AngleGrid grid = aoa::FullSphereGrid(48, 24);
      CheckAgainstDirect(data, grid, options, Tolerance(combine, data.channels.size()));
      CheckEqualsPerChannel(data, grid, options);
      CheckEqualsPerChannel(data, PlanarFreeScaleGrid(), options);
      options.dimension = aoa::ProfileDimension::kPlanar;
      CheckEqualsPerChannel(data, aoa::FullSphereGrid(90, 1), options);
    }
  }
  // The default profile's shape: 30 channels, planar-free-scale window, against the direct sum.
  aoa::ApertureData data;
  data.displacement_m = RandomAperture(160, 7, 0.6, false);
  for (Eigen::Vector3d& p : data.displacement_m) p.z() *= 0.02;  // a few mm of height, as mocap on a floor robot
  AddChannelRuns(data, {kKappa}, {30}, u);
  CheckAgainstDirect(data, PlanarFreeScaleGrid(), aoa::ProfileOptions{});
}

TEST_CASE("fast engine: runs of equal wavenumbers interleaved with distinct ones") {
  const double k1 = TwoWayWavenumberRadPerM(5.54e9 + SubcarrierOffsetHz(3));
  const double k2 = TwoWayWavenumberRadPerM(5.54e9 + SubcarrierOffsetHz(20));
  const double k3 = TwoWayWavenumberRadPerM(5.54e9 + SubcarrierOffsetHz(29));
  // κ0 returns after other runs: a new group (only consecutive channels are grouped).
  const std::vector<double> kappas{kKappa, k1, k2, kKappa, k3, k1};
  const std::vector<int> runs{3, 1, 4, 2, 7, 1};
  for (bool planar : {false, true}) {
    INFO("planar aperture " << planar);
    aoa::ApertureData data;
    data.displacement_m = RandomAperture(140, planar ? 3 : 4, 0.5, planar);
    AddChannelRuns(data, kappas, runs, Direction(120.0, 80.0));
    for (aoa::ChannelCombine combine : {aoa::ChannelCombine::kSum, aoa::ChannelCombine::kProduct}) {
      INFO("combine " << static_cast<int>(combine));
      aoa::ProfileOptions options;
      options.combine = combine;
      const aoa::AngleGrid grid = aoa::FullSphereGrid(60, 30);
      if (planar) {
        const aoa::AoaProfile ref = aoa::ComputeProfileDirect(data, grid, options);
        for (const std::string& isa : aoa::AvailableFastIsas()) {
          INFO("isa " << isa);
          CheckPlanarSpatial(aoa::ComputeProfileFast(data, grid, options, isa), ref,
                             Tolerance(combine, data.channels.size()));
        }
      } else {
        CheckAgainstDirect(data, grid, options, Tolerance(combine, data.channels.size()));
      }
      CheckEqualsPerChannel(data, grid, options);
      CheckEqualsPerChannel(data, PlanarFreeScaleGrid(), options);
    }
  }
}

// Channels of distinct wavenumber that step by one or two units Δκ (a "ladder": κ_k = κ_a + m_k·Δκ)
// take the row_ladder kernel, which rotates one channel's phasors into the next instead of a sin/cos
// each. Its rounding is bounded at Ladder in fast_bartlett.cpp: per channel within (2ε + ε²) of that
// channel's maximum power, ε ≤ 2.9·10⁻⁵ (a plane wave of unit values), so 5.8·10⁻⁵ for a sum; the
// relative errors of a product of K channels add, K times that.
constexpr double kLadderTolerance = 5.8e-5;

double LadderTolerance(aoa::ChannelCombine combine, std::size_t n_channels) {
  return combine == aoa::ChannelCombine::kProduct ? kLadderTolerance * static_cast<double>(n_channels)
                                                  : kLadderTolerance;
}

// One plane wave per wavenumber, each with its own amplitude, phase offset and noise.
void AddDistinctChannels(aoa::ApertureData& data, const std::vector<double>& kappas, const Eigen::Vector3d& u) {
  for (double kappa : kappas) {
    const int s = static_cast<int>(data.channels.size());
    aoa::SubcarrierChannel ch = PlaneWave(data.displacement_m, kappa, u, 1.0 + 0.1 * (s % 7), 0.2, 80 + s);
    for (std::complex<double>& h : ch.values) h *= std::polar(1.0, 0.61 * s);
    data.channels.push_back(std::move(ch));
  }
}

// The Intel 5300's 30 reported subcarriers at their true frequencies (subcarriers: all_true_frequency).
std::vector<double> Ht20Kappas(double centre_hz) {
  std::vector<double> kappas;
  for (int s = 0; s < kNumSubcarriers; ++s)
    kappas.push_back(TwoWayWavenumberRadPerM(centre_hz + SubcarrierOffsetHz(s)));
  return kappas;
}

// A ladder aperture against the direct sum, by sum and by product, within the ladder's bound: on 'grid'
// (planar apertures: ComputeProfileFast per ISA against the direct profile, as CheckPlanarSpatial does;
// else CheckAgainstDirect, and also on the free-scale window when 'with_free_scale'), then 2D.
void CheckLadderAgainstDirect(const aoa::ApertureData& data, bool planar, const aoa::AngleGrid& grid,
                              bool with_free_scale) {
  for (aoa::ChannelCombine combine : {aoa::ChannelCombine::kSum, aoa::ChannelCombine::kProduct}) {
    INFO("combine " << static_cast<int>(combine));
    aoa::ProfileOptions options;
    options.combine = combine;
    const double tolerance = LadderTolerance(combine, data.channels.size());
    if (planar) {
      const aoa::AoaProfile ref = aoa::ComputeProfileDirect(data, grid, options);
      for (const std::string& isa : aoa::AvailableFastIsas()) {
        INFO("isa " << isa);
        CheckPlanarSpatial(aoa::ComputeProfileFast(data, grid, options, isa), ref, tolerance);
      }
    } else {
      CheckAgainstDirect(data, grid, options, tolerance);
      if (with_free_scale) CheckAgainstDirect(data, PlanarFreeScaleGrid(), options, tolerance);
    }
    options.dimension = aoa::ProfileDimension::kPlanar;
    CheckAgainstDirect(data, aoa::FullSphereGrid(), options, tolerance);
  }
}

TEST_CASE("fast engine: the 30 subcarriers at their true frequencies (a ladder), 3D and planar apertures") {
  for (unsigned seed : {1u, 2u}) {
    for (bool planar : {false, true}) {
      INFO("seed " << seed << ", planar aperture " << planar);
      aoa::ApertureData data;
      data.displacement_m = RandomAperture(150 + 20 * static_cast<int>(seed), 40 + seed, 0.6, planar);
      AddDistinctChannels(data, Ht20Kappas(5.54e9), Direction(-35.0 + 70.0 * seed, 70.0));
      CheckLadderAgainstDirect(data, planar, aoa::FullSphereGrid(48, 24), /*with_free_scale=*/true);
    }
  }
}

TEST_CASE("fast engine: ladders of any unit, descending, with gaps, and broken by equal wavenumbers") {
  // Δκ of 1 MHz: steps −1, −2, −1, a gap of 7 units (an anchor), −2, +1, +2; then two channels of one κ
  // (a group, not a ladder), then a ladder of 5 at 2.5 MHz, then a lone channel.
  const double unit_hz = 1e6;
  std::vector<double> offsets_hz;
  for (int m : {0, -1, -3, -4, -11, -13, -12, -10}) offsets_hz.push_back(m * unit_hz);
  offsets_hz.push_back(3e6);
  offsets_hz.push_back(3e6);
  for (int m : {0, 1, 2, 4, 5}) offsets_hz.push_back(-20e6 + m * 2.5e6);
  offsets_hz.push_back(7.77e6);
  std::vector<double> kappas;
  for (double f : offsets_hz) kappas.push_back(TwoWayWavenumberRadPerM(5.18e9 + f));
  for (bool planar : {false, true}) {
    INFO("planar aperture " << planar);
    aoa::ApertureData data;
    data.displacement_m = RandomAperture(130, planar ? 61 : 62, 0.5, planar);
    AddDistinctChannels(data, kappas, Direction(100.0, 75.0));
    CheckLadderAgainstDirect(data, planar, aoa::FullSphereGrid(60, 30), /*with_free_scale=*/false);
  }
}

// Distinct wavenumbers that form no ladder (no integer ratio of their steps) keep the single-channel
// kernel: the profile is bitwise the per-channel combination.
TEST_CASE("fast engine: distinct wavenumbers without a common step are computed channel by channel") {
  std::vector<double> kappas;
  for (double f : {0.0, 1.0e6, 2.7e6, 3.1e6, 5.3e6}) kappas.push_back(TwoWayWavenumberRadPerM(5.54e9 + f));
  aoa::ApertureData data;
  data.displacement_m = RandomAperture(120, 71, 0.5, false);
  AddDistinctChannels(data, kappas, Direction(20.0, 100.0));
  for (aoa::ChannelCombine combine : {aoa::ChannelCombine::kSum, aoa::ChannelCombine::kProduct}) {
    aoa::ProfileOptions options;
    options.combine = combine;
    CheckEqualsPerChannel(data, aoa::FullSphereGrid(48, 24), options);
  }
}

TEST_CASE("fast engine: planar aperture in 3D, the mirror rows reuse the row's sums exactly") {
  for (int n_channels : {1, 5, 30}) {
    INFO(n_channels << " channels");
    aoa::ApertureData data;
    data.displacement_m = Helix(200, 0.3, 0.0);
    for (Eigen::Vector3d& p : data.displacement_m) p.z() = 0.5;  // any constant height is planar
    AddChannelRuns(data, {kKappa}, {n_channels}, Direction(40.0, 70.0));
    for (aoa::ChannelCombine combine : {aoa::ChannelCombine::kSum, aoa::ChannelCombine::kProduct}) {
      aoa::ProfileOptions options;
      options.combine = combine;
      for (const aoa::AngleGrid& grid : {aoa::FullSphereGrid(72, 36), PlanarFreeScaleGrid()}) {
        const aoa::AoaProfile ref = aoa::ComputeProfileDirect(data, grid, options);
        for (const std::string& isa : aoa::AvailableFastIsas()) {
          for (int threads : Threads()) {
            INFO("isa " << isa << ", threads " << threads << ", combine " << static_cast<int>(combine));
            options.threads = threads;
            const aoa::AoaProfile fast = aoa::ComputeProfileFast(data, grid, options, isa);
            CheckPlanarSpatial(fast, ref, Tolerance(combine, data.channels.size()));
            CHECK(aoa::FindMaximum(fast).polar_deg == Approx(70.0).margin(1e-9));
            // Two more packets of value 0 at heights ±2⁻⁷ m (the same box centre, exactly) make the
            // aperture non-planar: the mirror rows are then summed on their own, and give the same bits.
            aoa::ApertureData lifted = data;
            for (double dz : {0.0078125, -0.0078125}) {
              lifted.displacement_m.push_back(data.displacement_m[17] + Eigen::Vector3d(0.0, 0.0, dz));
              for (aoa::SubcarrierChannel& ch : lifted.channels) ch.values.emplace_back(0.0, 0.0);
            }
            CHECK(aoa::ComputeProfileFast(lifted, grid, options, isa).values == fast.values);
          }
        }
      }
    }
  }
}

TEST_CASE("fast engine: heights at rounding-noise level are planar, a nanometre is not") {
  aoa::ApertureData data;
  data.displacement_m = Helix(180, 0.3, 0.0);
  AddChannelRuns(data, {kKappa}, {6}, Direction(-20.0, 100.0));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const aoa::AngleGrid grid = PlanarFreeScaleGrid();
  const auto rows_mirrored = [&grid](const aoa::AoaProfile& p) {
    for (int k = 0; k < grid.n_polar; ++k) {
      const int m = MirrorRow(grid, k);
      if (m < 0) continue;
      for (int i = 0; i < grid.n_azimuth; ++i) {
        if (p.values[static_cast<std::size_t>(k) * grid.n_azimuth + i] !=
            p.values[static_cast<std::size_t>(m) * grid.n_azimuth + i]) {
          return false;
        }
      }
    }
    return true;
  };
  // ~1e-17 m: what rotating a 6 cm antenna offset about z leaves in a floor robot's heights.
  aoa::ApertureData noisy = data;
  for (Eigen::Vector3d& p : noisy.displacement_m) p.z() = 1e-17 * u(rng);
  // 1 nm: a real (if tiny) height, summed with its own mirror rows.
  aoa::ApertureData lifted = data;
  for (Eigen::Vector3d& p : lifted.displacement_m) p.z() = 1e-9 * u(rng);
  for (const std::string& isa : aoa::AvailableFastIsas()) {
    INFO("isa " << isa);
    const aoa::AoaProfile flat = aoa::ComputeProfileFast(data, grid, aoa::ProfileOptions{}, isa);
    const aoa::AoaProfile near_flat = aoa::ComputeProfileFast(noisy, grid, aoa::ProfileOptions{}, isa);
    CHECK(rows_mirrored(near_flat));
    CHECK(near_flat.values == flat.values);
    CheckPlanarSpatial(near_flat, aoa::ComputeProfileDirect(noisy, grid, aoa::ProfileOptions{}));
    const aoa::AoaProfile raised = aoa::ComputeProfileFast(lifted, grid, aoa::ProfileOptions{}, isa);
    CHECK_FALSE(rows_mirrored(raised));
    CHECK(MaxAbsDiffRel(raised, flat) <= 1e-5);
  }
}

TEST_CASE("fast engine: odd and partial grids fall back to the general path per row/column") {
  aoa::ApertureData data;
  data.displacement_m = RandomAperture(97, 5, 0.4, false);
  data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(10.0, 100.0)));
  CheckAgainstDirect(data, aoa::FullSphereGrid(37, 19), aoa::ProfileOptions{});  // odd: no azimuth partners
  CheckAgainstDirect(data, aoa::FullSphereGrid(7, 3), aoa::ProfileOptions{});
  CheckAgainstDirect(data, aoa::FullSphereGrid(1, 1), aoa::ProfileOptions{});
  CheckAgainstDirect(data, aoa::AngleGrid{50, 30, -90.0, 90.0, 20.0, 170.0, false}, aoa::ProfileOptions{});
  CheckAgainstDirect(data, aoa::AngleGrid{64, 33, -180.0, 180.0, 0.0, 180.0, true}, aoa::ProfileOptions{});
}

TEST_CASE("fast engine: tiny apertures and unnormalized profiles") {
  for (int n : {1, 2, 3, 17}) {
    INFO(n << " packets");
    aoa::ApertureData data;
    data.displacement_m = RandomAperture(n, 100 + n, 0.5, false);
    data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(-60.0, 45.0), 3.0, 0.5, n));
    aoa::ProfileOptions options;
    options.normalize_max = false;
    // One packet gives a flat profile and two a fringe pattern |g₁ + g₂e^{jα}|² whose maxima are all
    // (|g₁| + |g₂|)²: ties everywhere, broken by rounding, so compare values only.
    if (n <= 2) {
      const aoa::AoaProfile ref = aoa::ComputeProfileDirect(data, aoa::FullSphereGrid(24, 12), options);
      for (const std::string& isa : aoa::AvailableFastIsas()) {
        CHECK(MaxAbsDiffRel(aoa::ComputeProfileFast(data, aoa::FullSphereGrid(24, 12), options, isa), ref) <=
              kEngineTolerance);
      }
    } else {
      CheckAgainstDirect(data, aoa::FullSphereGrid(24, 12), options);
    }
  }
}

TEST_CASE("fast engine: no packets or no channels give the direct sum's all-zero profile") {
  aoa::ApertureData data;
  data.channels.push_back(aoa::SubcarrierChannel{kKappa, {}});
  for (int channels : {1, 0}) {
    if (channels == 0) data.channels.clear();
    REQUIRE(aoa::FastEngineSupports(data, aoa::FullSphereGrid(12, 6), aoa::ProfileOptions{}));
    const aoa::AoaProfile ref = aoa::ComputeProfileDirect(data, aoa::FullSphereGrid(12, 6), aoa::ProfileOptions{});
    for (const std::string& isa : aoa::AvailableFastIsas()) {
      const aoa::AoaProfile fast =
          aoa::ComputeProfileFast(data, aoa::FullSphereGrid(12, 6), aoa::ProfileOptions{}, isa);
      REQUIRE(fast.values.size() == ref.values.size());
      CHECK(fast.raw_max == 0.0);
      CHECK(std::all_of(fast.values.begin(), fast.values.end(), [](double v) { return v == 0.0; }));
    }
  }
}

TEST_CASE("fast engine: requests it cannot do exactly go to the direct sum") {
  aoa::ApertureData data;
  data.displacement_m = Helix(50);
  data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(0.0, 90.0)));
  CHECK(aoa::FastEngineSupports(data, aoa::FullSphereGrid(36, 18), aoa::ProfileOptions{}));
  aoa::ApertureData mismatched = data;
  mismatched.channels[0].values.pop_back();
  CHECK_FALSE(aoa::FastEngineSupports(mismatched, aoa::FullSphereGrid(36, 18), aoa::ProfileOptions{}));
  aoa::ApertureData non_finite = data;
  non_finite.channels[0].values[3] = {std::nan(""), 0.0};
  CHECK_FALSE(aoa::FastEngineSupports(non_finite, aoa::FullSphereGrid(36, 18), aoa::ProfileOptions{}));
  // A 20 m aperture: phases beyond the float range limit.
  aoa::ApertureData long_aperture = data;
  long_aperture.displacement_m.back() = Eigen::Vector3d(20.0, 0.0, 0.0);
  CHECK_FALSE(aoa::FastEngineSupports(long_aperture, aoa::FullSphereGrid(36, 18), aoa::ProfileOptions{}));
  const aoa::AoaProfile via_dispatch =
      aoa::ComputeProfile(long_aperture, aoa::FullSphereGrid(36, 18), aoa::ProfileOptions{});
  const aoa::AoaProfile direct =
      aoa::ComputeProfileDirect(long_aperture, aoa::FullSphereGrid(36, 18), aoa::ProfileOptions{});
  CHECK(via_dispatch.values == direct.values);
  CHECK_FALSE(aoa::FastEngineSupports(data, aoa::FullSphereGrid(0, 18), aoa::ProfileOptions{}));
}

TEST_CASE("fast engine: ComputeProfile dispatches to it and matches the direct sum") {
  aoa::ApertureData data;
  data.displacement_m = Helix(120);
  data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(150.0, 30.0)));
  const aoa::AoaProfile a = aoa::ComputeProfile(data, aoa::FullSphereGrid(60, 30), aoa::ProfileOptions{});
  const aoa::AoaProfile b = aoa::ComputeProfileDirect(data, aoa::FullSphereGrid(60, 30), aoa::ProfileOptions{});
  CHECK(MaxAbsDiffRel(a, b) <= kEngineTolerance);
  CHECK(MaxAbsDiffRel(a, b) > 0.0);  // float engine: not bit-identical, so this really was the fast path
}

TEST_CASE("incremental: equals the direct sum on the packets so far, for any block size") {
  const std::vector<Eigen::Vector3d> d = Helix(300);
  std::vector<aoa::SubcarrierChannel> channels;
  for (int s = 0; s < 3; ++s) {
    channels.push_back(PlaneWave(d, TwoWayWavenumberRadPerM(5.54e9 + SubcarrierOffsetHz(s * 10)),
                                 Direction(-100.0, 120.0), 1e-3 * (s + 1), 2e-4, s + 3));
  }
  const aoa::AngleGrid grid = aoa::FullSphereGrid(72, 36);
  for (aoa::ChannelCombine combine : {aoa::ChannelCombine::kSum, aoa::ChannelCombine::kProduct}) {
    for (int block : {1, 16, 64, 1000}) {
      for (const std::string& isa : aoa::AvailableFastIsas()) {
        INFO("block " << block << ", isa " << isa);
        aoa::ProfileOptions options;
        options.combine = combine;
        options.threads = 2;
        std::vector<double> kappas;
        for (const aoa::SubcarrierChannel& c : channels) kappas.push_back(c.wavenumber_rad_per_m);
        aoa::IncrementalBartlett inc(grid, options, kappas, block, isa);
        aoa::ApertureData data;
        for (const aoa::SubcarrierChannel& c : channels)
          data.channels.push_back(aoa::SubcarrierChannel{c.wavenumber_rad_per_m, {}});
        for (int t = 0; t < 300; ++t) {
          std::vector<std::complex<double>> values;
          for (std::size_t c = 0; c < channels.size(); ++c) {
            values.push_back(channels[c].values[t]);
            data.channels[c].values.push_back(channels[c].values[t]);
          }
          data.displacement_m.push_back(d[t]);
          inc.AddPacket(d[t], values);
          if (t == 150 || t == 299) {  // a profile mid-way, then more packets
            const aoa::AoaProfile ref = aoa::ComputeProfileDirect(data, grid, options);
            const aoa::AoaProfile got = inc.Finish();
            CHECK(inc.packet_count() == static_cast<std::size_t>(t + 1));
            CHECK(MaxAbsDiffRel(got, ref) <= kEngineTolerance);
            CHECK(got.raw_max == Approx(ref.raw_max).epsilon(kEngineTolerance));
            CHECK(aoa::FindMaximum(got).azimuth_index == aoa::FindMaximum(ref).azimuth_index);
            CHECK(aoa::FindMaximum(got).polar_index == aoa::FindMaximum(ref).polar_index);
          }
        }
      }
    }
  }
}

TEST_CASE("incremental: channels of one wavenumber, planar and non-planar blocks") {
  // 30 channels of one κ and a mixed set; a planar aperture, then one that rises after packet 100
  // (the mirror planes start being summed mid-way), then one that is planar again after 100.
  const std::vector<Eigen::Vector3d> flat = Helix(240, 0.3, 0.0);
  std::vector<Eigen::Vector3d> rising = flat, settling = flat;
  for (int t = 100; t < 240; ++t) rising[t].z() = 0.002 * (t - 100);
  for (int t = 0; t < 100; ++t) settling[t].z() = 0.001 * (t % 5);
  const struct {
    const char* name;
    const std::vector<Eigen::Vector3d>* d;
  } apertures[] = {{"planar", &flat}, {"rising", &rising}, {"settling", &settling}};
  const double k1 = TwoWayWavenumberRadPerM(5.54e9 + SubcarrierOffsetHz(11));
  const std::vector<std::pair<std::vector<double>, std::vector<int>>> channel_sets{{{kKappa}, {30}},
                                                                                   {{kKappa, k1, kKappa}, {2, 1, 3}}};
  const aoa::AngleGrid grid = aoa::FullSphereGrid(48, 24);
  for (const auto& aperture : apertures) {
    for (const auto& [kappas, runs] : channel_sets) {
      aoa::ApertureData data;
      data.displacement_m = *aperture.d;
      AddChannelRuns(data, kappas, runs, Direction(-100.0, 60.0));
      std::vector<double> channel_kappas;
      for (const aoa::SubcarrierChannel& ch : data.channels) channel_kappas.push_back(ch.wavenumber_rad_per_m);
      for (aoa::ChannelCombine combine : {aoa::ChannelCombine::kSum, aoa::ChannelCombine::kProduct}) {
        for (int block : {16, 64}) {
          for (const std::string& isa : aoa::AvailableFastIsas()) {
            INFO(aperture.name << ", " << data.channels.size() << " channels, block " << block << ", isa " << isa
                               << ", combine " << static_cast<int>(combine));
            aoa::ProfileOptions options;
            options.combine = combine;
            options.threads = 2;
            aoa::IncrementalBartlett inc(grid, options, channel_kappas, block, isa);
            aoa::ApertureData so_far;
            for (const aoa::SubcarrierChannel& ch : data.channels)
              so_far.channels.push_back(aoa::SubcarrierChannel{ch.wavenumber_rad_per_m, {}});
            for (int t = 0; t < 240; ++t) {
              std::vector<std::complex<double>> values;
              for (std::size_t c = 0; c < data.channels.size(); ++c) {
                values.push_back(data.channels[c].values[t]);
                so_far.channels[c].values.push_back(data.channels[c].values[t]);
              }
              so_far.displacement_m.push_back(data.displacement_m[t]);
              inc.AddPacket(data.displacement_m[t], values);
              if (t == 90 || t == 239) {
                const aoa::AoaProfile ref = aoa::ComputeProfileDirect(so_far, grid, options);
                const aoa::AoaProfile got = inc.Finish();
                const bool planar_so_far =
                    std::all_of(so_far.displacement_m.begin(), so_far.displacement_m.end(),
                                [&](const Eigen::Vector3d& p) { return p.z() == so_far.displacement_m[0].z(); });
                const double tolerance = Tolerance(combine, data.channels.size());
                if (planar_so_far) {
                  CheckPlanarSpatial(got, ref, tolerance);
                } else {
                  CHECK(MaxAbsDiffRel(got, ref) <= tolerance);
                  CHECK(aoa::FindMaximum(got).azimuth_index == aoa::FindMaximum(ref).azimuth_index);
                  CHECK(aoa::FindMaximum(got).polar_index == aoa::FindMaximum(ref).polar_index);
                }
              }
            }
          }
        }
      }
    }
  }
}

TEST_CASE("incremental: planar, reset, wrong value count, long-aperture fallback") {
  const std::vector<Eigen::Vector3d> d = Helix(90, 0.3, 0.0);
  const aoa::SubcarrierChannel ch = PlaneWave(d, kKappa, Direction(20.0, 90.0));
  aoa::ProfileOptions options;
  options.dimension = aoa::ProfileDimension::kPlanar;
  aoa::IncrementalBartlett inc(aoa::FullSphereGrid(), options, {kKappa}, 32);
  CHECK(inc.Finish().raw_max == 0.0);  // nothing yet
  for (int t = 0; t < 90; ++t) inc.AddPacket(d[t], ch.values[t]);
  aoa::ApertureData data{d, {ch}};
  CHECK(MaxAbsDiffRel(inc.Finish(), aoa::ComputeProfileDirect(data, aoa::FullSphereGrid(), options)) <=
        kEngineTolerance);
  CHECK(aoa::FindMaximum(inc.Finish()).azimuth_deg == Approx(20.0).margin(1e-9));
  CHECK_THROWS_AS(inc.AddPacket(d[0], std::vector<std::complex<double>>{1.0, 2.0}), std::invalid_argument);
  inc.Reset();
  CHECK(inc.packet_count() == 0);
  // Past the fast range: the incremental builder answers with the direct sum.
  aoa::ApertureData far = data;
  far.displacement_m[45] = Eigen::Vector3d(0.0, 30.0, 0.0);
  for (int t = 0; t < 90; ++t) inc.AddPacket(far.displacement_m[t], ch.values[t]);
  CHECK(inc.Finish().values == aoa::ComputeProfileDirect(far, aoa::FullSphereGrid(), options).values);
}

}  // namespace
}  // namespace wsr
