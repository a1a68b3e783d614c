// The pipeline against the published toolbox's regression anchors (docs/reference-algorithm.md §13) in
// compat mode, and against physics (a simulated plane wave) in the default mode.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "test_data.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/constants.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

namespace {

const char* kLosRun = "/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1/";
const char* kLosStamp = "2021-06-27_202550";
const char* kNlosRun = "/Dataset/2D-Displacement_raw_data/NLOS_Set_A/0627_2D-multi-link_NLOS_A_L1/";
const char* kNlosStamp = "2021-06-28_193409";
const wsr::csi::MacAddress kSarMac{0x00, 0x21, 0x6A, 0x53, 0x89, 0xD2};
const wsr::csi::MacAddress kTxMac[3] = {{0x00, 0x21, 0x6A, 0x3F, 0x17, 0x5A},   // tx2
                                        {0x00, 0x21, 0x6A, 0x30, 0xD2, 0x3C},   // tx3
                                        {0x00, 0x21, 0x6A, 0xB2, 0x6E, 0xFA}};  // tx4

struct Anchor {
  const char* run;
  const char* stamp;
  wsr::trajectory::TrajectoryFormat format;
  int tx;  // 2..4
  int channel;
  int n_polar_ref;
  double aoa_max_deg;
  double variance;  // < 0: not given
  int pairs;        // < 0: not given
  int packets_used;
};

wsr::pipeline::BearingEstimate RunCompat(const std::string& root, const Anchor& a,
                                         wsr::pipeline::LinkAperture* aperture_out) {
  const std::string dir = root + a.run;
  const auto rx = wsr::csi::ReadDatFile(dir + "csi_rx_" + a.stamp + ".dat");
  const auto tx = wsr::csi::ReadDatFile(dir + "csi_tx" + std::to_string(a.tx) + "_" + a.stamp + ".dat");
  const char* prefix = a.format == wsr::trajectory::TrajectoryFormat::kMocap  ? "rx_trajectory_"
                       : a.format == wsr::trajectory::TrajectoryFormat::kT265 ? "t265_rx_trajectory_"
                                                                              : "odom_rx_trajectory_";
  auto poses = wsr::trajectory::ReadTrajectoryFile(dir + prefix + a.stamp + "_.csv", a.format);
  // Antenna offsets of the shipped config_3D_SAR.json.
  const Eigen::Vector3d offset = a.format == wsr::trajectory::TrajectoryFormat::kMocap ? Eigen::Vector3d(0, 0, 0)
                                 : a.format == wsr::trajectory::TrajectoryFormat::kT265
                                     ? Eigen::Vector3d(0, 0, 0.06)
                                     : Eigen::Vector3d(0, 0.16, 0.14);
  poses = wsr::trajectory::ApplyAntennaOffset(poses, offset);
  wsr::pipeline::BearingConfig config;
  config.compat = true;
  config.channel = a.channel;
  config.grid.n_polar = a.n_polar_ref;
  config.min_packets = 1;
  config.max_packets = 2500;
  config.peaks.max_count = 5;
  config.peaks.min_separation_deg = 4;
  const auto forward = wsr::channel::FilterByMac(rx.records, kTxMac[a.tx - 2]);
  const auto reverse = wsr::channel::FilterByMac(tx.records, kSarMac);
  const wsr::pipeline::LinkAperture aperture = wsr::pipeline::BuildLinkAperture(forward, reverse, poses, config);
  if (aperture_out) *aperture_out = aperture;
  return wsr::pipeline::EstimateBearing(aperture, config);
}

}  // namespace

