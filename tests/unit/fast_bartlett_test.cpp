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

SubcarrierChannel PlaneWave(const std::vector<Eigen::Vector3d>& d, double kappa, const Eigen::Vector3d& u,
                            double amplitude = 1.0, double noise = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  SubcarrierChannel ch;
  ch.wavenumber_rad_per_m = kappa;
  for (const Eigen::Vector3d& p : d) {
    ch.values.push_back(std::polar(amplitude, kappa * p.dot(u)) + noise * std::complex<double>(n01(rng), n01(rng)));
  }
  return ch;
}

double MaxAbsDiffRel(const AoaProfile& a, const AoaProfile& ref) {
  REQUIRE(a.values.size() == ref.values.size());
  const double scale = *std::max_element(ref.values.begin(), ref.values.end());
  double m = 0.0;
  for (std::size_t i = 0; i < a.values.size(); ++i) m = std::max(m, std::abs(a.values[i] - ref.values[i]));
  return scale > 0.0 ? m / scale : m;
}

std::vector<int> Threads() { return {1, 2}; }

// Every kernel and thread count against the direct sum: 1e-5 of the maximum, the same maximum
// cell, the same top peaks, the same grid and raw maximum.
void CheckAgainstDirect(const ApertureData& data, const AngleGrid& grid, ProfileOptions options,
                        double tolerance = 1e-5) {
  REQUIRE(FastEngineSupports(data, grid, options));
  const AoaProfile ref = ComputeProfileDirect(data, grid, options);
  const ProfilePeak ref_max = FindMaximum(ref);
  const std::vector<ProfilePeak> ref_peaks = FindTopPeaks(ref, PeakOptions{});
  for (const std::string& isa : AvailableFastIsas()) {
    for (int threads : Threads()) {
      options.threads = threads;
      INFO("isa " << isa << ", threads " << threads);
      const AoaProfile fast = ComputeProfileFast(data, grid, options, isa);
      REQUIRE(fast.grid.n_azimuth == ref.grid.n_azimuth);
      REQUIRE(fast.grid.n_polar == ref.grid.n_polar);
      CHECK(fast.grid.PolarDeg(0) == ref.grid.PolarDeg(0));
      CHECK(MaxAbsDiffRel(fast, ref) <= tolerance);
      CHECK(fast.raw_max == Approx(ref.raw_max).epsilon(1e-5).margin(1e-300));
      const ProfilePeak fast_max = FindMaximum(fast);
      CHECK(fast_max.azimuth_index == ref_max.azimuth_index);
      CHECK(fast_max.polar_index == ref_max.polar_index);
      const std::vector<ProfilePeak> fast_peaks = FindTopPeaks(fast, PeakOptions{});
      REQUIRE(fast_peaks.size() == ref_peaks.size());
      for (std::size_t p = 0; p < ref_peaks.size(); ++p) {
        CHECK(fast_peaks[p].azimuth_index == ref_peaks[p].azimuth_index);
        CHECK(fast_peaks[p].polar_index == ref_peaks[p].polar_index);
      }
    }
  }
}

TEST_CASE("fast engine: the portable kernel is always available, auto is one of the list") {
  const std::vector<std::string> isas = AvailableFastIsas();
  REQUIRE(!isas.empty());
  CHECK(isas.front() == "portable");
  CHECK(std::find(isas.begin(), isas.end(), ActiveFastIsa()) != isas.end());
  // CI forces a kernel with WSR_AOA_ISA; when it names one this CPU runs, auto must use it.
  const char* env = std::getenv("WSR_AOA_ISA");
  if (env != nullptr && std::find(isas.begin(), isas.end(), std::string(env)) != isas.end()) {
    CHECK(ActiveFastIsa() == env);
  }
  ApertureData data;
  CHECK_THROWS_AS(ComputeProfileFast(data, FullSphereGrid(8, 4), ProfileOptions{}, "sse9"), std::invalid_argument);
}

