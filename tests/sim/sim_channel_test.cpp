// Channel physics of the simulator against closed-form geometry.
#include <catch2/catch.hpp>

#include <cmath>

#include "sim_support.hpp"
#include "wsr/channel/pairing.hpp"
#include "wsr/sim/channel_model.hpp"

using namespace wsr;

namespace {

sim::Scenario FreeSpaceTeam() {
  sim::Scenario s = sim::DefaultScenario();
  s.room.enabled = false;
  s.radio.snr_db = 60.0;  // quantisation is then the only error
  s.radio.loss_probability = 0.0;
  s.radio.torn_tail = false;
  s.duration_s = 4.0;  // the first 1.5 s are stationary, then the arc
  return s;
}

double WrapRad(double x) { return std::remainder(x, 2.0 * kPi); }

}  // namespace

TEST_CASE("forward x reverse phase is exp(-j 4 pi f d / c) of the geometry, the per-packet phase cancels") {
  sim::Scenario s = FreeSpaceTeam();
  s.radio.phase_slope_std_ns = 0.0;  // the slope is tested with the centre value below
  sim::SimulatedTeam team(s);
  const sim::StepOutput out = team.RunToEnd();
  const std::size_t rq = team.requester();
  const std::size_t nb = team.neighbours()[0];
  const auto fwd = channel::FilterByMac(simtest::RecordsOf(out, rq), s.robots[nb].mac);
  const auto rev = channel::FilterByMac(simtest::RecordsOf(out, nb), s.robots[rq].mac);
  const channel::PairingResult pairs = channel::PairByPacketId(fwd, rev);
  REQUIRE(pairs.pairs.size() > 400);

  // Sim time of each forward record from its host time (the requester's clock has no offset here).
  double max_product_err = 0.0;
  double sum_cos_forward = 0.0, sum_sin_forward = 0.0;
  int n = 0;
  for (const channel::PacketPair& p : pairs.pairs) {
    const double t = team.SimTimeOfRequesterHostS(fwd[p.forward].HostTimeS());
    const double d = (team.TrueState(rq, t).position_m - team.TrueState(nb, t).position_m).norm();
    const auto product = channel::ChannelProduct(fwd[p.forward], rev[p.reverse]);
    for (int sc = 0; sc < kNumSubcarriers; ++sc) {
      const double f = ChannelCentreHz(s.radio.channel) + SubcarrierOffsetHz(sc);
      const double expected = -4.0 * kPi * f * d / kSpeedOfLightMps;
      max_product_err = std::max(max_product_err, std::abs(WrapRad(std::arg(product[sc]) - expected)));
      // The forward record alone carries the random phase: relative to the one-way geometry it is
      // uniformly spread.
      const double fwd_resid = std::arg(fwd[p.forward].Raw(sc, 0, 0)) + 2.0 * kPi * f * d / kSpeedOfLightMps;
      sum_cos_forward += std::cos(fwd_resid);
      sum_sin_forward += std::sin(fwd_resid);
      ++n;
    }
  }
  // Quantisation of ≈40-LSB values: ≤ 1/40 rad per record, two records per product, plus the
  // ≤ 0.3 ms between request and reply (≤ 0.1 mm of motion, 0.02 rad).
  CHECK(max_product_err < 0.12);
  const double resultant = std::hypot(sum_cos_forward, sum_sin_forward) / n;
  CHECK(resultant < 0.1);  // mean resultant length of a uniform phase ≈ 1/√n
}

TEST_CASE("the detection-delay slope cancels at the band centre of the product") {
  sim::Scenario s = FreeSpaceTeam();
  s.radio.phase_slope_std_ns = 40.0;
  sim::SimulatedTeam team(s);
  const sim::StepOutput out = team.RunToEnd();
  const std::size_t rq = team.requester();
  const std::size_t nb = team.neighbours()[1];
  const auto fwd = channel::FilterByMac(simtest::RecordsOf(out, rq), s.robots[nb].mac);
  const auto rev = channel::FilterByMac(simtest::RecordsOf(out, nb), s.robots[rq].mac);
  const channel::PairingResult pairs = channel::PairByPacketId(fwd, rev);
  REQUIRE(pairs.pairs.size() > 400);
  double max_err = 0.0, max_raw_slope_err = 0.0;
  for (const channel::PacketPair& p : pairs.pairs) {
    const double t = team.SimTimeOfRequesterHostS(fwd[p.forward].HostTimeS());
    const double d = (team.TrueState(rq, t).position_m - team.TrueState(nb, t).position_m).norm();
    const auto product = channel::ChannelProduct(fwd[p.forward], rev[p.reverse]);
    const double expected = -4.0 * kPi * ChannelCentreHz(s.radio.channel) * d / kSpeedOfLightMps;
    max_err = std::max(
        max_err, std::abs(WrapRad(std::arg(channel::CentreValue(product, channel::CentreValueRule::kFix)) - expected)));
    const double f0 = ChannelCentreHz(s.radio.channel) + SubcarrierOffsetHz(0);
    max_raw_slope_err =
        std::max(max_raw_slope_err, std::abs(WrapRad(std::arg(product[0]) + 4.0 * kPi * f0 * d / kSpeedOfLightMps)));
  }
  CHECK(max_err < 0.1);
  CHECK(max_raw_slope_err > 0.5);  // the edge subcarrier does carry the slope: the test is not vacuous
}