TEST_CASE("Compat mode reproduces the reference's LOS mocap anchors (channel 104)") {
  const std::string root = wsr::test::RealRunsDir();
  // The LOS table of docs/reference-algorithm.md §13: AOA_max, variance, pairs, packets used, top-5.
  const Anchor anchors[] = {
      {kLosRun, kLosStamp, wsr::trajectory::TrajectoryFormat::kMocap, 3, 104, 90, -36.6016713, 0.4905, 1546, 874},
      {kLosRun, kLosStamp, wsr::trajectory::TrajectoryFormat::kMocap, 2, 104, 90, 132.8690808, 0.6034, 1544, 873},
      {kLosRun, kLosStamp, wsr::trajectory::TrajectoryFormat::kMocap, 4, 104, 90, -167.9665738, 0.6403, 1544, 872},
  };
  const std::vector<std::vector<double>> top5 = {{-36.60, -27.58, -53.65, -15.54, -4.51},
                                                 {132.87, 109.81, 123.84, 146.91, 155.93},
                                                 {-167.97, 172.98, 160.95, 54.65, -43.62}};
  for (std::size_t n = 0; n < 3; ++n) {
    const Anchor& a = anchors[n];
    INFO("tx" << a.tx);
    wsr::pipeline::LinkAperture aperture;
    const wsr::pipeline::BearingEstimate est = RunCompat(root, a, &aperture);
    REQUIRE(est.status == wsr::pipeline::BearingStatus::kOk);
    CHECK(aperture.pairs == static_cast<std::size_t>(a.pairs));
    CHECK(aperture.packets_used == static_cast<std::size_t>(a.packets_used));
    CHECK(est.azimuth_deg == Approx(a.aoa_max_deg).margin(1e-6));
    CHECK(est.profile_variance == Approx(a.variance).margin(1e-4));
    REQUIRE(est.top_peaks.size() == 5);
    for (int p = 0; p < 5; ++p) CHECK(est.top_peaks[p].azimuth_deg == Approx(top5[n][p]).margin(0.006));
  }
}

TEST_CASE("Compat mode reproduces the other published AOA_max anchors for both channels") {
  const std::string root = wsr::test::RealRunsDir();
  using F = wsr::trajectory::TrajectoryFormat;
  // The further AOA_max values of docs/reference-algorithm.md §13, channel 104; then channel 108 / θ 180.
  const Anchor anchors[] = {
      {kLosRun, kLosStamp, F::kT265, 2, 104, 90, 125.850, -1, -1, -1},
      {kLosRun, kLosStamp, F::kT265, 3, 104, 90, -31.588, -1, -1, -1},
      {kLosRun, kLosStamp, F::kT265, 4, 104, 90, -163.955, -1, -1, -1},
      {kLosRun, kLosStamp, F::kOdom, 2, 104, 90, 132.869, -1, -1, -1},
      {kLosRun, kLosStamp, F::kOdom, 3, 104, 90, -38.607, -1, -1, -1},
      {kLosRun, kLosStamp, F::kOdom, 4, 104, 90, -166.964, -1, -1, -1},
      {kNlosRun, kNlosStamp, F::kMocap, 2, 104, 90, 54.652, -1, -1, -1},
      {kNlosRun, kNlosStamp, F::kMocap, 3, 104, 90, -71.699, -1, -1, -1},
      {kNlosRun, kNlosStamp, F::kMocap, 4, 104, 90, 32.591, -1, -1, -1},
      {kNlosRun, kNlosStamp, F::kT265, 2, 104, 90, 119.833, -1, -1, -1},
      {kNlosRun, kNlosStamp, F::kT265, 3, 104, 90, -45.627, -1, -1, -1},
      {kNlosRun, kNlosStamp, F::kT265, 4, 104, 90, 19.554, -1, -1, -1},
      // Channel 108, θ 0..180/180: only these three change.
      {kLosRun, kLosStamp, F::kT265, 3, 108, 180, -25.571, -1, -1, -1},
      {kNlosRun, kNlosStamp, F::kMocap, 3, 108, 180, -70.696, -1, -1, -1},
      {kNlosRun, kNlosStamp, F::kT265, 3, 108, 180, -74.708, -1, -1, -1},
      {kLosRun, kLosStamp, F::kMocap, 3, 108, 180, -36.6016713, -1, -1, -1},
      {kNlosRun, kNlosStamp, F::kMocap, 2, 108, 180, 54.652, -1, -1, -1},
  };
  for (const Anchor& a : anchors) {
    INFO(a.stamp << " " << wsr::trajectory::ToString(a.format) << " tx" << a.tx << " channel " << a.channel);
    const wsr::pipeline::BearingEstimate est = RunCompat(root, a, nullptr);
    REQUIRE(est.status == wsr::pipeline::BearingStatus::kOk);
    CHECK(est.azimuth_deg == Approx(a.aoa_max_deg).margin(1.5e-3));  // anchors are given to 1e-3°
  }
}

