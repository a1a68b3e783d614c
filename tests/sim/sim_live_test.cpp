// The live interface: Step(t) in any slicing yields exactly the offline run, never ahead of t.
#include <catch2/catch.hpp>

#include <memory>

#include "sim_support.hpp"

using namespace wsr;

TEST_CASE("Step() in small slices reproduces the offline run record for record") {
  sim::Scenario s = sim::DefaultScenario();
  s.duration_s = 3.0;
  s.radio.log_overheard = true;
  const auto offline = simtest::RunScenario(s);

  sim::SimulatedTeam live(s);
  std::vector<sim::LoggedRecord> records;
  std::vector<sim::PoseOutput> poses;
  double t = 0.0;
  while (!live.Done()) {
    t += 0.0071;  // not a multiple of the request period or of any sensor period
    sim::StepOutput out = live.Step(t);
    for (const auto& r : out.records) {
      if (t < live.EndTimeS()) CHECK(r.sim_time_s <= t);  // nothing from the future
      records.push_back(r);
    }
    for (const auto& p : out.poses) {
      CHECK(p.sim_time_s <= t);
      poses.push_back(p);
    }
  }
  CHECK(live.Step(t + 1.0).records.empty());  // finished
  REQUIRE(records.size() == offline.out.records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    CHECK(records[i].robot == offline.out.records[i].robot);
    REQUIRE(csi::EncodeDatRecord(records[i].record) == csi::EncodeDatRecord(offline.out.records[i].record));
  }
  REQUIRE(poses.size() == offline.out.poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    CHECK(poses[i].sensor == offline.out.poses[i].sensor);
    CHECK(poses[i].sample.t_s == offline.out.poses[i].sample.t_s);
    CHECK(poses[i].sample.position_m == offline.out.poses[i].sample.position_m);
  }
}

TEST_CASE("host clocks: the requester's records and poses share its clock, neighbours are offset") {
  sim::Scenario s = sim::DefaultScenario();
  s.duration_s = 1.0;
  s.robots[1].clock_drift_ppm = 50.0;
  sim::SimulatedTeam team(s);
  const auto out = team.RunToEnd();
  for (const auto& r : out.records) {
    const double expected = team.HostTimeS(r.robot, r.sim_time_s);
    CHECK(r.record.HostTimeS() == Approx(expected).margin(1e-6));
  }
  for (const auto& p : out.poses) {
    CHECK(team.SimTimeOfRequesterHostS(p.sample.t_s) == Approx(p.sim_time_s).margin(1e-9));
  }
  CHECK(team.HostTimeS(1, 1.0) - team.HostTimeS(0, 1.0) == Approx(-38.4 + 50e-6).margin(1e-9));
}

TEST_CASE("a team moved mid-run continues exactly where it was") {
  sim::Scenario s = sim::DefaultScenario();
  s.duration_s = 2.5;
  const auto offline = simtest::RunScenario(s);
  auto first = std::make_unique<sim::SimulatedTeam>(s);
  sim::StepOutput a = first->Step(1.7);
  sim::SimulatedTeam moved = std::move(*first);
  first.reset();  // the moved-from object's storage is gone: nothing may point into it
  sim::StepOutput b = moved.RunToEnd();
  a.records.insert(a.records.end(), b.records.begin(), b.records.end());
  a.poses.insert(a.poses.end(), b.poses.begin(), b.poses.end());
  REQUIRE(a.records.size() == offline.out.records.size());
  for (std::size_t i = 0; i < a.records.size(); ++i) {
    REQUIRE(csi::EncodeDatRecord(a.records[i].record) == csi::EncodeDatRecord(offline.out.records[i].record));
  }
  REQUIRE(a.poses.size() == offline.out.poses.size());
  for (std::size_t i = 0; i < a.poses.size(); ++i) {
    CHECK(a.poses[i].sample.position_m == offline.out.poses[i].sample.position_m);
  }
}
