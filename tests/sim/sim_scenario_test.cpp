// Scenario files: the shipped ones load; every documented failure has an example that fails with
// exactly that error name, at the file, line and column of its fault.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

#include "sim_support.hpp"
#include "wsr/config/scenario_loader.hpp"
#include "wsr/core/constants.hpp"
#include "wsr/sim/motion.hpp"

using namespace wsr;
namespace fs = std::filesystem;

namespace {
const std::string kSource = WSR_SOURCE_DIR;
}

TEST_CASE("every bad scenario fails with the error it is named after, naming the file") {
  const fs::path dir = fs::path(kSource) / "tests/data/bad_scenarios";
  std::set<std::string> seen;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string expected = entry.path().stem().string();
    INFO(entry.path().string());
    try {
      config::LoadScenarioFile(entry.path().string());
      FAIL("loaded without error");
    } catch (const config::ScenarioConfigError& e) {
      CHECK(std::string(sim::ToString(e.code())) == expected);
      // FILE:LINE:COLUMN of the offending node.
      const std::string what = e.what();
      const std::string prefix = entry.path().string() + ":";
      REQUIRE_THAT(what, Catch::StartsWith(prefix));
      CHECK(std::regex_search(what.substr(prefix.size()), std::regex("^[0-9]+:[0-9]+: ")));
    }
    seen.insert(expected);
  }
  // One example per error code (file_not_found is a missing file, tested below; multiple_requesters is
  // not a loading error).
  for (int c = 0; c <= static_cast<int>(sim::ScenarioErrorCode::kNotFinite); ++c) {
    const auto code = static_cast<sim::ScenarioErrorCode>(c);
    if (code == sim::ScenarioErrorCode::kFileNotFound) continue;
    // Several requesters load; what needs one refuses them (sim_multi_requester_test).
    if (code == sim::ScenarioErrorCode::kMultipleRequesters) continue;
    INFO(sim::ToString(code));
    CHECK(seen.count(sim::ToString(code)) == 1);
  }
}

TEST_CASE("a missing scenario file is file_not_found") {
  try {
    config::LoadScenarioFile(kSource + "/config/scenarios/no_such_scenario.yaml");
    FAIL("loaded");
  } catch (const config::ScenarioConfigError& e) {
    CHECK(e.code() == sim::ScenarioErrorCode::kFileNotFound);
  }
}

TEST_CASE("the shipped scenarios load, and default.yaml is the built-in default team") {
  for (const char* name : {"default", "nlos_office", "drone_3d"}) {
    INFO(name);
    const sim::Scenario s = config::LoadScenarioFile(kSource + "/config/scenarios/" + name + ".yaml");
    CHECK(s.name == name);
    CHECK(s.NeighbourIndices().size() == 3);
  }
  // Same team, same seed → the same bytes: the YAML documents the code's default exactly.
  sim::Scenario from_yaml = config::LoadScenarioFile(kSource + "/config/scenarios/default.yaml");
  sim::Scenario built_in = sim::DefaultScenario();
  from_yaml.duration_s = built_in.duration_s = 2.5;
  const auto a = simtest::RunScenario(from_yaml), b = simtest::RunScenario(built_in);
  REQUIRE(a.out.records.size() == b.out.records.size());
  for (std::size_t i = 0; i < a.out.records.size(); ++i) {
    REQUIRE(csi::EncodeDatRecord(a.out.records[i].record) == csi::EncodeDatRecord(b.out.records[i].record));
  }
  REQUIRE(a.out.poses.size() == b.out.poses.size());
  for (std::size_t i = 0; i < a.out.poses.size(); ++i) {
    CHECK(a.out.poses[i].sample.position_m == b.out.poses[i].sample.position_m);
  }
}

TEST_CASE("the NLOS scenario's walls block the direct paths of tx2 and tx3 only") {
  const sim::Scenario s = config::LoadScenarioFile(kSource + "/config/scenarios/nlos_office.yaml");
  sim::SimulatedTeam team(s);
  const Eigen::Vector3d rx = team.TrueState(team.requester(), 0.0).position_m;
  int blocked = 0;
  for (std::size_t nb : team.neighbours()) {
    int crossings = 0;
    team.channel().WallLossDb(rx, team.TrueState(nb, 0.0).position_m, &crossings);
    CHECK(crossings == (s.robots[nb].name == "tx4" ? 0 : 1));
    blocked += crossings;
  }
  CHECK(blocked == 2);
}