TEST_CASE("A neighbour with no pairs is reported as such, never with another link's data") {
  const std::string root = wsr::test::RealRunsDir();
  const std::string dir = root + kLosRun;
  const auto rx = wsr::csi::ReadDatFile(dir + "csi_rx_" + std::string(kLosStamp) + ".dat");
  const auto poses = wsr::trajectory::ReadTrajectoryFile(dir + "rx_trajectory_" + std::string(kLosStamp) + "_.csv",
                                                         wsr::trajectory::TrajectoryFormat::kMocap);
  wsr::pipeline::BearingConfig config;
  const wsr::csi::MacAddress unknown{1, 2, 3, 4, 5, 6};
  const auto est = wsr::pipeline::EstimateBearing(
      wsr::pipeline::BuildLinkAperture(wsr::channel::FilterByMac(rx.records, unknown), rx.records, poses, config),
      config);
  CHECK(est.status == wsr::pipeline::BearingStatus::kNoForwardPackets);
  CHECK(est.profile.values.empty());
  // Records on both sides but no common id (reverse taken from the wrong robot's file ids shifted).
  auto forward = wsr::channel::FilterByMac(rx.records, kTxMac[1]);
  auto reverse = forward;
  for (auto& r : reverse) r.packet_id += 10'000'000;
  const auto est2 =
      wsr::pipeline::EstimateBearing(wsr::pipeline::BuildLinkAperture(forward, reverse, poses, config), config);
  CHECK(est2.status == wsr::pipeline::BearingStatus::kNoPairs);
}

TEST_CASE("Default mode finds a simulated plane wave's azimuth on a semicircular aperture") {
  // Forward/reverse products of a plane wave from azimuth 40°, on the horizon: P_t = e^{+jκ d_t·û}
  // (the two-way phase, docs/reference-algorithm.md §4 and §6), random per-packet phase cancelled.
  const double az_true_deg = 40.0;
  const double kappa = wsr::TwoWayWavenumberRadPerM(wsr::ChannelCentreHz(108));
  const Eigen::Vector3d u(std::cos(wsr::DegToRad(az_true_deg)), std::sin(wsr::DegToRad(az_true_deg)), 0);
  std::vector<wsr::trajectory::PoseSample> traj;
  for (int i = 0; i <= 400; ++i) {
    const double t = i * 0.02;
    wsr::trajectory::PoseSample p;
    p.t_s = 100.0 + t;
    const double a = wsr::kPi * std::clamp((t - 0.5) / 7.0, 0.0, 1.0);  // still, semicircle, still
    p.position_m = Eigen::Vector3d(0.3 * std::cos(a) - 0.3, 0.3 * std::sin(a), 0);
    traj.push_back(p);
  }
  std::vector<wsr::pipeline::PairedPacket> packets;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (int n = 0; n < 300; ++n) {
    wsr::pipeline::PairedPacket pk;
    pk.t_s = 100.0 + 0.6 + n * 0.0225;
    std::size_t hint = 0;
    const Eigen::Vector3d pos = *wsr::trajectory::InterpolatePosition(traj, pk.t_s, &hint) - traj.front().position_m;
    const double delay_slope = 0.05 * noise(rng);
    for (int s = 0; s < 30; ++s) {
      const double f = wsr::ChannelCentreHz(108) + wsr::SubcarrierOffsetHz(s);
      const double phase = wsr::TwoWayWavenumberRadPerM(f) * pos.dot(u) + delay_slope * wsr::kHt20SubcarrierIndex[s];
      pk.product[s] = std::polar(1.0, phase) + std::complex<double>(noise(rng), noise(rng));
    }
    packets.push_back(pk);
  }
  wsr::pipeline::PositionPackets(traj, &packets);  // what the pairing-service ships with each pair
  (void)kappa;
  for (auto method : {wsr::pipeline::SteeringMethod::kPlanar, wsr::pipeline::SteeringMethod::kPlanarFreeScale}) {
    for (auto sub : {wsr::pipeline::SubcarrierMode::kCentre, wsr::pipeline::SubcarrierMode::kAllSlopeRemoved}) {
      wsr::pipeline::BearingConfig config;
      config.method = method;
      config.subcarriers = sub;
      const auto aperture = wsr::pipeline::BuildApertureFromPairs(packets, traj, config);
      REQUIRE(aperture.status == wsr::pipeline::BearingStatus::kOk);
      const auto est = wsr::pipeline::EstimateBearing(aperture, config);
      INFO(wsr::pipeline::ToString(method));
      CHECK(std::abs(wsr::WrapDeg180(est.azimuth_deg - az_true_deg)) <= 1.0);
      CHECK(est.profile_variance < 0.5);
      CHECK_FALSE(est.rejected);
    }
  }
}

