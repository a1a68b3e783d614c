// The DDS-free parts of `wsr demo`: each robot's config is read back by the services' own loaders
// (unknown keys rejected) with the values it was written from; the team of a dev run is `wsr eval`'s;
// the report's truth and errors follow from the geometry; the supervisor collects exit codes and logs.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "aoa_engine_config.hpp"
#include "csi_capture_config.hpp"
#include "demo_config.hpp"
#include "demo_report.hpp"
#include "demo_team.hpp"
#include "localizer_config.hpp"
#include "pairing_config.hpp"
#include "pose_provider_config.hpp"
#include "process_supervisor.hpp"
#include "run_command.hpp"
#include "test_data.hpp"
#include "wsr/config/node.hpp"
#include "wsr/config/robot_config.hpp"
#include "wsr/dataset/evaluation.hpp"
#include "wsr/sim/scenario.hpp"

namespace fs = std::filesystem;
using namespace wsr;
using wsr::config::Node;

namespace {

csi::MacAddress Mac(const std::string& text) { return *csi::ParseMac(text); }

// Three robots as a recorded run would give them; values with full double precision.
cli::DemoTeam SmallTeam(const std::string& dir) {
  cli::DemoTeam team;
  team.location = "L1";
  team.run = "2021-06-27_202550";
  team.channel = 108;
  team.displacement = trajectory::TrajectoryFormat::kT265;
  team.trajectory_path = dir + "/t265_rx_trajectory_2021-06-27_202550_.csv";
  team.antenna_offset_m = {0.0, 0.0, 0.06};
  team.rx_reference_time_s = 1624825551.123456789;
  team.lead_s = 0.25;
  team.duration_s = 40.0;
  const auto robot = [&dir](const std::string& name, const char* mac, std::optional<Eigen::Vector3d> position_m,
                            double csi_first_s) {
    cli::DemoRobot r;
    r.name = name;
    r.mac = Mac(mac);
    r.csi_path = dir + "/csi_" + name + ".dat";
    r.position_m = position_m;
    r.moving = !position_m;
    r.csi_first_s = csi_first_s;
    return r;
  };
  cli::DemoRobot rx = robot("rx", "00:21:6A:53:89:D2", std::nullopt, 1624825551.373456789);
  const cli::DemoRobot tx2 = robot("tx2", "00:21:6A:3F:17:5A", Eigen::Vector3d(-2.42, 2.65, 0.72), 1624825560.1);
  const cli::DemoRobot tx3 = robot("tx3", "00:21:6A:30:D2:3C", Eigen::Vector3d(1.0 / 3, -2.65, 0.85), 1624825560.2);
  rx.truth_origin_m = {1.0, 1.0, 0.72};
  rx.neighbour_truth_m = {{"tx2", *tx2.position_m}, {"tx3", *tx3.position_m}};
  team.robots = {rx, tx2, tx3};
  return team;
}

// Loads a robot's config as its five services do and closes the file (no key left unread).
void LoadAsServices(const Node& root) {
  const config::RobotConfig robot = config::LoadRobotConfig(root);
  config::LoadDdsConfig(root);
  csi_capture::LoadCsiCaptureConfig(root.Child("csi_capture"), robot);
  pose_provider::LoadPoseProviderConfig(root.Child("pose_provider"), robot);
  pairing_service::LoadPairingConfig(root.Child("pairing_service"));
  aoa_engine::LoadAoaEngineConfig(root.Child("aoa_engine"));
  localizer::LoadLocalizerConfig(root.Child("localizer"), robot);
  root.Close();
}

}  // namespace

