// StreamingBearing against the closed window's batch estimate (the same aperture, every channel).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "test_data.hpp"
#include "wsr/channel/pairing.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/constants.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/pipeline/streaming_bearing.hpp"

namespace {

using wsr::pipeline::BearingConfig;
using wsr::pipeline::BearingEstimate;
using wsr::pipeline::PairedPacket;
using wsr::trajectory::PoseSample;

const wsr::csi::MacAddress kSarMac{0x00, 0x21, 0x6A, 0x53, 0x89, 0xD2};
const wsr::csi::MacAddress kTxMac[3] = {
    {0x00, 0x21, 0x6A, 0x3F, 0x17, 0x5A}, {0x00, 0x21, 0x6A, 0x30, 0xD2, 0x3C}, {0x00, 0x21, 0x6A, 0xB2, 0x6E, 0xFA}};

// What a streamed window saw before its close, and its estimate.
struct Streamed {
  BearingEstimate estimate;
  std::size_t added_before_close = 0;
  std::size_t waiting_before_close = 0;
  std::size_t refolds = 0;
};

// Feeds the window as the pairing-service's parts would: every 'part_s' of pose time, the new poses and
// the pairs positioned by them (t ≤ the latest pose), in time order; then closes it.
Streamed Stream(const std::vector<PairedPacket>& pairs, const std::vector<PoseSample>& poses,
                const BearingConfig& config, double part_s) {
  wsr::pipeline::StreamingBearing stream(config);
  std::size_t next_pose = 0, next_pair = 0;
  for (double cut = poses.front().t_s + part_s; next_pose < poses.size(); cut += part_s) {
    std::vector<PoseSample> new_poses;
    while (next_pose < poses.size() && poses[next_pose].t_s <= cut) new_poses.push_back(poses[next_pose++]);
    stream.AddPoses(new_poses);
    const double latest = poses[next_pose - 1].t_s;
    std::vector<PairedPacket> new_pairs;
    while (next_pair < pairs.size() && pairs[next_pair].t_s <= latest) new_pairs.push_back(pairs[next_pair++]);
    stream.AddPairs(new_pairs);
  }
  Streamed s;
  s.added_before_close = stream.added_packets();
  s.waiting_before_close = stream.waiting_packets();
  s.estimate = stream.Finish(wsr::pipeline::BuildApertureFromPairs(pairs, poses, config));
  s.refolds = stream.refolds();
  return s;
}

// The streamed estimate against the batch one over every channel: the profiles differ only by the
// float32 rounding of the sums (fast_bartlett_test bounds IncrementalBartlett by 1e-5 of the maximum).
void CheckSame(const BearingEstimate& streamed, const BearingEstimate& batch) {
  REQUIRE(streamed.status == batch.status);
  REQUIRE(streamed.profile.values.size() == batch.profile.values.size());
  double max_diff = 0.0;
  for (std::size_t c = 0; c < batch.profile.values.size(); ++c) {
    max_diff = std::max(max_diff, std::abs(streamed.profile.values[c] - batch.profile.values[c]));
  }
  CHECK(max_diff <= 1e-5);
  CHECK(streamed.azimuth_deg == batch.azimuth_deg);
  CHECK(streamed.polar_deg == batch.polar_deg);
  CHECK(streamed.rejected == batch.rejected);
  CHECK(streamed.profile_variance == Approx(batch.profile_variance).margin(1e-5));
  REQUIRE(streamed.top_peaks.size() == batch.top_peaks.size());
  for (std::size_t p = 0; p < batch.top_peaks.size(); ++p) {
    CHECK(streamed.top_peaks[p].azimuth_index == batch.top_peaks[p].azimuth_index);
    CHECK(streamed.top_peaks[p].polar_index == batch.top_peaks[p].polar_index);
  }
}

// A plane wave from 40° on the horizon (two-way phase, as bearing_pipeline_test), along 'path'.
std::vector<PairedPacket> PlaneWavePairs(const std::vector<PoseSample>& path, double t_begin_s, double t_end_s,
                                         uint32_t seed) {
  const Eigen::Vector3d u(std::cos(wsr::DegToRad(40.0)), std::sin(wsr::DegToRad(40.0)), 0);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<PairedPacket> pairs;
  for (double t = t_begin_s; t <= t_end_s; t += 0.01) {
    PairedPacket pk;
    pk.t_s = t;
    std::size_t hint = 0;
    const Eigen::Vector3d pos = *wsr::trajectory::InterpolatePosition(path, t, &hint);
    for (int s = 0; s < 30; ++s) {
      const double f = wsr::ChannelCentreHz(108) + wsr::SubcarrierOffsetHz(s);
      pk.product[s] =
          std::polar(1.0, wsr::TwoWayWavenumberRadPerM(f) * pos.dot(u)) + std::complex<double>(noise(rng), noise(rng));
    }
    pairs.push_back(pk);
  }
  wsr::pipeline::PositionPackets(path, &pairs);
  return pairs;
}

}  // namespace

