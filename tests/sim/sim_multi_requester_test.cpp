// Several requesters on one channel (the simulated requester token): the air is shared one request at
// a time, turns and handovers follow radio.token_*, packet ids never repeat across requesters, and each
// requester's bearings from the shared air are as good as a lone requester's. Expectations follow from
// the scenario the test builds: the drive times, the slot period and the token settings.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "sim_support.hpp"
#include "wsr/dataset/evaluation.hpp"
#include "wsr/dataset/team.hpp"
#include "wsr/sim/motion.hpp"

using namespace wsr;
namespace fs = std::filesystem;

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

TEST_CASE("Each requester's poses come from its own sensors, and adding a requester changes nobody's poses") {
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
  try {
    team.requester();
    FAIL("one requester");
  } catch (const sim::ScenarioError& e) {
    CHECK(e.code() == sim::ScenarioErrorCode::kMultipleRequesters);
    CHECK_THAT(e.what(), Catch::Contains("'a' and 'b'"));
  }
}

namespace {

std::string TempRoot(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("wsr_sim_multi_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

const dataset::RunFiles& RunAt(const std::vector<dataset::RunFiles>& runs, const std::string& location) {
  for (const dataset::RunFiles& r : runs) {
    if (r.location == location) return r;
  }
  FAIL("no run in " << location);
  return runs.front();
}

std::vector<std::string> NamesOf(const dataset::RunFiles& r) {
  std::vector<std::string> v;
  for (const dataset::NeighbourFiles& n : r.neighbours) v.push_back(n.name);
  return v;
}

}  // namespace

TEST_CASE("Several requesters: one run each, in a location of its own, that the dataset reader resolves") {
  const std::string root = TempRoot("runs");
  // First a lone requester's run into the same DIR: its rx MAC stays the file's, the others' are per location.
  sim::Scenario lone = sim::DefaultScenario();
  lone.duration_s = 4.0;
  CHECK(sim::WriteDataset(lone, root).size() == 1);
  const sim::Scenario s = TwoRequesters(sim::RequestWhen::kMoving);
  // Still neighbours keep tx2..tx4; the requesters 'a' and 'b' are numbered after them in the file's order.
  CHECK(sim::TxNames(s) == std::vector<std::string>{"tx5", "tx6", "tx2", "tx3", "tx4"});
  const std::vector<sim::RunTruth> truths = sim::WriteDataset(s, root);
  REQUIRE(truths.size() == 2);
  CHECK(truths[0].requester == 0);
  CHECK(truths[1].requester == 1);

  const auto runs = dataset::FindRuns(root);
  REQUIRE(runs.size() == 3);
  const dataset::RunFiles& ra = RunAt(runs, "sim_default_L1_a");
  const dataset::RunFiles& rb = RunAt(runs, "sim_default_L1_b");
  CHECK(NamesOf(ra) == std::vector<std::string>{"tx2", "tx3", "tx4", "tx6"});
  CHECK(NamesOf(rb) == std::vector<std::string>{"tx2", "tx3", "tx4", "tx5"});
  CHECK(ra.trajectories.size() == 3);
  CHECK(rb.trajectories.size() == 3);
  // Each location has its own number, so the published protocol never joins two requesters' runs.
  CHECK(dataset::ReadGroundTruth(ra.groundtruth_path).rx_id == s.output.true_rx_position);
  CHECK(dataset::ReadGroundTruth(rb.groundtruth_path).rx_id == s.output.true_rx_position + 1);

  // dataset.json: one MAC per name for the whole DIR, the moving robot per location.
  const dataset::DatasetConfig cfg = dataset::ReadDatasetConfig(root);
  REQUIRE(cfg.rx_mac.has_value());
  CHECK(*cfg.rx_mac == lone.robots[0].mac);
  CHECK(cfg.neighbour_macs.at("tx5") == s.robots[0].mac);
  CHECK(cfg.neighbour_macs.at("tx6") == s.robots[1].mac);
  CHECK(cfg.neighbour_macs.at("tx2") == s.robots[2].mac);
  CHECK(*dataset::RxMacOf(cfg, ra) == s.robots[0].mac);
  CHECK(*dataset::RxMacOf(cfg, rb) == s.robots[1].mac);
  CHECK(*dataset::RxMacOf(cfg, RunAt(runs, "sim_default_L1")) == lone.robots[0].mac);

  // Each run as eval reads it: its requester's MAC, every other robot's MAC and truth, the truth's
  // origin at its requester's start of motion (mocap noise 0.3 mm).
  sim::SimulatedTeam team(s);
  team.RunToEnd();
  for (std::size_t k = 0; k < 2; ++k) {
    const dataset::RunFiles& r = k == 0 ? ra : rb;
    INFO(r.location);
    const dataset::RunTeam rt = dataset::ReadRunTeam(r, cfg, 0.006);
    CHECK(rt.team.rx_mac == s.robots[k].mac);
    REQUIRE(rt.team.truth_origin_m.has_value());
    // Both pick the first mocap sample 6 mm from the start; the CSV's µm rounding can move a sample that
    // sits at the threshold to the next one (seen with clang's floating-point contraction): one sample
    // period of the drive, 0.13 m/s / 44 Hz · 1.05 (jitter) = 3.1 mm, plus the 0.3 mm noise.
    CHECK((*rt.team.truth_origin_m - truths[k].rx_start_m).norm() < 0.004);
    const double drive_start_s = sim::MotionPath(s.robots[k].trajectory).DriveIntervalsS().front().first;
    CHECK((truths[k].rx_start_m - team.TrueState(k, drive_start_s).position_m).norm() < 0.01);  // 6 mm rule
    for (const sim::LinkTruth& l : truths[k].links) {
      INFO(l.name);
      const dataset::TeamNeighbour* n = rt.team.Find(l.name);
      REQUIRE(n != nullptr);
      REQUIRE(n->mac.has_value());
      CHECK(*n->mac == s.robots[l.robot].mac);
      REQUIRE(n->position_m.has_value());
      // The drives do not overlap: everyone else stands still; the other requester where it stands then
      // ('a' after its drive in b's run).
      CHECK_FALSE(l.moves_during_motion);
      CHECK((*n->position_m - team.TrueState(l.robot, truths[k].motion_start_sim_s).position_m).norm() < 1e-9);
    }
  }
  CHECK((truths[1].links[0].position_m - team.TrueState(0, team.EndTimeS()).position_m).norm() < 1e-9);

  // eval's own path: every requester's bearing to every other robot. Its truth is the bearing from the
  // requester's start pose (the simulator's within 0.2 degrees: mocap noise where motion is detected); the
  // plane-wave estimate is the bearing from the aperture centroid, 0.38 m from the start on a 0.32 m
  // semicircle (a parallax of up to 15 degrees for b's 1.8 m to tx2), so it is checked against the
  // simulator's bearing from the centroid: within 4 degrees, as a lone requester's at these positions
  // (the test above), 5 under 2 m, where the plane-wave fit's near-field bias grows (measured: b's 1.8 m
  // links to tx2 and to a are 3.1 and 4.4 degrees off).
  dataset::EvalOptions options;
  options.displacement = trajectory::TrajectoryFormat::kMocap;
  for (std::size_t k = 0; k < 2; ++k) {
    const dataset::RunFiles& r = k == 0 ? ra : rb;
    const dataset::RunResult result = dataset::EvaluateRun(r, cfg, options);
    REQUIRE(result.samples.size() == 4);
    for (const dataset::Sample& smp : result.samples) {
      INFO(r.location << " " << smp.neighbour);
      REQUIRE(smp.status == pipeline::BearingStatus::kOk);
      const sim::LinkTruth* l = nullptr;
      for (const sim::LinkTruth& t : truths[k].links) {
        if (t.name == smp.neighbour) l = &t;
      }
      REQUIRE(l != nullptr);
      CHECK(std::abs(WrapDeg180(smp.groundtruth_azimuth_deg - l->azimuth_from_start_deg)) < 0.2);
      const double tolerance_deg = l->range_from_start_m < 2.0 ? 5.0 : 4.0;
      CHECK(std::abs(WrapDeg180(l->azimuth_from_centroid_deg - smp.estimated_azimuth_deg)) < tolerance_deg);
      CHECK(smp.packets_used > 500);
    }
  }
  fs::remove_all(root);
}

TEST_CASE("A robot that moves during a requester's motion is marked, and its truth is its mean position") {
  sim::Scenario s = TwoRequesters(sim::RequestWhen::kAlways);
  s.robots[1].trajectory.segments = {Wait(4.0), Arc(0.32, -180), Wait(6.0)};  // b drives while a does
  const std::string root = TempRoot("moving");
  const std::vector<sim::RunTruth> truths = sim::WriteDataset(s, root);
  REQUIRE(truths.size() == 2);
  sim::SimulatedTeam team(s);
  team.RunToEnd();
  const sim::RunTruth& ta = truths[0];
  const sim::LinkTruth* b = nullptr;
  for (const sim::LinkTruth& l : ta.links) {
    if (l.robot == 1) b = &l;
    if (l.robot != 1) CHECK_FALSE(l.moves_during_motion);
  }
  REQUIRE(b != nullptr);
  CHECK(b->name == "tx6");
  CHECK(b->requester);
  CHECK(b->moves_during_motion);
  // The mean over a's motion window, by the midpoint rule on its own grid.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double t = ta.motion_start_sim_s + (ta.motion_end_sim_s - ta.motion_start_sim_s) * (i + 0.5) / n;
    mean += team.TrueState(1, t).position_m;
  }
  mean /= n;
  CHECK((b->position_m - mean).norm() < 0.003);
  CHECK((b->position_m - team.TrueState(1, ta.motion_start_sim_s).position_m).norm() > 0.1);
  // The files say the same: groundtruth_positions.json holds the mean, sim_truth marks the link.
  const auto runs = dataset::FindRuns(root);
  const dataset::RunFiles& ra = RunAt(runs, "sim_default_L1_a");
  CHECK((dataset::ReadGroundTruth(ra.groundtruth_path).neighbour_positions_m.at("tx6") - b->position_m).norm() < 1e-9);
  std::ifstream in(ra.dir + "/sim_truth_" + ra.run + ".json");
  const nlohmann::json st = nlohmann::json::parse(in);
  CHECK(st.at("requester") == "a");
  CHECK(st.at("links").at("tx6").at("robot") == "b");
  CHECK(st.at("links").at("tx6").at("moves_during_motion") == true);
  CHECK(st.at("links").at("tx2").at("moves_during_motion") == false);
  fs::remove_all(root);
}

TEST_CASE("Both exchanges of a link measure one reciprocal channel: a's bearing to b is the same from either") {
  // a's log from b holds b's replies to a and b's requests to a; b's log from a holds a's requests and
  // a's replies. Pairing by id joins the two frames of each exchange, whoever asked, and both give
  // h(a,b)·h(b,a) with the oscillator phase cancelled (+φ on the reply, −φ on the request). With both
  // always asking, b's requests fall in a's drive too (b stands): a's bearing to b from only its own
  // exchanges and from all of them agree with the geometry alike.
  const sim::Scenario s = TwoRequesters(sim::RequestWhen::kAlways);
  sim::SimulatedTeam team(s);
  const sim::StepOutput out = team.RunToEnd();
  std::vector<trajectory::PoseSample> poses;
  for (const sim::PoseOutput& p : out.poses) {
    if (p.robot == 0 && p.sensor == sim::PoseSensor::kMocap) poses.push_back(p.sample);
  }
  std::vector<csi::CsiRecord> all_fwd, all_rev, own_fwd, own_rev;
  for (const sim::LoggedRecord& r : out.records) {
    if (r.robot == 0 && r.transmitter == 1) {
      all_fwd.push_back(r.record);
      if (r.kind == sim::FrameKind::kReply) own_fwd.push_back(r.record);
    }
    if (r.robot == 1 && r.transmitter == 0) {
      all_rev.push_back(r.record);
      if (r.kind == sim::FrameKind::kRequest) own_rev.push_back(r.record);
    }
  }
  const pipeline::BearingConfig config = simtest::ConfigFor(s, false);
  const pipeline::LinkAperture all = pipeline::BuildLinkAperture(all_fwd, all_rev, poses, config);
  const pipeline::LinkAperture own = pipeline::BuildLinkAperture(own_fwd, own_rev, poses, config);
  REQUIRE(all.status == pipeline::BearingStatus::kOk);
  REQUIRE(own.status == pipeline::BearingStatus::kOk);
  // a asks b in a quarter of its turns' slots, b asks a in a quarter of its own: about twice the pairs.
  CHECK(all.packets_used > own.packets_used * 3 / 2);
  const pipeline::BearingEstimate e_all = pipeline::EstimateBearing(all, config);
  const pipeline::BearingEstimate e_own = pipeline::EstimateBearing(own, config);
  REQUIRE(e_all.status == pipeline::BearingStatus::kOk);
  REQUIRE(e_own.status == pipeline::BearingStatus::kOk);
  const sim::RunTruth truth = sim::ComputeRunTruth(team, out.records, 0);
  const sim::LinkTruth& b = truth.links.front();
  REQUIRE(b.robot == 1);
  CHECK(std::abs(WrapDeg180(b.azimuth_from_centroid_deg - e_own.azimuth_deg)) < 3.0);
  CHECK(std::abs(WrapDeg180(b.azimuth_from_centroid_deg - e_all.azimuth_deg)) < 3.0);
  CHECK(std::abs(WrapDeg180(e_all.azimuth_deg - e_own.azimuth_deg)) <= 2.0);
}
