// Several requesters on one channel (the simulated requester token): the air is shared one request at
// a time, turns and handovers follow radio.token_*, packet ids never repeat across requesters, and each
// requester's bearings from the shared air are as good as a lone requester's. Expectations follow from
// the scenario the test builds: the drive times, the slot period and the token settings.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>

#include "sim_support.hpp"
#include "wsr/sim/motion.hpp"

using namespace wsr;

namespace {

sim::RobotSpec Robot(const std::string& name, sim::Role role, const char* mac, Eigen::Vector3d start_m) {
  sim::RobotSpec r;
  r.name = name;
  r.role = role;
  r.mac = *csi::ParseMac(mac);
  r.trajectory.start_m = start_m;
  return r;
}

sim::MotionSegment Wait(double s) {
  sim::MotionSegment w;
  w.kind = sim::MotionSegment::Kind::kWait;
  w.duration_s = s;
  return w;
}

sim::MotionSegment Arc(double radius_m, double sweep_deg) {
  sim::MotionSegment a;
  a.kind = sim::MotionSegment::Kind::kArc;
  a.radius_m = radius_m;
  a.sweep_deg = sweep_deg;
  return a;
}

// The default office with two SAR robots and three still neighbours. 'a' drives a 1 m semicircle from
// 1.5 s, 'b' another from 10 s: the second requester drives while the first stands, as a team would.
sim::Scenario TwoRequesters(sim::RequestWhen when) {
  sim::Scenario s = sim::DefaultScenario();
  s.robots.clear();
  sim::RobotSpec a = Robot("a", sim::Role::kRequester, "02:57:53:00:00:0a", {0.05, -0.48, 0.20});
  a.trajectory.speed_mps = 0.13;
  a.trajectory.segments = {Wait(1.5), Arc(0.32, 180), Wait(10.0)};
  a.request_when = when;
  sim::RobotSpec b = Robot("b", sim::Role::kRequester, "02:57:53:00:00:0b", {-1.5, 1.2, 0.25});
  b.trajectory.speed_mps = 0.13;
  b.trajectory.start_heading_deg = 90.0;
  b.trajectory.segments = {Wait(10.0), Arc(0.32, -180), Wait(2.0)};
  b.request_when = when;
  s.robots = {a, b};
  s.robots.push_back(Robot("tx2", sim::Role::kNeighbour, "00:21:6A:3F:17:5A", {-2.42, 2.65, 0.72}));
  s.robots.push_back(Robot("tx3", sim::Role::kNeighbour, "00:21:6A:30:D2:3C", {2.53, -2.65, 0.85}));
  s.robots.push_back(Robot("tx4", sim::Role::kNeighbour, "00:21:6A:B2:6E:FA", {-3.73, -1.49, 0.35}));
  s.radio.loss_probability = 0.0;
  return s;
}

// Every request of the run: who sent it (its MAC is in the addressee's log), when, and its id.
struct Request {
  std::size_t from = 0, to = 0;
  double t_s = 0.0;
  uint32_t id = 0;
};

std::vector<Request> Requests(const sim::StepOutput& out) {
  std::vector<Request> v;
  for (const sim::LoggedRecord& r : out.records) {
    if (r.kind == sim::FrameKind::kRequest) v.push_back({r.transmitter, r.robot, r.sim_time_s, r.record.packet_id});
  }
  return v;
}

}  // namespace