TEST_CASE("Every demo robot's config is read by the services' loaders with the values it was written from") {
  const std::string dir = test::MakeTempDir("wsr_demo_cfg");
  const cli::DemoTeam team = SmallTeam(dir);
  cli::DemoSettings settings;
  settings.domain_id = 42;
  settings.profiles_file = dir + "/profiles.xml";
  settings.speed = 4.0;
  settings.subcarriers = "centre";
  settings.profile_tolerance = 0.005;
  settings.max_initial_peers_range = 76;
  for (const cli::DemoRobot& r : team.robots) {
    INFO("robot " << r.name);
    const std::string yaml = cli::DemoConfigYaml(team, r, settings, 1700000000123);
    const Node root = Node::Parse(yaml, r.name + ".yaml", "/elsewhere");
    REQUIRE_NOTHROW(LoadAsServices(root));

    const Node again = Node::Parse(yaml, r.name + ".yaml", "/elsewhere");
    const config::RobotConfig robot = config::LoadRobotConfig(again);
    CHECK(robot.name == r.name);
    CHECK(robot.mac == r.mac);
    REQUIRE(robot.neighbours.size() == team.robots.size() - 1);
    for (const config::NeighbourConfig& nb : robot.neighbours) {
      const cli::DemoRobot* written = team.Find(nb.name);
      REQUIRE(written != nullptr);
      CHECK(nb.mac == written->mac);
      // A moving robot is given where its neighbours stand during its motion, a still one those that never move.
      const std::optional<Eigen::Vector3d> expected_m =
          r.moving ? team.NeighbourTruthM(r.name, nb.name) : written->position_m;
      CHECK(nb.position_m.has_value() == expected_m.has_value());
      if (nb.position_m) CHECK(*nb.position_m == *expected_m);  // exact: 17 significant digits
    }
    const config::DdsConfig dds = config::LoadDdsConfig(again);
    CHECK(dds.domain_id == 42);
    CHECK(dds.profiles_file == settings.profiles_file);
    CHECK(dds.max_initial_peers_range == 76);

    const Node csi = again.Child("csi_capture");
    CHECK(csi.Int("wait_for_readers", 0, 1000) == 3);
    const Node replay = csi.Child("dat_replay");
    CHECK(replay.Path("file") == r.csi_path);  // absolute in, absolute out: not against /elsewhere
    CHECK(replay.Double("reference_time_s", 0, 1e12) == team.ReferenceTimeOf(r));
    CHECK(replay.Double("speed_factor", 0, 100) == 4.0);
    CHECK(replay.Int64("start_at_unix_ms", 0, 0, INT64_MAX) == 1700000000123);
    const pose_provider::PoseProviderConfig pose =
        pose_provider::LoadPoseProviderConfig(again.Child("pose_provider"), robot);
    if (r.moving) {
      CHECK(pose.trajectory_file.path == team.trajectory_path);
      CHECK(pose.trajectory_file.format == trajectory::TrajectoryFormat::kT265);
      CHECK(pose.trajectory_file.reference_time_s == team.rx_reference_time_s);
      CHECK(pose.antenna_offset_m == team.antenna_offset_m);
    } else {
      CHECK(pose.static_pose.position_m == *r.position_m);
    }
    const aoa_engine::AoaEngineConfig engine = aoa_engine::LoadAoaEngineConfig(again.Child("aoa_engine"));
    CHECK(engine.bearing.channel == 108);
    CHECK(engine.bearing.subcarriers == pipeline::SubcarrierMode::kCentre);
    CHECK(engine.bearing.profile_tolerance == 0.005);
    CHECK_FALSE(engine.auto_publish);  // the demo's requests only
  }
  settings.auto_publish = true;  // --team-mode
  const Node team_mode = Node::Parse(cli::DemoConfigYaml(team, team.robots[0], settings, 0), "rx.yaml", "/");
  CHECK(aoa_engine::LoadAoaEngineConfig(team_mode.Child("aoa_engine")).auto_publish);
  fs::remove_all(dir);
}

TEST_CASE("The demo sizes loopback discovery to its team") {
  // Unicast loopback discovery reaches participant indexes 0..range-1 only (docs/dds.md, pitfall 7): a
  // team of n robots is 5n service participants, plus the demo's and a user's tools.
  CHECK(cli::DemoPeersRange(4) == 36);
  CHECK(cli::DemoPeersRange(1) == 32);    // never below the services' default
  CHECK(cli::DemoPeersRange(12) == 76);   // 60 services
  CHECK(cli::DemoPeersRange(20) == 116);  // 100 services
  CHECK(cli::DemoPeersRange(60) == 256);  // the key's limit
}