TEST_CASE("fast engine: helix, full sphere 360x180, both z signs, peak at the simulated direction") {
  ApertureData data;
  data.displacement_m = Helix(220);
  data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(40.0, 70.0)));
  for (double z_sign : {1.0, -1.0}) {
    INFO("z_sign " << z_sign);
    ProfileOptions options;
    options.z_sign = z_sign;
    CheckAgainstDirect(data, FullSphereGrid(), options);
    const ProfilePeak top = FindMaximum(ComputeProfileFast(data, FullSphereGrid(), options));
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
    ApertureData data;
    data.displacement_m = RandomAperture(150 + 37 * static_cast<int>(seed), seed, 0.6, false);
    data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(az(rng), pol(rng)), 0.01, 0.003, seed));
    CheckAgainstDirect(data, FullSphereGrid(120, 60), ProfileOptions{});
  }
}

TEST_CASE("fast engine: planar dimension (2D) on a planar aperture, peak at the azimuth") {
  ApertureData data;
  data.displacement_m = Helix(300, 0.3, 0.0);
  data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(-125.0, 90.0)));
  ProfileOptions options;
  options.dimension = ProfileDimension::kPlanar;
  CheckAgainstDirect(data, FullSphereGrid(), options);
  const AoaProfile fast = ComputeProfileFast(data, FullSphereGrid(), options);
  CHECK(fast.grid.n_polar == 1);
  CHECK(FindMaximum(fast).azimuth_deg == Approx(-125.0).margin(1e-9));
  // 2D of a 3D aperture too (the z term is dropped by definition).
  data.displacement_m = RandomAperture(200, 11, 0.5, false);
  data.channels[0] = PlaneWave(data.displacement_m, kKappa, Direction(33.0, 80.0));
  CheckAgainstDirect(data, FullSphereGrid(720, 360), options);
}

TEST_CASE("fast engine: the reference's inclusive (compat) grid, no azimuth partners") {
  ApertureData data;
  data.displacement_m = Helix(200);
  data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(-36.6, 111.0)));
  AngleGrid compat{360, 180, -180.0, 180.0, 0.0, 180.0, true};
  ProfileOptions options;
  options.z_sign = -1.0;
  CheckAgainstDirect(data, compat, options);
  options.dimension = ProfileDimension::kPlanar;
  CheckAgainstDirect(data, compat, options);
  // 360×90 over 0..90 (the reference's other 3D grid): no polar mirrors inside the grid.
  CheckAgainstDirect(data, AngleGrid{360, 90, -180.0, 180.0, 0.0, 90.0, true}, ProfileOptions{});
}

TEST_CASE("fast engine: several channels combined by sum and by product") {
  ApertureData data;
  data.displacement_m = Helix(160);
  const Eigen::Vector3d u = Direction(75.0, 60.0);
  for (int s = 0; s < 5; ++s) {
    const double f = 5.54e9 + SubcarrierOffsetHz(s * 6);
    data.channels.push_back(PlaneWave(data.displacement_m, TwoWayWavenumberRadPerM(f), u, 1.0 + 0.3 * s, 0.05, s + 1));
  }
  for (ChannelCombine combine : {ChannelCombine::kSum, ChannelCombine::kProduct}) {
    ProfileOptions options;
    options.combine = combine;
    CheckAgainstDirect(data, FullSphereGrid(90, 45), options);
    options.dimension = ProfileDimension::kPlanar;
    CheckAgainstDirect(data, FullSphereGrid(), options);
  }
}

TEST_CASE("fast engine: odd and partial grids fall back to the general path per row/column") {
  ApertureData data;
  data.displacement_m = RandomAperture(97, 5, 0.4, false);
  data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(10.0, 100.0)));
  CheckAgainstDirect(data, FullSphereGrid(37, 19), ProfileOptions{});  // odd: no azimuth partners
  CheckAgainstDirect(data, FullSphereGrid(7, 3), ProfileOptions{});
  CheckAgainstDirect(data, FullSphereGrid(1, 1), ProfileOptions{});
  CheckAgainstDirect(data, AngleGrid{50, 30, -90.0, 90.0, 20.0, 170.0, false}, ProfileOptions{});
  CheckAgainstDirect(data, AngleGrid{64, 33, -180.0, 180.0, 0.0, 180.0, true}, ProfileOptions{});
}