TEST_CASE("image sources: first-order path lengths match mirrored sources and unfold consistently") {
  sim::RoomSpec room;
  room.x_min_m = -4;
  room.x_max_m = 5;
  room.y_min_m = -3;
  room.y_max_m = 6;
  room.floor_z_m = 0;
  room.ceiling_z_m = 3;
  room.reflection_order = 2;
  sim::ChannelModel model(room, {}, 108);
  const Eigen::Vector3d a(1.0, 0.5, 0.4), b(-2.0, 3.0, 1.5);
  const auto paths = model.Paths(a, b);
  // 1 direct + 6 first order + second order: 3D shoebox images with |kx|+|ky|+|kz| = 2 → 18.
  REQUIRE(paths.size() == 1 + 6 + 18);
  CHECK(paths[0].reflections == 0);
  CHECK(paths[0].length_m == Approx((a - b).norm()));
  // Closed form: mirror a in each plane.
  std::vector<double> expected = {(Eigen::Vector3d(2 * room.x_max_m - a.x(), a.y(), a.z()) - b).norm(),
                                  (Eigen::Vector3d(2 * room.x_min_m - a.x(), a.y(), a.z()) - b).norm(),
                                  (Eigen::Vector3d(a.x(), 2 * room.y_max_m - a.y(), a.z()) - b).norm(),
                                  (Eigen::Vector3d(a.x(), 2 * room.y_min_m - a.y(), a.z()) - b).norm(),
                                  (Eigen::Vector3d(a.x(), a.y(), 2 * room.ceiling_z_m - a.z()) - b).norm(),
                                  (Eigen::Vector3d(a.x(), a.y(), 2 * room.floor_z_m - a.z()) - b).norm()};
  std::vector<double> first;
  for (const auto& p : paths) {
    if (p.reflections == 1) first.push_back(p.length_m);
  }
  std::sort(first.begin(), first.end());
  std::sort(expected.begin(), expected.end());
  REQUIRE(first.size() == 6);
  for (int i = 0; i < 6; ++i) CHECK(first[i] == Approx(expected[i]).epsilon(1e-12));
  // Every path: the real polyline (folded reflection points) has the image distance as its length,
  // touches a boundary at each reflection and stays in the room.
  for (const auto& p : paths) {
    REQUIRE(p.points_m.size() == static_cast<std::size_t>(p.reflections) + 2);
    double len = 0.0;
    for (std::size_t i = 0; i + 1 < p.points_m.size(); ++i) len += (p.points_m[i + 1] - p.points_m[i]).norm();
    CHECK(len == Approx(p.length_m).epsilon(1e-9));
    for (std::size_t i = 1; i + 1 < p.points_m.size(); ++i) {
      const Eigen::Vector3d& q = p.points_m[i];
      const double dist = std::min({q.x() - room.x_min_m, room.x_max_m - q.x(), q.y() - room.y_min_m,
                                    room.y_max_m - q.y(), q.z() - room.floor_z_m, room.ceiling_z_m - q.z()});
      CHECK(std::abs(dist) < 1e-9);
    }
  }
  // Amplitudes: free-space λ/(4πd) times 0.3 per reflection (default coefficients).
  const double lambda = kSpeedOfLightMps / ChannelCentreHz(108);
  for (const auto& p : paths) {
    CHECK(p.amplitude == Approx(lambda / (4 * kPi * p.length_m) * std::pow(0.3, p.reflections)).epsilon(1e-12));
  }
}

TEST_CASE("walls attenuate exactly the paths that cross them, the channel is reciprocal") {
  sim::RoomSpec room;
  room.enabled = false;
  const Eigen::Vector3d a(0, 0, 1), b(4, 0, 1);
  const sim::Wall wall{{2.0, -1.0}, {2.0, 1.0}, 12.0};
  const sim::Wall aside{{2.0, 1.5}, {2.0, 3.0}, 30.0};  // not on the way
  const sim::ChannelModel clear(room, {}, 108), blocked(room, {wall, aside}, 108);
  const auto h0 = clear.Response(a, b);
  const auto h1 = blocked.Response(a, b);
  for (int s = 0; s < kNumSubcarriers; ++s) {
    CHECK(20.0 * std::log10(std::abs(h0[s]) / std::abs(h1[s])) == Approx(12.0).epsilon(1e-9));
    CHECK(std::arg(h1[s] / h0[s]) == Approx(0.0).margin(1e-12));
  }
  int crossings = 0;
  CHECK(blocked.WallLossDb(a, b, &crossings) == Approx(12.0));
  CHECK(crossings == 1);

  sim::RoomSpec box;
  const sim::ChannelModel room_model(box, {wall}, 108);
  const auto ab = room_model.Response(a, b), ba = room_model.Response(b, a);
  for (int s = 0; s < kNumSubcarriers; ++s) CHECK(std::abs(ab[s] - ba[s]) < 1e-15);
}

TEST_CASE("rssi and agc encode the received power: TotalRssDbm = tx power + path gain") {
  sim::Scenario s = FreeSpaceTeam();
  s.duration_s = 0.5;
  sim::SimulatedTeam team(s);
  const sim::StepOutput out = team.RunToEnd();
  const double lambda = kSpeedOfLightMps / ChannelCentreHz(s.radio.channel);
  int n = 0;
  for (const sim::LoggedRecord& r : out.records) {
    const double d =
        (team.TrueState(r.robot, r.sim_time_s).position_m - team.TrueState(r.transmitter, r.sim_time_s).position_m)
            .norm();
    // Free space, one path: |H|² = (λ/4πd)² on every subcarrier.
    const double expected_dbm = s.radio.tx_power_dbm + 20.0 * std::log10(lambda / (4.0 * kPi * d));
    CHECK(std::abs(csi::TotalRssDbm(r.record) - expected_dbm) <= 0.5 + 1e-9);  // rssi is whole dB
    CHECK(r.record.rssi_b_db == s.radio.noise_chain_rssi_db);
    ++n;
  }
  CHECK(n > 100);
}