TEST_CASE("A neighbour's log starts the replay with the moving robot's lead, never before time zero") {
  cli::DemoTeam team = SmallTeam("/d");
  // The moving robot's CSI leads its trajectory by lead_s; a neighbour's log is shifted by the same lead.
  CHECK(team.ReferenceTimeOf(team.robots[0]) == team.rx_reference_time_s);
  CHECK(team.ReferenceTimeOf(team.robots[1]) == team.robots[1].csi_first_s - 0.25);
  team.robots[2].csi_first_s = 0.1;  // a log without host times
  CHECK(team.ReferenceTimeOf(team.robots[2]) == 0.0);
}

TEST_CASE("The demo report measures each bearing and the localization from the truth origin") {
  cli::DemoTeam team = SmallTeam("/d");
  team.robots[0].neighbour_truth_m["tx2"] = Eigen::Vector3d(2.0, 2.0, 0.72);  // 45 deg from rx's truth origin
  cli::DemoOutcome outcome;
  cli::DemoAnswer ok;
  ok.ok = true;
  ok.status_name = "OK";
  ok.azimuth_deg = 40.0;
  ok.accepted = true;
  ok.packets_used = 900;
  outcome.answers[{"rx", "tx2"}] = ok;
  outcome.answers[{"rx", "tx3"}] = std::nullopt;
  outcome.located["rx"] = {true, "", 2, 4.0, 5.0};  // 3-4-5 from the origin
  const nlohmann::json report = cli::DemoReportJson(team, outcome);
  REQUIRE(report["bearings"].size() == 2);
  const auto& b = report["bearings"][0];
  CHECK(b["neighbour"] == "tx2");
  CHECK(b["groundtruth_azimuth_deg"].get<double>() == Approx(45.0).margin(1e-12));
  CHECK(b["error_deg"].get<double>() == Approx(5.0).margin(1e-12));  // truth − estimate
  CHECK_FALSE(b.contains("groundtruth_elevation_deg"));              // planar team
  CHECK(report["bearings"][1]["status"] == "NO_ANSWER");
  CHECK(cli::AnyUnanswered(outcome));
  REQUIRE(report["localizations"].size() == 1);
  CHECK(report["localizations"][0]["error_m"].get<double>() == Approx(5.0).margin(1e-12));
}

TEST_CASE("The team of a dev run is the one wsr eval evaluates: same MACs, positions and truth origin") {
  const std::string root = test::RealRunsDir();
  const auto runs = dataset::FindRuns(root);
  const dataset::DatasetConfig config = dataset::ReadDatasetConfig(root);
  const cli::DemoTeam team = cli::ResolveDemoTeam(runs.front(), config, trajectory::TrajectoryFormat::kT265);
  dataset::EvalOptions options;
  const dataset::RunResult eval = dataset::EvaluateRun(runs.front(), config, options);
  REQUIRE(team.robots.size() == eval.samples.size() + 1);
  CHECK(team.robots.front().moving);
  for (const dataset::Sample& s : eval.samples) {
    const cli::DemoRobot* r = team.Find(s.neighbour);
    REQUIRE(r != nullptr);
    CHECK(csi::FormatMac(r->mac) == s.mac);
    REQUIRE(r->position_m);
    CHECK(*r->position_m == s.neighbour_position_m);
  }
  CHECK(team.robots.front().truth_origin_m == eval.samples.front().rx_start_position_m);
  for (const dataset::Sample& s : eval.samples)
    CHECK(*team.NeighbourTruthM("rx", s.neighbour) == s.neighbour_position_m);
  CHECK(team.channel == 108);
  CHECK_FALSE(team.spatial);  // a ground robot
  CHECK_THROWS_WITH(cli::SelectRun(runs, "no-such-run", root), Catch::Contains("no run 'no-such-run'"));
}