TEST_CASE("A window summed as its pairs arrive gives the closed window's bearing on the real runs") {
  const std::string root = wsr::test::RealRunsDir();
  BearingConfig config;  // the default, summed over every channel: the streamed sums keep all 30
  config.profile_tolerance = 0.0;
  int links = 0;
  for (const auto& [run, stamp] :
       {std::pair{"/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1/", "2021-06-27_202550"},
        std::pair{"/Dataset/2D-Displacement_raw_data/NLOS_Set_A/0627_2D-multi-link_NLOS_A_L1/", "2021-06-28_193409"}}) {
    const std::string dir = root + run;
    const auto rx = wsr::csi::ReadDatFile(dir + "csi_rx_" + stamp + ".dat");
    const auto poses = wsr::trajectory::ReadTrajectoryFile(dir + "rx_trajectory_" + stamp + "_.csv",
                                                           wsr::trajectory::TrajectoryFormat::kMocap);
    for (int tx = 2; tx <= 4; ++tx) {
      INFO(run << " tx" << tx);
      const auto txlog = wsr::csi::ReadDatFile(dir + "csi_tx" + std::to_string(tx) + "_" + stamp + ".dat");
      const auto forward = wsr::channel::FilterByMac(rx.records, kTxMac[tx - 2]);
      const auto reverse = wsr::channel::FilterByMac(txlog.records, kSarMac);
      const std::vector<PairedPacket> pairs =
          wsr::pipeline::PairedPackets(wsr::channel::PairByPacketId(forward, reverse), forward, reverse, poses);
      const auto aperture = wsr::pipeline::BuildApertureFromPairs(pairs, poses, config);
      REQUIRE(aperture.status == wsr::pipeline::BearingStatus::kOk);
      const BearingEstimate batch = wsr::pipeline::EstimateBearing(aperture, config);
      for (double part_s : {0.5, 0.05}) {
        INFO("parts every " << part_s << " s");
        const Streamed s = Stream(pairs, poses, config, part_s);
        CheckSame(s.estimate, batch);
        CHECK(s.refolds == 0);
        // Once the last pose is in, the latest pose is the final one, so every selected pair is already
        // summed before the close; what waits is the still tail after the stop.
        CHECK(s.added_before_close == aperture.packets_used);
      }
      ++links;
    }
  }
  CHECK(links == 6);
}

TEST_CASE("A stopped robot's still tail waits, and a stop just short of a passed point is summed over again") {
  BearingConfig config;
  config.profile_tolerance = 0.0;
  // Still 0.5 s, a 0.3 m semicircle over 7 s, then still 2 s.
  auto semicircle = [](double t) {
    const double a = wsr::kPi * std::clamp((t - 0.5) / 7.0, 0.0, 1.0);
    return Eigen::Vector3d(0.3 * std::cos(a) - 0.3, 0.3 * std::sin(a), 0);
  };
  std::vector<PoseSample> path;
  for (int i = 0; i <= 475; ++i) {
    PoseSample p;
    p.t_s = i * 0.02;
    p.position_m = semicircle(p.t_s);
    path.push_back(p);
  }
  SECTION("a clean stop: the still tail is never summed, nothing is summed again") {
    const auto pairs = PlaneWavePairs(path, 0.0, 9.5, 3);
    const Streamed s = Stream(pairs, path, config, 0.25);
    const auto aperture = wsr::pipeline::BuildApertureFromPairs(pairs, path, config);
    CheckSame(s.estimate, wsr::pipeline::EstimateBearing(aperture, config));
    CHECK(std::abs(wsr::WrapDeg180(s.estimate.azimuth_deg - 40.0)) <= 1.0);
    CHECK(s.refolds == 0);
    CHECK(s.added_before_close == aperture.packets_used);
    // The tail after the stop (t > 7.5 s, ~200 pairs) is not inside and waits.
    CHECK(s.waiting_before_close >= 190);
  }
  SECTION("the robot creeps back 5 mm after stopping: what was summed past the final window is dropped") {
    // The path ends moving in −y. While the robot stands at the stop, the motion seems to end where the
    // path came within 6 mm of it. The final pose, 5 mm back along the path (+y, within 6 mm of the stop),
    // ends the window where the path was 6 mm from *it*: ~37 ms earlier, so ~4 summed pairs fall outside.
    std::vector<PoseSample> creep = path;
    const Eigen::Vector3d stop = semicircle(7.5);
    for (PoseSample& p : creep) {
      if (p.t_s > 8.0) p.position_m = stop + Eigen::Vector3d(0.0, 0.005, 0.0);
    }
    const auto pairs = PlaneWavePairs(creep, 0.0, 9.5, 4);
    const Streamed s = Stream(pairs, creep, config, 0.25);
    const auto aperture = wsr::pipeline::BuildApertureFromPairs(pairs, creep, config);
    CheckSame(s.estimate, wsr::pipeline::EstimateBearing(aperture, config));
    CHECK(s.refolds == 1);
  }
}

TEST_CASE("Configurations that need the whole window first are not streamed") {
  BearingConfig config;
  CHECK(wsr::pipeline::StreamingBearing::Supports(config));
  config.max_packets = 500;
  CHECK_FALSE(wsr::pipeline::StreamingBearing::Supports(config));
  CHECK_THROWS_AS(wsr::pipeline::StreamingBearing(config), std::invalid_argument);
  CHECK_FALSE(wsr::pipeline::StreamingBearing::Supports(wsr::pipeline::CompatBearingConfig()));
}
