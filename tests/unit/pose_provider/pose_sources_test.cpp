// The pose-provider's DDS-free sources (services/pose-provider/src/sources/): what each delivers, in
// which order, with the antenna offset applied, and when a finite one ends. Expectations come from the
// file the test writes and from the simulator's own offline run of the same scenario.
#include <unistd.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "sources/simulated_pose_source.hpp"
#include "sources/static_pose_source.hpp"
#include "sources/trajectory_file_source.hpp"
#include "wsr/config/scenario_loader.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/core/error.hpp"

namespace {

using namespace std::chrono_literals;
using wsr::pose_provider::PoseSourceKind;

// A mocap trajectory (t, 0, x, y, z) of 'n' rows 10 ms apart, written to a temporary file.
std::string WriteMocap(int n, const std::string& tag) {
  const std::string path = "/tmp/wsr-pose-sources-" + tag + "-" + std::to_string(::getpid()) + ".csv";
  std::ofstream out(path);
  for (int i = 0; i < n; ++i) out << 1000.0 + 0.01 * i << ",0," << 0.1 * i << "," << -0.2 * i << ",0.5,\n";
  return path;
}

wsr::pose_provider::SimulatedPoseConfig SimConfig(const std::string& robot) {
  wsr::pose_provider::SimulatedPoseConfig c;
  c.scenario_path = std::string(WSR_SOURCE_DIR) + "/config/scenarios/default.yaml";
  c.scenario = wsr::config::LoadScenarioFile(c.scenario_path);
  c.robot = robot;
  c.sensor = wsr::sim::PoseSensor::kT265;
  c.speed_factor = 0.0;  // as fast as possible
  return c;
}

std::vector<wsr::trajectory::PoseSample> Drain(wsr::pose_provider::PoseSource& source) {
  std::vector<wsr::trajectory::PoseSample> out;
  while (!source.AtEnd()) {
    if (auto p = source.Next(50ms)) out.push_back(*p);
  }
  return out;
}

}  // namespace

TEST_CASE("A trajectory file is delivered row by row with the antenna offset, then ends") {
  const std::string path = WriteMocap(5, "rows");
  wsr::pose_provider::TrajectoryFileConfig c;
  c.path = path;
  c.format = wsr::trajectory::TrajectoryFormat::kMocap;
  c.speed_factor = 0.0;
  wsr::pose_provider::TrajectoryFileSource source(c, Eigen::Vector3d(0, 0, 0.06));
  CHECK(source.kind() == PoseSourceKind::kTrajectoryFile);
  const auto poses = Drain(source);
  std::remove(path.c_str());
  REQUIRE(poses.size() == 5);
  for (int i = 0; i < 5; ++i) {
    CHECK(poses[i].t_s == Approx(1000.0 + 0.01 * i));
    // Mocap rows have no orientation: the offset is added unrotated.
    CHECK(poses[i].position_m.x() == Approx(0.1 * i));
    CHECK(poses[i].position_m.y() == Approx(-0.2 * i));
    CHECK(poses[i].position_m.z() == Approx(0.56));
  }
  CHECK(source.stats().received == 5);
  CHECK(source.AtEnd());
  CHECK_FALSE(source.Next(1ms));
}

TEST_CASE("A paced trajectory delivers nothing before its start instant or a pose's due time") {
  const std::string path = WriteMocap(3, "paced");
  wsr::pose_provider::TrajectoryFileConfig c;
  c.path = path;
  c.format = wsr::trajectory::TrajectoryFormat::kMocap;
  c.speed_factor = 1.0;
  c.start_at_unix_ms = wsr::WallClockNs() / 1000000 + 60000;  // a minute from now
  wsr::pose_provider::TrajectoryFileSource later(c, Eigen::Vector3d::Zero());
  CHECK_FALSE(later.Next(1ms));
  CHECK(later.Waiting());
  // Started now at recorded pace, scaled down a thousandfold: the first row is due at once, the
  // second 10 ms of data later = 10 s of wall time, so not within a 1 ms wait.
  c.start_at_unix_ms = 0;
  c.speed_factor = 0.001;
  wsr::pose_provider::TrajectoryFileSource now(c, Eigen::Vector3d::Zero());
  const auto first = now.Next(1ms);
  REQUIRE(first);
  CHECK(first->t_s == Approx(1000.0));
  CHECK_FALSE(now.Next(1ms));
  CHECK_FALSE(now.Waiting());
  std::remove(path.c_str());
}