namespace {

sim::MotionSegment Wait(double s) {
  sim::MotionSegment w;
  w.kind = sim::MotionSegment::Kind::kWait;
  w.duration_s = s;
  return w;
}

sim::MotionSegment HalfCircle(double radius_m) {
  sim::MotionSegment a;
  a.kind = sim::MotionSegment::Kind::kArc;
  a.radius_m = radius_m;
  a.sweep_deg = 180.0;
  return a;
}

// The default office with requesters a (drives 1–9 s) and b (from 'b_drive_at_s'), tx2 and tx3 still.
sim::Scenario TwoRequesters(double b_drive_at_s) {
  sim::Scenario s = sim::DefaultScenario();
  s.robots.resize(4);  // rx, tx2, tx3, tx4 → a, tx2, tx3, b
  s.robots[0].name = "a";
  s.robots[0].trajectory.start_m = {0.05, -0.48, 0.20};
  s.robots[0].trajectory.start_heading_deg = 0.0;
  s.robots[0].trajectory.speed_mps = 0.13;
  s.robots[0].trajectory.segments = {Wait(1.0), HalfCircle(0.32), Wait(12.0)};
  sim::RobotSpec& b = s.robots[3];
  b.name = "b";
  b.role = sim::Role::kRequester;
  b.trajectory.start_m = {-1.5, 1.2, 0.25};
  b.trajectory.speed_mps = 0.13;
  b.trajectory.segments = {Wait(b_drive_at_s), HalfCircle(0.32), Wait(1.0)};
  return s;
}

}  // namespace

TEST_CASE("A scenario's team: every requester moving, its truth from where its first drive starts") {
  const sim::Scenario s = TwoRequesters(10.0);
  const cli::DemoTeam team = cli::ResolveScenarioTeam(s, trajectory::TrajectoryFormat::kT265);
  REQUIRE(team.robots.size() == 4);
  // Requesters first in the file's order, then the neighbours by name; the services step each as itself.
  CHECK(team.robots[0].name == "a");
  CHECK(team.robots[1].name == "b");
  CHECK(team.robots[2].name == "tx2");
  CHECK(team.robots[3].name == "tx3");
  for (const cli::DemoRobot& r : team.robots) {
    CHECK(r.sim_name == r.name);
    CHECK(r.moving == (r.name == "a" || r.name == "b"));
    CHECK(r.position_m.has_value() == !r.moving);  // a requester has no one position
  }
  CHECK(team.channel == s.radio.channel);
  CHECK(team.antenna_offset_m == s.sensors.t265.antenna_offset_m);
  CHECK_FALSE(team.spatial);  // both drive at constant height
  const cli::DemoRobot& a = team.robots[0];
  const cli::DemoRobot& b = team.robots[1];
  // a starts where it stands; b stands at its start during a's drive.
  CHECK((a.truth_origin_m - s.robots[0].trajectory.start_m).norm() < 1e-12);  // the arc's start, evaluated
  CHECK(*team.NeighbourTruthM("a", "b") == s.robots[3].trajectory.start_m);
  CHECK(*team.NeighbourTruthM("a", "tx2") == s.robots[1].trajectory.start_m);
  // b's drive starts after a's: a is then at the far end of its half circle, one diameter to its left
  // (heading +x, CCW): start + (0, 2r).
  const Eigen::Vector3d a_end_m = s.robots[0].trajectory.start_m + Eigen::Vector3d(0.0, 0.64, 0.0);
  CHECK((*team.NeighbourTruthM("b", "a") - a_end_m).norm() < 1e-9);
  CHECK((b.truth_origin_m - s.robots[3].trajectory.start_m).norm() < 1e-12);
  CHECK_FALSE(team.NeighbourTruthM("tx2", "a"));  // a still robot is asked nothing

  // b driving while a drives: a's view of b has no truth (and its localizer is not given b's position).
  const cli::DemoTeam overlap = cli::ResolveScenarioTeam(TwoRequesters(3.0), trajectory::TrajectoryFormat::kT265);
  CHECK_FALSE(overlap.NeighbourTruthM("a", "b"));
  CHECK(overlap.NeighbourTruthM("a", "tx2"));
  const std::string yaml = cli::DemoConfigYaml(overlap, overlap.robots[0], cli::DemoSettings{}, 0);
  const config::RobotConfig robot = config::LoadRobotConfig(Node::Parse(yaml, "a.yaml", "/"));
  for (const config::NeighbourConfig& nb : robot.neighbours) CHECK(nb.position_m.has_value() == (nb.name != "b"));

  sim::Scenario still = TwoRequesters(10.0);
  still.robots[3].trajectory.segments = {Wait(20.0)};
  CHECK_THROWS_WITH(cli::ResolveScenarioTeam(still, trajectory::TrajectoryFormat::kT265),
                    Catch::Contains("'b' is a requester that never drives"));
}