TEST_CASE("Stock-format logs without ids pair by timestamp, all three subcarrier modes work") {
  // The same plane wave as above, as stock records on synchronized clocks (300 µs apart).
  const double az_true_deg = -120.0;
  const Eigen::Vector3d u(std::cos(wsr::DegToRad(az_true_deg)), std::sin(wsr::DegToRad(az_true_deg)), 0);
  std::vector<wsr::trajectory::PoseSample> traj;
  for (int i = 0; i <= 400; ++i) {
    wsr::trajectory::PoseSample p;
    p.t_s = 100.0 + i * 0.02;
    const double a = wsr::kPi * std::clamp((i * 0.02 - 0.5) / 7.0, 0.0, 1.0);
    p.position_m = Eigen::Vector3d(0.3 * std::cos(a) - 0.3, 0.3 * std::sin(a), 0);
    traj.push_back(p);
  }
  std::vector<wsr::csi::CsiRecord> forward, reverse;
  for (int n = 0; n < 300; ++n) {
    const double t = 100.6 + n * 0.0225;
    std::size_t hint = 0;
    const Eigen::Vector3d pos = *wsr::trajectory::InterpolatePosition(traj, t, &hint) - traj.front().position_m;
    wsr::csi::CsiRecord f, r;
    f.format = r.format = wsr::csi::RecordFormat::kStock;
    f.nrx = r.nrx = 1;
    f.ntx = r.ntx = 1;
    f.iq.resize(60);
    r.iq.resize(60);
    const double psi = 0.7 * n;  // per-packet oscillator phase, opposite in the two directions
    for (int s = 0; s < 30; ++s) {
      const double k = wsr::TwoWayWavenumberRadPerM(wsr::ChannelCentreHz(108) + wsr::SubcarrierOffsetHz(s));
      // Each direction carries half the two-way phase: F·R = e^{+jκ d·û}.
      const auto fv = 60.0 * std::polar(1.0, 0.5 * k * pos.dot(u) + psi);
      const auto rv = 60.0 * std::polar(1.0, 0.5 * k * pos.dot(u) - psi);
      f.iq[2 * s] = static_cast<int8_t>(std::lround(fv.real()));
      f.iq[2 * s + 1] = static_cast<int8_t>(std::lround(fv.imag()));
      r.iq[2 * s] = static_cast<int8_t>(std::lround(rv.real()));
      r.iq[2 * s + 1] = static_cast<int8_t>(std::lround(rv.imag()));
    }
    const double tr = t - 0.0003;
    f.host_time_sec = static_cast<uint32_t>(t);
    f.host_time_usec = static_cast<uint32_t>(std::lround((t - std::floor(t)) * 1e6));
    r.host_time_sec = static_cast<uint32_t>(tr);
    r.host_time_usec = static_cast<uint32_t>(std::lround((tr - std::floor(tr)) * 1e6));
    forward.push_back(f);
    reverse.push_back(r);
  }
  for (auto mode : {wsr::pipeline::SubcarrierMode::kCentre, wsr::pipeline::SubcarrierMode::kAllSlopeRemoved,
                    wsr::pipeline::SubcarrierMode::kAllTrueFrequency}) {
    wsr::pipeline::BearingConfig config;
    config.subcarriers = mode;
    const auto aperture = wsr::pipeline::BuildLinkAperture(forward, reverse, traj, config);
    REQUIRE(aperture.status == wsr::pipeline::BearingStatus::kOk);
    CHECK(aperture.pairs == 300);
    const auto est = wsr::pipeline::EstimateBearing(aperture, config);
    CHECK(std::abs(wsr::WrapDeg180(est.azimuth_deg - az_true_deg)) <= 1.0);
  }
}