TEST_CASE("Two requesters that always want the air take turns of token_turn_s, one request per slot") {
  const sim::Scenario s = TwoRequesters(sim::RequestWhen::kAlways);
  sim::SimulatedTeam team(s);
  const sim::StepOutput out = team.RunToEnd();
  const std::vector<Request> reqs = Requests(out);
  const double period_s = s.radio.request_period_ms * 1e-3;
  const double turn_s = s.radio.token_turn_s;
  REQUIRE(team.requesters() == std::vector<std::size_t>{0, 1});

  // One transmitter at a time: requests are at least a slot apart less twice the jitter.
  for (std::size_t i = 1; i < reqs.size(); ++i) {
    CHECK(reqs[i].t_s - reqs[i - 1].t_s >= period_s - 2 * s.radio.request_jitter_ms * 1e-3 - 1e-12);
  }
  // Turns: a holder passes the token at the first slot token_turn_s after it took it, and the next holder
  // sends from the first slot after the handover gap, so a run of one sender spans token_turn_s less one
  // or two slots (the last run may be cut by the run's end); between two runs the air is idle for at
  // least token_handover_ms.
  std::vector<std::pair<double, double>> turns;  // [first, last] request time of each run
  for (std::size_t i = 0; i < reqs.size(); ++i) {
    if (i == 0 || reqs[i].from != reqs[i - 1].from) {
      turns.emplace_back(reqs[i].t_s, reqs[i].t_s);
      if (i > 0) CHECK(reqs[i].t_s - reqs[i - 1].t_s >= s.radio.token_handover_ms * 1e-3);
    }
    turns.back().second = reqs[i].t_s;
  }
  const double end_s = team.EndTimeS();
  REQUIRE(turns.size() >= 5);
  CHECK(team.stats().token_handovers == turns.size() - 1);
  for (std::size_t k = 0; k + 1 < turns.size(); ++k) {
    INFO("turn " << k);
    CHECK(turns[k].second - turns[k].first == Approx(turn_s - 1.5 * period_s).margin(1.5 * period_s));
  }
  CHECK(turns.back().second - turns.back().first <= turn_s);
  // Each turn (with its handover) lasts token_turn_s rounded up to a slot.
  CHECK(std::abs(static_cast<double>(turns.size()) - end_s / turn_s) <= 1.0);
  // Each requester asks all four others in turn; the two share the slots evenly.
  std::map<std::size_t, std::map<std::size_t, int>> asked;
  for (const Request& r : reqs) ++asked[r.from][r.to];
  for (std::size_t from : {0u, 1u}) {
    CHECK(asked[from].size() == 4);
    CHECK(asked[from].count(from) == 0);
    for (const auto& [to, n] : asked[from]) CHECK(std::abs(n - asked[from].begin()->second) <= 1);
  }
  CHECK(team.stats().requests_sent[0] + team.stats().requests_sent[1] == team.stats().requests);
  const double share = static_cast<double>(team.stats().requests_sent[0]) / static_cast<double>(team.stats().requests);
  CHECK(share == Approx(0.5).margin(0.1));
  // Slots: every slot of the run is a request or idle (a handover gap skips one).
  const double slots = static_cast<double>(team.stats().requests + team.stats().idle_slots);
  CHECK(std::abs(slots - (std::floor(end_s / period_s) + 1)) <= 1.0);
  CHECK(team.stats().idle_slots <= 2 * team.stats().token_handovers);
  // Air: two frames of airtime per request without loss.
  CHECK(team.stats().air_busy_s == Approx(2.0 * team.stats().requests * s.radio.airtime_us * 1e-6));
}

TEST_CASE("Packet ids never repeat across requesters, and every reply pairs with its own request") {
  const sim::Scenario s = TwoRequesters(sim::RequestWhen::kAlways);
  sim::SimulatedTeam team(s);
  const sim::StepOutput out = team.RunToEnd();
  std::set<uint32_t> ids;
  for (const Request& r : Requests(out)) CHECK(ids.insert(r.id).second);
  // Link a-b: a's log holds b's replies (to a's requests) and b's requests; pairing a's frames from b with
  // b's frames from a by id joins exactly the frames of one exchange each, whichever robot asked.
  const auto a_from_b = channel::FilterByMac(simtest::RecordsOf(out, 0), s.robots[1].mac);
  const auto b_from_a = channel::FilterByMac(simtest::RecordsOf(out, 1), s.robots[0].mac);
  const channel::PairingResult pr = channel::PairByPacketId(a_from_b, b_from_a);
  CHECK(pr.pairs.size() == a_from_b.size());
  CHECK(pr.pairs.size() == b_from_a.size());
  CHECK(pr.pairs.size() > 300);
}