TEST_CASE("the 20-robot scenario: 19 neighbours, the walls block exactly the six its comments call NLOS") {
  const sim::Scenario s = config::LoadScenarioFile(kSource + "/config/scenarios/team20.yaml");
  CHECK(s.name == "team20");
  sim::SimulatedTeam team(s);
  REQUIRE(team.neighbours().size() == 19);
  const Eigen::Vector3d rx = team.TrueState(team.requester(), 0.0).position_m;
  // tx8-tx10 sit behind the concrete wall (x = -4 m, y 2..9 m), tx11-tx13 behind the partition
  // (x = 3 m, y -9..-3 m): the straight line from the requester crosses that segment and no other.
  const std::set<std::string> nlos = {"tx8", "tx9", "tx10", "tx11", "tx12", "tx13"};
  for (std::size_t nb : team.neighbours()) {
    int crossings = 0;
    team.channel().WallLossDb(rx, team.TrueState(nb, 0.0).position_m, &crossings);
    INFO(s.robots[nb].name);
    CHECK(crossings == (nlos.count(s.robots[nb].name) ? 1 : 0));
  }
}

TEST_CASE("team7: six neighbours, exactly the two its comments name behind the wall") {
  const sim::Scenario s = config::LoadScenarioFile(kSource + "/config/scenarios/team7.yaml");
  CHECK(s.name == "team7");
  sim::SimulatedTeam team(s);
  REQUIRE(team.neighbours().size() == 6);
  // tx6 and tx7 sit behind the wall (x = 3.5 m, y 0.5..4.5 m): the straight line from the requester's
  // start crosses it; the other four see the requester.
  const std::set<std::string> nlos = {"tx6", "tx7"};
  for (double t_s : {0.0, team.EndTimeS()}) {  // from the start and the end of the semicircle
    const Eigen::Vector3d rx = team.TrueState(team.requester(), t_s).position_m;
    for (std::size_t nb : team.neighbours()) {
      int crossings = 0;
      team.channel().WallLossDb(rx, team.TrueState(nb, t_s).position_m, &crossings);
      INFO(s.robots[nb].name << " at t = " << t_s << " s");
      CHECK(crossings == (nlos.count(s.robots[nb].name) ? 1 : 0));
    }
  }
}

TEST_CASE("team4_all_ask: four requesters, each asking around its own drive, the drives one after another") {
  const sim::Scenario s = config::LoadScenarioFile(kSource + "/config/scenarios/team4_all_ask.yaml");
  REQUIRE(s.RequesterIndices().size() == 4);
  CHECK(s.NeighbourIndices().empty());
  CHECK(sim::TxNames(s) == std::vector<std::string>{"tx2", "tx3", "tx4", "tx5"});  // as its comments say
  const double m = s.radio.motion_margin_s;
  std::vector<std::pair<double, double>> drives;
  for (const sim::RobotSpec& r : s.robots) {
    INFO(r.name);
    CHECK(r.request_when == sim::RequestWhen::kMoving);
    const sim::MotionPath path(r.trajectory);
    const auto d = path.DriveIntervalsS();
    REQUIRE(d.size() == 1);
    CHECK(d.front().second - d.front().first == Approx(kPi * 0.32 / 0.13).margin(1e-6));  // 7.7 s semicircle
    CHECK(path.EndTimeS() == Approx(41.23).margin(0.01));  // the waits make every path as long
    // The default semicircle: it ends 0.64 m from where it starts.
    CHECK((path.At(path.EndTimeS()).position_m - r.trajectory.start_m).norm() == Approx(0.64).margin(1e-6));
    drives.push_back(d.front());
  }
  for (std::size_t i = 0; i < drives.size(); ++i) {
    CHECK(drives[i].first == Approx(1.5 + 10.0 * static_cast<double>(i)));
    // Nobody wants the air while another does: each drive with its margins ends before the next one's begins.
    if (i + 1 < drives.size()) CHECK(drives[i].second + m < drives[i + 1].first - m);
  }
  // Line of sight: no walls, the default office.
  CHECK(s.walls.empty());
  CHECK(s.room.x_max_m - s.room.x_min_m == 10.0);
  CHECK(s.room.y_max_m - s.room.y_min_m == 9.0);
}

TEST_CASE("every key of the shipped scenarios carries a comment") {
  for (const char* name : {"default", "nlos_office", "drone_3d", "team7", "team20", "team4_all_ask"}) {
    std::ifstream in(kSource + "/config/scenarios/" + name + ".yaml");
    REQUIRE(in);
    std::string line;
    int lineno = 0;
    const std::regex key(R"(^\s*(- )?[a-z_0-9]+:)");
    while (std::getline(in, line)) {
      ++lineno;
      if (!std::regex_search(line, key)) continue;
      INFO(name << ".yaml:" << lineno << ": " << line);
      CHECK(line.find('#') != std::string::npos);
    }
  }
}