TEST_CASE("fast engine: tiny apertures and unnormalized profiles") {
  for (int n : {1, 2, 3, 17}) {
    INFO(n << " packets");
    ApertureData data;
    data.displacement_m = RandomAperture(n, 100 + n, 0.5, false);
    data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(-60.0, 45.0), 3.0, 0.5, n));
    ProfileOptions options;
    options.normalize_max = false;
    // A single packet gives a flat profile: ties everywhere, so compare values only.
    if (n == 1) {
      const AoaProfile ref = ComputeProfileDirect(data, FullSphereGrid(24, 12), options);
      for (const std::string& isa : AvailableFastIsas()) {
        CHECK(MaxAbsDiffRel(ComputeProfileFast(data, FullSphereGrid(24, 12), options, isa), ref) <= 1e-5);
      }
    } else {
      CheckAgainstDirect(data, FullSphereGrid(24, 12), options);
    }
  }
}

TEST_CASE("fast engine: no packets or no channels give the direct sum's all-zero profile") {
  ApertureData data;
  data.channels.push_back(SubcarrierChannel{kKappa, {}});
  for (int channels : {1, 0}) {
    if (channels == 0) data.channels.clear();
    REQUIRE(FastEngineSupports(data, FullSphereGrid(12, 6), ProfileOptions{}));
    const AoaProfile ref = ComputeProfileDirect(data, FullSphereGrid(12, 6), ProfileOptions{});
    for (const std::string& isa : AvailableFastIsas()) {
      const AoaProfile fast = ComputeProfileFast(data, FullSphereGrid(12, 6), ProfileOptions{}, isa);
      REQUIRE(fast.values.size() == ref.values.size());
      CHECK(fast.raw_max == 0.0);
      CHECK(std::all_of(fast.values.begin(), fast.values.end(), [](double v) { return v == 0.0; }));
    }
  }
}

TEST_CASE("fast engine: requests it cannot do exactly go to the direct sum") {
  ApertureData data;
  data.displacement_m = Helix(50);
  data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(0.0, 90.0)));
  CHECK(FastEngineSupports(data, FullSphereGrid(36, 18), ProfileOptions{}));
  ApertureData mismatched = data;
  mismatched.channels[0].values.pop_back();
  CHECK_FALSE(FastEngineSupports(mismatched, FullSphereGrid(36, 18), ProfileOptions{}));
  ApertureData non_finite = data;
  non_finite.channels[0].values[3] = {std::nan(""), 0.0};
  CHECK_FALSE(FastEngineSupports(non_finite, FullSphereGrid(36, 18), ProfileOptions{}));
  // A 20 m aperture: phases beyond the float range limit.
  ApertureData long_aperture = data;
  long_aperture.displacement_m.back() = Eigen::Vector3d(20.0, 0.0, 0.0);
  CHECK_FALSE(FastEngineSupports(long_aperture, FullSphereGrid(36, 18), ProfileOptions{}));
  const AoaProfile via_dispatch = ComputeProfile(long_aperture, FullSphereGrid(36, 18), ProfileOptions{});
  const AoaProfile direct = ComputeProfileDirect(long_aperture, FullSphereGrid(36, 18), ProfileOptions{});
  CHECK(via_dispatch.values == direct.values);
  CHECK_FALSE(FastEngineSupports(data, FullSphereGrid(0, 18), ProfileOptions{}));
}

TEST_CASE("fast engine: ComputeProfile dispatches to it and matches the direct sum") {
  ApertureData data;
  data.displacement_m = Helix(120);
  data.channels.push_back(PlaneWave(data.displacement_m, kKappa, Direction(150.0, 30.0)));
  const AoaProfile a = ComputeProfile(data, FullSphereGrid(60, 30), ProfileOptions{});
  const AoaProfile b = ComputeProfileDirect(data, FullSphereGrid(60, 30), ProfileOptions{});
  CHECK(MaxAbsDiffRel(a, b) <= 1e-5);
  CHECK(MaxAbsDiffRel(a, b) > 0.0);  // float engine: not bit-identical, so this really was the fast path
}