namespace {

// Still at x = −0.005 m until 100.1 s, then from x = 0.01 m at 100.2 s (the motion start: 15 mm from
// the first pose) on at 0.2 m/s until 101.2 s, then still.
std::vector<wsr::trajectory::PoseSample> StepTrajectory() {
  std::vector<wsr::trajectory::PoseSample> traj;
  for (int i = 0; i <= 14; ++i) {
    wsr::trajectory::PoseSample p;
    p.t_s = 100.0 + 0.1 * i;
    const double x_m = i < 2 ? -0.005 : 0.01 + 0.02 * std::min(i - 2, 10);
    p.position_m = Eigen::Vector3d(x_m, 0.0, 0.2);
    traj.push_back(p);
  }
  return traj;
}

std::vector<wsr::pipeline::PairedPacket> PacketsAt(const std::vector<double>& times_s) {
  std::vector<wsr::pipeline::PairedPacket> packets;
  for (double t : times_s) {
    wsr::pipeline::PairedPacket p;
    p.t_s = t;
    p.product.fill({1.0, 0.0});
    packets.push_back(p);
  }
  return packets;
}

}  // namespace

TEST_CASE("PositionPackets interpolates each pair over the trajectory, NaN outside it, in any order") {
  const auto traj = StepTrajectory();
  auto packets = PacketsAt({100.45, 99.0, 100.25, 101.3, 102.0});
  wsr::pipeline::PositionPackets(traj, &packets);
  // Between 100.4 s (x 0.05) and 100.5 s (x 0.07); between 100.2 s and 100.3 s; after the motion.
  CHECK(packets[0].position_m.x() == Approx(0.06));
  CHECK(packets[2].position_m.x() == Approx(0.02));
  CHECK(packets[3].position_m.x() == Approx(0.21));
  CHECK(packets[0].position_m.z() == 0.2);
  CHECK(packets[1].position_m.array().isNaN().all());  // before the trajectory
  CHECK(packets[4].position_m.array().isNaN().all());  // after it
}

TEST_CASE("The aperture takes each pair's displacement from the position it carries") {
  const auto traj = StepTrajectory();
  auto packets = PacketsAt({100.25, 100.35, 100.45, 100.55, 100.65});
  wsr::pipeline::PositionPackets(traj, &packets);
  packets[1].position_m.y() += 0.25;  // a position the trajectory alone would not give
  packets[3].position_m.fill(std::numeric_limits<double>::quiet_NaN());
  wsr::pipeline::BearingConfig config;
  config.min_packets = 1;
  const wsr::pipeline::LinkAperture a = wsr::pipeline::BuildApertureFromPairs(packets, traj, config);
  REQUIRE(a.status == wsr::pipeline::BearingStatus::kOk);
  CHECK(a.start_position_m == traj[2].position_m);
  CHECK(a.packets_used == 5);
  // The pair without a position is skipped; the others are their position minus the start.
  REQUIRE(a.data.displacement_m.size() == 4);
  CHECK(a.data.displacement_m[1] == packets[1].position_m - traj[2].position_m);
  CHECK(a.data.displacement_m[1].y() == 0.25);
  CHECK(a.data.displacement_m[3] == packets[4].position_m - traj[2].position_m);
}