TEST_CASE("A supervisor's children end when the process that started them is killed") {
  // A stand-in for `wsr demo` (a forked process with a supervisor) starts a sleeper, reports its pid
  // and is SIGKILLed: no destructor runs, only the parent-death signal can end the sleeper.
  const std::string dir = test::MakeTempDir("wsr_supervisor_orphan");
  int fds[2];
  REQUIRE(::pipe(fds) == 0);
  const pid_t demo = ::fork();
  REQUIRE(demo >= 0);
  if (demo == 0) {
    cli::ProcessSupervisor procs;
    procs.Start("sleeps", {"/bin/sleep", "600"}, dir + "/sleeps.log");
    const pid_t child = procs.children().front().pid;
    if (::write(fds[1], &child, sizeof(child)) != sizeof(child)) std::_Exit(1);
    ::pause();
    std::_Exit(0);
  }
  pid_t sleeper = -1;
  REQUIRE(::read(fds[0], &sleeper, sizeof(sleeper)) == sizeof(sleeper));
  ::close(fds[0]);
  ::close(fds[1]);
  // Kill the demo only once the sleeper runs /bin/sleep (before its exec it would still be our fork).
  const auto comm = [&] {
    std::ifstream f("/proc/" + std::to_string(sleeper) + "/comm");
    std::string c;
    std::getline(f, c);
    return c;
  };
  for (int i = 0; i < 1000 && comm() != "sleep"; ++i) ::usleep(10000);
  REQUIRE(comm() == "sleep");
  REQUIRE(::kill(demo, SIGKILL) == 0);
  int status = 0;
  REQUIRE(::waitpid(demo, &status, 0) == demo);
  // Gone, or a zombie waiting for its new parent (a container's init may never reap it): state Z or X.
  const auto ended = [&] {
    std::ifstream stat("/proc/" + std::to_string(sleeper) + "/stat");
    std::string pid_field, comm, state;
    if (!(stat >> pid_field >> comm >> state)) return true;
    return state == "Z" || state == "X";
  };
  bool gone = false;
  for (int i = 0; i < 1000 && !(gone = ended()); ++i) ::usleep(10000);  // the signal is immediate; 10 s is slack
  CHECK(gone);
  if (!gone) ::kill(sleeper, SIGKILL);
  fs::remove_all(dir);
}

TEST_CASE("The supervisor collects exit codes and output, and stops what still runs") {
  const std::string dir = test::MakeTempDir("wsr_supervisor");
  ::setenv("WSR_SUPERVISOR_TEST", "leaks", 1);
  {
    cli::ProcessSupervisor procs;
    procs.Start("says", {"/bin/sh", "-c", "echo out; echo err >&2; echo ${WSR_SUPERVISOR_TEST:-unset}; exit 3"},
                dir + "/says.log", {"WSR_SUPERVISOR_TEST"});
    procs.Start("sleeps", {"/bin/sleep", "600"}, dir + "/sleeps.log");
    procs.Start("killed", {"/bin/sleep", "600"}, dir + "/killed.log");
    std::optional<cli::ProcessSupervisor::Child> ended;
    while (!(ended = procs.FirstEnded())) ::usleep(10000);
    CHECK(ended->name == "says");
    CHECK(ended->exit_code == 3);
    CHECK(test::Slurp(dir + "/says.log") == "out\nerr\nunset\n");
    CHECK(procs.Kill("killed"));
    CHECK_FALSE(procs.Kill("killed"));  // already gone
    procs.StopAll(5.0);
    for (const auto& c : procs.children()) {
      INFO(c.name);
      CHECK(c.pid == -1);
      if (c.name == "sleeps") CHECK(c.exit_code == 128 + SIGTERM);
      if (c.name == "killed") CHECK(c.exit_code == 0);  // on purpose
    }
  }
  ::unsetenv("WSR_SUPERVISOR_TEST");
  CHECK(cli::RunToEnd({"/bin/sh", "-c", "exit 7"}, dir + "/rc.log") == 7);
  fs::remove_all(dir);
}