TEST_CASE("A requester that asks only around its drives leaves the air to the other, and each gets its bearings") {
  const sim::Scenario s = TwoRequesters(sim::RequestWhen::kMoving);
  sim::SimulatedTeam team(s);
  const sim::StepOutput out = team.RunToEnd();
  const double m = s.radio.motion_margin_s;
  const auto drive = [&](std::size_t robot) { return sim::MotionPath(s.robots[robot].trajectory).DriveIntervalsS(); };
  const auto a_drive = drive(0), b_drive = drive(1);
  REQUIRE(a_drive.size() == 1);
  REQUIRE(b_drive.size() == 1);
  // The two drives do not overlap: each requester has the air alone, only inside its drive ± margin.
  for (const Request& r : Requests(out)) {
    const auto& d = r.from == 0 ? a_drive.front() : b_drive.front();
    INFO("request " << r.id << " from " << r.from << " at " << r.t_s << " s");
    CHECK(r.t_s >= d.first - m - 1e-3);
    CHECK(r.t_s <= d.second + m + 1e-3);
  }
  CHECK(team.stats().token_handovers == 1);  // a's drive ends, b's begins: one handover
  CHECK(team.stats().requests_sent[0] > 2000);
  CHECK(team.stats().requests_sent[1] > 2000);

  // The bearings of each requester to the three still neighbours, from its own log and their logs,
  // with its mocap poses, against the geometry: as good as a lone requester's. The plane-wave estimate
  // is the bearing from the aperture's centroid (docs/accuracy.md), which the lone default requester
  // gets within ~1-2 degrees in this room; 4 degrees allows for the multipath of these positions.
  const pipeline::BearingConfig config = simtest::ConfigFor(s, false);
  for (std::size_t rq : {0u, 1u}) {
    std::vector<trajectory::PoseSample> poses;
    for (const sim::PoseOutput& p : out.poses) {
      if (p.robot == rq && p.sensor == sim::PoseSensor::kMocap) poses.push_back(p.sample);
    }
    REQUIRE(poses.size() > 100);
    const std::vector<csi::CsiRecord> own = simtest::RecordsOf(out, rq);
    for (std::size_t nb : team.neighbours()) {
      INFO(s.robots[rq].name << " -> " << s.robots[nb].name);
      const auto forward = channel::FilterByMac(own, s.robots[nb].mac);
      const auto reverse = channel::FilterByMac(simtest::RecordsOf(out, nb), s.robots[rq].mac);
      const pipeline::LinkAperture ap = pipeline::BuildLinkAperture(forward, reverse, poses, config);
      REQUIRE(ap.status == pipeline::BearingStatus::kOk);
      const pipeline::BearingEstimate est = pipeline::EstimateBearing(ap, config);
      REQUIRE(est.status == pipeline::BearingStatus::kOk);
      // Truth: from the centroid of the requester's drive to the neighbour.
      const auto& d = (rq == 0 ? a_drive : b_drive).front();
      Eigen::Vector3d from = Eigen::Vector3d::Zero();
      const int n = 200;
      for (int k = 0; k < n; ++k) from += team.TrueState(rq, d.first + (d.second - d.first) * (k + 0.5) / n).position_m;
      from /= n;
      const Eigen::Vector3d to = team.TrueState(nb, 0.0).position_m;
      const double truth_deg = RadToDeg(std::atan2(to.y() - from.y(), to.x() - from.x()));
      CHECK(std::abs(WrapDeg180(truth_deg - est.azimuth_deg)) < 4.0);
    }
  }
}

TEST_CASE("Each requester's poses come from its own sensors; adding a requester changes nobody's poses") {
  sim::Scenario two = TwoRequesters(sim::RequestWhen::kAlways);
  sim::Scenario one = two;
  one.robots[1].role = sim::Role::kNeighbour;
  one.robots[1].name = "tx5";
  const sim::StepOutput with_two = sim::SimulatedTeam(two).RunToEnd();
  const sim::StepOutput with_one = sim::SimulatedTeam(one).RunToEnd();
  std::vector<const sim::PoseOutput*> a_two, a_one;
  std::size_t b_poses = 0;
  for (const auto& p : with_two.poses) {
    if (p.robot == 0) a_two.push_back(&p);
    if (p.robot == 1) ++b_poses;
  }
  for (const auto& p : with_one.poses) {
    CHECK(p.robot == 0);
    a_one.push_back(&p);
  }
  CHECK(b_poses > 100);
  REQUIRE(a_two.size() == a_one.size());
  for (std::size_t i = 0; i < a_one.size(); ++i) {
    CHECK(a_two[i]->sensor == a_one[i]->sensor);
    CHECK(a_two[i]->sample.t_s == a_one[i]->sample.t_s);
    CHECK(a_two[i]->sample.position_m == a_one[i]->sample.position_m);  // bit for bit
  }
}

TEST_CASE("request_when on a neighbour is an error naming the field, not a setting silently ignored") {
  sim::Scenario s = TwoRequesters(sim::RequestWhen::kAlways);
  s.robots[2].request_when = sim::RequestWhen::kMoving;  // tx2, a neighbour
  try {
    sim::ValidateScenario(s);
    FAIL("validated");
  } catch (const sim::ScenarioError& e) {
    CHECK(e.code() == sim::ScenarioErrorCode::kOutOfRange);
    CHECK_THAT(e.what(), Catch::Contains("robots[2].request_when") && Catch::Contains("tx2"));
  }
}

TEST_CASE("What handles one requester refuses two, naming both") {
  const sim::Scenario s = TwoRequesters(sim::RequestWhen::kAlways);
  sim::SimulatedTeam team(s);
  CHECK_THROWS_AS(team.requester(), sim::ScenarioError);
  try {
    sim::WriteDataset(s, "/nonexistent/wsr-sim-out");
    FAIL("written");
  } catch (const sim::ScenarioError& e) {
    CHECK(e.code() == sim::ScenarioErrorCode::kMultipleRequesters);
    CHECK_THAT(e.what(), Catch::Contains("'a' and 'b'"));
  }
}