TEST_CASE("A pair at the motion start's pose time is at the start position exactly") {
  const auto traj = StepTrajectory();
  auto packets = PacketsAt({100.2, 100.3});
  wsr::pipeline::PositionPackets(traj, &packets);
  // Interpolated from the pose before, the start comes out as −0.005 + (0.01 − (−0.005)), which is
  // not 0.01 in binary floating point; the aperture must still see a displacement of exactly 0 there,
  // as when it interpolated over the motion window alone.
  REQUIRE(packets[0].position_m.x() != 0.01);
  wsr::pipeline::BearingConfig config;
  config.min_packets = 1;
  const wsr::pipeline::LinkAperture a = wsr::pipeline::BuildApertureFromPairs(packets, traj, config);
  REQUIRE(a.data.displacement_m.size() == 2);
  CHECK(a.data.displacement_m[0] == Eigen::Vector3d::Zero());
  CHECK(a.data.displacement_m[1].x() == Approx(0.02));
}

TEST_CASE("The default eigen-channel compression changes no bearing, peak or rejection on the real runs") {
  // profile_tolerance bounds every cell of the normalized profile (aoa/channel_compression.hpp); on real
  // windows it should also leave every decision the profile feeds unchanged.
  const std::string root = wsr::test::RealRunsDir();
  const wsr::pipeline::BearingConfig compressed;
  REQUIRE(compressed.profile_tolerance == 0.01);
  wsr::pipeline::BearingConfig exact;
  exact.profile_tolerance = 0.0;
  int links = 0;
  for (const auto& [run, stamp] : {std::pair{kLosRun, kLosStamp}, std::pair{kNlosRun, kNlosStamp}}) {
    const std::string dir = root + run;
    const auto rx = wsr::csi::ReadDatFile(dir + "csi_rx_" + stamp + ".dat");
    const auto poses = wsr::trajectory::ReadTrajectoryFile(dir + "rx_trajectory_" + stamp + "_.csv",
                                                           wsr::trajectory::TrajectoryFormat::kMocap);
    for (int tx = 2; tx <= 4; ++tx) {
      INFO(run << " tx" << tx);
      const auto txlog = wsr::csi::ReadDatFile(dir + "csi_tx" + std::to_string(tx) + "_" + stamp + ".dat");
      const auto aperture =
          wsr::pipeline::BuildLinkAperture(wsr::channel::FilterByMac(rx.records, kTxMac[tx - 2]),
                                           wsr::channel::FilterByMac(txlog.records, kSarMac), poses, compressed);
      REQUIRE(aperture.status == wsr::pipeline::BearingStatus::kOk);
      const auto a = wsr::pipeline::EstimateBearing(aperture, exact);
      const auto b = wsr::pipeline::EstimateBearing(aperture, compressed);
      CHECK(a.profile.channels_computed == 30);
      CHECK(b.profile.channels_computed < 30);
      double max_diff = 0.0;
      for (std::size_t c = 0; c < a.profile.values.size(); ++c) {
        max_diff = std::max(max_diff, std::abs(a.profile.values[c] - b.profile.values[c]));
      }
      CHECK(max_diff <= compressed.profile_tolerance + 1e-5);
      CHECK(b.azimuth_deg == a.azimuth_deg);
      CHECK(b.rejected == a.rejected);
      CHECK(b.profile_variance == Approx(a.profile_variance).margin(1e-2));
      REQUIRE(b.top_peaks.size() == a.top_peaks.size());
      for (std::size_t p = 0; p < a.top_peaks.size(); ++p) {
        CHECK(b.top_peaks[p].azimuth_index == a.top_peaks[p].azimuth_index);
        CHECK(b.top_peaks[p].magnitude == Approx(a.top_peaks[p].magnitude).margin(compressed.profile_tolerance));
      }
      ++links;
    }
  }
  CHECK(links == 6);
}