TEST_CASE("A trajectory file that cannot be read or holds no pose is an input error naming it") {
  wsr::pose_provider::TrajectoryFileConfig c;
  c.path = "/tmp/wsr-no-such-trajectory.csv";
  CHECK_THROWS_WITH(wsr::pose_provider::TrajectoryFileSource(c, Eigen::Vector3d::Zero()),
                    Catch::Contains("/tmp/wsr-no-such-trajectory.csv"));
  const std::string empty = WriteMocap(0, "empty");
  c.path = empty;
  CHECK_THROWS_AS(wsr::pose_provider::TrajectoryFileSource(c, Eigen::Vector3d::Zero()), wsr::InputError);
  std::remove(empty.c_str());
}

TEST_CASE("The static source delivers its position at once, stamped with the wall clock") {
  wsr::pose_provider::StaticPoseConfig c;
  c.position_m = Eigen::Vector3d(1.0, 2.0, 0.3);
  c.rate_hz = 0.1;  // one pose every 10 s
  wsr::pose_provider::StaticPoseSource source(c);
  const double before_s = wsr::WallClockNs() * 1e-9;
  const auto p = source.Next(1ms);
  const double after_s = wsr::WallClockNs() * 1e-9;
  REQUIRE(p);
  CHECK(p->position_m == c.position_m);
  CHECK(p->t_s >= before_s - 1e-6);
  CHECK(p->t_s <= after_s + 1e-6);
  CHECK_FALSE(p->orientation);
  CHECK_FALSE(source.Next(1ms));  // the next is 10 s away
  CHECK_FALSE(source.AtEnd());
}

TEST_CASE("The simulated requester publishes its T265 log as the offline simulator writes it") {
  const auto c = SimConfig("rx");
  const Eigen::Vector3d offset(0.0, 0.0, 0.06);
  wsr::pose_provider::SimulatedPoseSource source(c, offset);
  const auto live = Drain(source);
  // The same scenario run to its end in one step, as `wsr simulate` does.
  wsr::sim::SimulatedTeam team(*c.scenario);
  std::vector<wsr::trajectory::PoseSample> logged;
  for (const auto& p : team.RunToEnd().poses) {
    if (p.sensor == wsr::sim::PoseSensor::kT265) logged.push_back(p.sample);
  }
  REQUIRE(!logged.empty());
  REQUIRE(live.size() == logged.size());
  for (std::size_t i = 0; i < logged.size(); ++i) {
    const wsr::trajectory::PoseSample expected =
        wsr::trajectory::ApplyAntennaOffset({logged.front(), logged[i]}, offset).back();
    CHECK(live[i].t_s == expected.t_s);
    CHECK(live[i].position_m == expected.position_m);
  }
  CHECK(source.stats().received == logged.size());
}

TEST_CASE("A simulated neighbour publishes its true position on its host clock at the truth rate") {
  auto c = SimConfig("tx2");
  c.truth_rate_hz = 5.0;
  wsr::pose_provider::SimulatedPoseSource source(c, Eigen::Vector3d::Zero());
  const auto live = Drain(source);
  wsr::sim::SimulatedTeam team(*c.scenario);
  std::size_t self = 0;
  for (std::size_t i = 0; i < c.scenario->robots.size(); ++i) {
    if (c.scenario->robots[i].name == "tx2") self = i;
  }
  // One pose per 0.2 s of simulated time, from 0 through the end.
  std::vector<double> times_s;
  for (double t_s = 0.0; t_s <= team.EndTimeS(); t_s += 0.2) times_s.push_back(t_s);
  REQUIRE(live.size() == times_s.size());
  for (std::size_t k = 0; k < live.size(); ++k) {
    CHECK(live[k].t_s == team.HostTimeS(self, times_s[k]));
    CHECK(live[k].position_m == team.TrueState(self, times_s[k]).position_m);
  }
}