TEST_CASE("incremental: equals the direct sum on the packets so far, for any block size") {
  const std::vector<Eigen::Vector3d> d = Helix(300);
  std::vector<SubcarrierChannel> channels;
  for (int s = 0; s < 3; ++s) {
    channels.push_back(PlaneWave(d, TwoWayWavenumberRadPerM(5.54e9 + SubcarrierOffsetHz(s * 10)),
                                 Direction(-100.0, 120.0), 1e-3 * (s + 1), 2e-4, s + 3));
  }
  const AngleGrid grid = FullSphereGrid(72, 36);
  for (ChannelCombine combine : {ChannelCombine::kSum, ChannelCombine::kProduct}) {
    for (int block : {1, 16, 64, 1000}) {
      for (const std::string& isa : AvailableFastIsas()) {
        INFO("block " << block << ", isa " << isa);
        ProfileOptions options;
        options.combine = combine;
        options.threads = 2;
        std::vector<double> kappas;
        for (const SubcarrierChannel& c : channels) kappas.push_back(c.wavenumber_rad_per_m);
        IncrementalBartlett inc(grid, options, kappas, block, isa);
        ApertureData data;
        for (const SubcarrierChannel& c : channels)
          data.channels.push_back(SubcarrierChannel{c.wavenumber_rad_per_m, {}});
        for (int t = 0; t < 300; ++t) {
          std::vector<std::complex<double>> values;
          for (std::size_t c = 0; c < channels.size(); ++c) {
            values.push_back(channels[c].values[t]);
            data.channels[c].values.push_back(channels[c].values[t]);
          }
          data.displacement_m.push_back(d[t]);
          inc.AddPacket(d[t], values);
          if (t == 150 || t == 299) {  // a profile mid-way, then more packets
            const AoaProfile ref = ComputeProfileDirect(data, grid, options);
            const AoaProfile got = inc.Finish();
            CHECK(inc.packet_count() == static_cast<std::size_t>(t + 1));
            CHECK(MaxAbsDiffRel(got, ref) <= 1e-5);
            CHECK(got.raw_max == Approx(ref.raw_max).epsilon(1e-5));
            CHECK(FindMaximum(got).azimuth_index == FindMaximum(ref).azimuth_index);
            CHECK(FindMaximum(got).polar_index == FindMaximum(ref).polar_index);
          }
        }
      }
    }
  }
}

TEST_CASE("incremental: planar, reset, wrong value count, long-aperture fallback") {
  const std::vector<Eigen::Vector3d> d = Helix(90, 0.3, 0.0);
  const SubcarrierChannel ch = PlaneWave(d, kKappa, Direction(20.0, 90.0));
  ProfileOptions options;
  options.dimension = ProfileDimension::kPlanar;
  IncrementalBartlett inc(FullSphereGrid(), options, {kKappa}, 32);
  CHECK(inc.Finish().raw_max == 0.0);  // nothing yet
  for (int t = 0; t < 90; ++t) inc.AddPacket(d[t], ch.values[t]);
  ApertureData data{d, {ch}};
  CHECK(MaxAbsDiffRel(inc.Finish(), ComputeProfileDirect(data, FullSphereGrid(), options)) <= 1e-5);
  CHECK(FindMaximum(inc.Finish()).azimuth_deg == Approx(20.0).margin(1e-9));
  CHECK_THROWS_AS(inc.AddPacket(d[0], std::vector<std::complex<double>>{1.0, 2.0}), std::invalid_argument);
  inc.Reset();
  CHECK(inc.packet_count() == 0);
  // Past the fast range: the incremental builder answers with the direct sum.
  ApertureData far = data;
  far.displacement_m[45] = Eigen::Vector3d(0.0, 30.0, 0.0);
  for (int t = 0; t < 90; ++t) inc.AddPacket(far.displacement_m[t], ch.values[t]);
  CHECK(inc.Finish().values == ComputeProfileDirect(far, FullSphereGrid(), options).values);
}

}  // namespace
}  // namespace wsr
