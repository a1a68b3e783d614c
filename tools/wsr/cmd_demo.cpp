// wsr demo — a whole team on this machine: every robot's five services as separate processes over DDS
// on loopback, replaying one run of a dataset, or stepping the simulator live (default); then every
// bearing against ground truth, and the localization.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "dds_options.hpp"
#include "demo_config.hpp"
#include "demo_report.hpp"
#include "demo_run.hpp"
#include "demo_team.hpp"
#include "exit_codes.hpp"
#include "process_supervisor.hpp"
#include "security_keystore.hpp"
#include "wsr/config/bearing_config.hpp"
#include "wsr/config/scenario_loader.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/core/error.hpp"

namespace wsr::cli {
namespace {

namespace fs = std::filesystem;

// The engine's own spellings of the subcarrier modes (its loader reads the value again).
std::vector<std::string> SubcarrierModeNames() {
  std::vector<std::string> names;
  for (const auto& choice : config::SubcarrierModeChoices()) names.push_back(choice.first);
  return names;
}

struct DemoArgs {
  DdsFlags dds;
  std::string dataset;
  std::string run;
  std::string scenario;
  std::string displacement = "t265";
  std::string work_dir;
  double speed = 2.0;
  double timeout_s = 0.0;  // 0: the run's length at the chosen speed + 30 s
  bool json = false;
  bool keep = false;
  bool repeat = false;
  bool team_mode = false;  // the engines publish every window's bearings unasked (auto_publish); no requests
  bool secure = false;     // a DDS Security keystore of the demo's own, every participant authenticated
  // simple: Fast DDS's default; server: every participant a client of a Discovery Server of the demo's own;
  // auto: server for teams larger than kAutoServerRobots (SIMPLE discovery does not scale to 20 on one host).
  std::string discovery = "auto";
  // Without --dataset: the services run the simulator live (source: simulated); with this flag they
  // replay the files `wsr simulate` wrote instead (same scenario, same numbers).
  bool replay_simulated = false;
  std::string subcarriers;                  // aoa-engine's subcarriers mode; "" = its default (all_slope_removed)
  std::optional<double> profile_tolerance;  // aoa-engine's profile_tolerance; unset = its default
  std::optional<int> streaming_links;       // aoa-engine's max_streaming_links; unset = its default
  std::optional<double> part_interval_s;    // pairing-service's part_interval_s; unset = its default
  DemoFaults faults;
};

// Progress lines: stdout, or stderr when stdout carries the JSON.
class Say {
 public:
  explicit Say(bool to_stderr) : to_stderr_(to_stderr) {}
  void operator()(const std::string& s) const {
    std::fprintf(to_stderr_ ? stderr : stdout, "%s\n", s.c_str());
    std::fflush(to_stderr_ ? stderr : stdout);
  }

 private:
  bool to_stderr_;
};

// A path given on the command line, made absolute (symlinks resolved): the services resolve a relative
// path in their config against the config's directory (the work directory), not where `wsr demo` ran.
std::string Absolute(const std::string& path) { return path.empty() ? path : fs::weakly_canonical(path).string(); }

// The build tree's own source checkout first (a build directory anywhere, not only under the checkout),
// then an installed copy.
std::string FindDefaultScenario() {
  const std::string self = SelfDir();
  std::vector<std::string> candidates;
  if (self.rfind(WSR_BUILD_TREE_DIR "/", 0) == 0) {
    candidates.push_back(std::string(WSR_SOURCE_TREE_DIR) + "/config/scenarios/default.yaml");
  }
  candidates.push_back(self + "/../etc/wsr/scenarios/default.yaml");
  candidates.push_back("/etc/wsr/scenarios/default.yaml");
  for (const std::string& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return Absolute(c);
  }
  return "";
}

// Without --dataset, one requester: simulates the scenario into WORK/sim (the team and its truth are that
// run's) and, unless --replay-simulated, has the team step the same scenario live. Several requesters: the
// team comes from the scenario itself (ResolveScenarioTeam) and steps it live. Returns the live team, or
// nullopt when the team is to be resolved from WORK/sim.
std::optional<DemoTeam> Simulate(DemoArgs& a, DemoSettings& settings, trajectory::TrajectoryFormat displacement,
                                 const Say& say) {
  if (a.scenario.empty()) a.scenario = FindDefaultScenario();
  if (a.scenario.empty()) {
    throw InputError("no --dataset given and config/scenarios/default.yaml not found (use --scenario FILE)");
  }
  const sim::Scenario scenario = config::LoadScenarioFile(a.scenario);
  if (scenario.RequesterIndices().size() > 1) {
    if (a.replay_simulated) {
      throw InputError("--replay-simulated: " + a.scenario +
                       " has several requesters; the demo replays a run of one (it steps them live)");
    }
    settings.scenario_file = a.scenario;
    return ResolveScenarioTeam(scenario, displacement);
  }
  a.dataset = a.work_dir + "/sim";
  say("simulating " + a.scenario + " into " + a.dataset);
  const int rc = RunToEnd({SelfPath(), "simulate", "--scenario", a.scenario, "--out", a.dataset, "--quiet"},
                          a.work_dir + "/simulate.log");
  if (rc != 0) {
    // `wsr simulate` exits 2 for a bad scenario: that is the demo's usage error too.
    const std::string why = "wsr simulate failed (see " + a.work_dir + "/simulate.log)";
    if (rc == kExitUsage) throw InputError(why);
    throw std::runtime_error(why);
  }
  if (!a.replay_simulated) settings.scenario_file = a.scenario;
  return std::nullopt;
}

// A live team resolved from WORK/sim: its requester "rx" is the scenario's requester, the rest keep their
// names.
void NameSimulatedRobots(DemoTeam& team, const sim::Scenario& scenario) {
  for (DemoRobot& r : team.robots) r.sim_name = r.moving ? scenario.robots.at(scenario.RequesterIndex()).name : r.name;
}

std::string MakeWorkDir(const std::string& given) {
  if (!given.empty()) {
    fs::create_directories(given);
    return given;
  }
  char tmpl[] = "/tmp/wsr-demo-XXXXXX";
  if (!::mkdtemp(tmpl)) throw std::runtime_error("cannot create a work directory in /tmp");
  return tmpl;
}

// `--discovery auto` uses the Discovery Server above this many robots: SIMPLE discovery answered every
// request of a 12-robot team on this 2-vCPU host but none of a 20-robot one (docs/performance.md).
constexpr std::size_t kAutoServerRobots = 8;

// A UDP port on 127.0.0.1 that nothing holds right now (the kernel's choice), for the Discovery Server:
// a fixed 11811 would collide with a user's own server or a second demo.
int FreeLoopbackUdpPort() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) throw std::runtime_error("--discovery server: cannot open a UDP socket");
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0;
  ::close(fd);
  if (!ok) throw std::runtime_error("--discovery server: no free UDP port on 127.0.0.1");
  return ntohs(addr.sin_port);
}

// Fast DDS's Discovery Server (Debian's fastdds-tools) on loopback, and ROS_DISCOVERY_SERVER set for this
// process and so for every service it starts: Fast DDS then makes each SIMPLE participant a client that
// announces itself to the server only, instead of to every participant and every port of the peers range
// (docs/dds.md, "Discovery at scale"). Returns "127.0.0.1:PORT".
//
// The server runs with a profile of its own (written to the work directory): loopback only, as the
// services' participants, and their 4 MB socket buffers. With the system's default receive buffer
// (212 KB on Debian) the start of a 20-robot team, 100 participants announcing some 1500 endpoints at once,
// overflowed the server's socket, and Fast DDS 2.9's server drops for good the endpoints of a participant
// whose own announcement it lost (docs/dds.md, pitfall 21).
std::string DiscoveryServerXml(const std::string& port) {
  return R"(<?xml version="1.0" encoding="UTF-8" ?>
<!-- written by wsr demo: the Discovery Server's participant (server id 0), loopback only -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>wsr_udp_loopback</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="wsr_discovery_server" is_default_profile="true">
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <userTransports><transport_id>wsr_udp_loopback</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <builtin>
          <discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address><port>)" +
         port + R"(</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
)";
}

std::string StartDiscoveryServer(const std::string& server, ProcessSupervisor& procs, const std::string& work_dir) {
  const std::string port = std::to_string(FreeLoopbackUdpPort());
  const std::string profile = work_dir + "/discovery-server.xml";
  WriteTextFile(profile, DiscoveryServerXml(port));
  // SIGINT: the server exits 0 on it (on SIGTERM it dies with 143, which would count as unclean).
  procs.Start("discovery-server", {server, "-i", "0", "-l", "127.0.0.1", "-p", port, "-x", profile},
              work_dir + "/discovery-server.log", {}, SIGINT);
  const std::string locator = "127.0.0.1:" + port;
  ::setenv("ROS_DISCOVERY_SERVER", locator.c_str(), 1);  // server id 0: the first (only) entry
  return locator;
}

void RunDemo(DemoArgs a) {
  const int64_t t_start_ns = MonotonicNs();
  const Say say(a.json);
  a.dataset = Absolute(a.dataset);
  a.scenario = Absolute(a.scenario);
  const auto displacement = trajectory::ParseTrajectoryFormat(a.displacement);
  if (!displacement) throw InputError("--displacement: unknown format '" + a.displacement + "'");
  const std::string server_exe = a.discovery != "simple" ? FindInPath("fast-discovery-server") : "";
  if (a.discovery == "server" && server_exe.empty()) {
    throw InputError("--discovery server: fast-discovery-server is not in PATH (Debian package fastdds-tools)");
  }
  if (a.discovery == "server" && a.secure) {
    throw InputError(
        "--discovery server with --secure: the server would run without DDS Security and could not "
        "authenticate the team");
  }

  DemoPlan plan;
  plan.timeout_s = a.timeout_s;
  plan.repeat = a.repeat;
  plan.faults = a.faults;
  DemoSettings& settings = plan.settings;
  // A domain of the demo's own unless --domain says otherwise.
  settings.domain_id = DomainFlag(a.dds).value_or(static_cast<int>(::getpid() % 100) + 1);
  settings.profiles_file = Absolute(ChosenProfiles(a.dds));
  if (!a.dds.security_enclave.empty()) {
    throw InputError("--security-enclave: wsr demo issues its team's enclaves itself (use --secure)");
  }
  if (a.team_mode && a.repeat) {
    throw InputError("--team-mode with --repeat: team mode reports each link's first window (no rounds to repeat)");
  }
  settings.auto_publish = a.team_mode;
  settings.speed = a.speed;
  settings.subcarriers = a.subcarriers;
  settings.profile_tolerance = a.profile_tolerance;
  settings.streaming_links = a.streaming_links;
  settings.part_interval_s = a.part_interval_s;
  plan.participant.name = "wsr/cli/demo";
  plan.participant.domain_id = settings.domain_id;
  plan.participant.profiles_file = settings.profiles_file;

  // A given dataset is checked before the work directory exists; a simulated one is written into it.
  std::optional<DemoTeam> team;
  const auto resolve = [&] {
    const std::vector<dataset::RunFiles> runs = dataset::FindRuns(a.dataset);
    const dataset::RunFiles& run = SelectRun(runs, a.run, a.dataset);
    team = ResolveDemoTeam(run, dataset::ReadDatasetConfig(a.dataset), *displacement);
  };
  if (!a.dataset.empty()) resolve();
  a.work_dir = MakeWorkDir(a.work_dir.empty() ? a.work_dir : fs::absolute(a.work_dir).string());
  plan.work_dir = a.work_dir;
  if (a.dataset.empty()) {
    team = Simulate(a, settings, *displacement, say);
    if (!team) {
      resolve();
      if (!settings.scenario_file.empty()) NameSimulatedRobots(*team, config::LoadScenarioFile(a.scenario));
    }
  }
  // Repeated rounds need one window per motion: each stop of 1 s closes it, as on a live robot. So do
  // several requesters (a robot's stream goes on while the others ask it); there the window closes after
  // 0.4 s of stillness, within the 0.5 s the simulated requester goes on asking after its drive
  // (radio.motion_margin_s), so that it closes while its robot still asks, as a live robot always does,
  // and its last packet is not up to a settle time old.
  const auto moving =
      std::count_if(team->robots.begin(), team->robots.end(), [](const DemoRobot& r) { return r.moving; });
  if (a.repeat) {
    settings.settle_s = 1.0;
  } else if (moving > 1) {
    settings.settle_s = 0.4;
  }
  settings.max_initial_peers_range = DemoPeersRange(team->robots.size());
  plan.participant.max_initial_peers_range = settings.max_initial_peers_range;
  if (a.secure) {
    // One keystore for this run: the team's robots, and the demo's own participant as an operator.
    const std::string keystore = a.work_dir + "/keystore";
    security::InitKeystore(keystore, {"wsr", {settings.domain_id, settings.domain_id}, 1});
    for (const DemoRobot& r : team->robots) {
      settings.security_enclaves[r.name] = security::AddMember(keystore, r.name, {security::Role::kRobot, 1});
    }
    plan.participant.security_enclave = security::AddMember(keystore, "demo", {security::Role::kOperator, 1});
  }
  ProcessSupervisor procs;
  // auto: the server for a large open team, unless the environment already names one (Fast DDS uses it).
  const bool use_server =
      a.discovery == "server" || (a.discovery == "auto" && team->robots.size() > kAutoServerRobots && !a.secure &&
                                  !server_exe.empty() && !std::getenv("ROS_DISCOVERY_SERVER"));
  const std::string discovery_server = use_server ? StartDiscoveryServer(server_exe, procs, a.work_dir) : "";
  if (a.discovery == "auto" && !use_server && team->robots.size() > kAutoServerRobots) {
    say("note: SIMPLE discovery for " + std::to_string(team->robots.size()) + " robots (" +
        (a.secure                              ? "--secure"
         : std::getenv("ROS_DISCOVERY_SERVER") ? "ROS_DISCOVERY_SERVER is set"
                                               : "no fast-discovery-server in PATH") +
        "); it may not cope with a team this large on one host");
  }
  const bool live = !settings.scenario_file.empty();
  for (const std::string& line : team->left_out) say(line);
  char speed_text[32];
  std::snprintf(speed_text, sizeof speed_text, "%g", a.speed);  // "x2", not std::to_string's "x2.000000"
  say("run " + team->location + "/" + team->run + ": " + std::to_string(team->robots.size()) + " robots, " +
      std::to_string(team->robots.size() * 5) + " service processes, DDS domain " + std::to_string(settings.domain_id) +
      (live ? ", simulator live at x" : ", replay speed x") + speed_text +
      (team->spatial ? ", 3D aperture (spatial steering)" : "") + (a.secure ? ", DDS Security on" : "") +
      (discovery_server.empty() ? "" : ", Discovery Server " + discovery_server) + ", work dir " + a.work_dir);

  const DemoOutcome outcome = RunDemoTeam(*team, plan, procs, [&say](const std::string& s) { say(s); });
  const nlohmann::json report = DemoReportJson(*team, outcome);
  if (!a.json) PrintDemoReport(report);

  procs.StopAll(3.0);
  double worst_s = 0.0;
  int unclean = 0;
  for (const auto& c : procs.children()) {
    worst_s = std::max(worst_s, c.stop_s);
    if (c.exit_code != 0) {
      ++unclean;
      say("service " + c.name + " exited with " + std::to_string(c.exit_code));
    }
  }
  say("\n" + std::to_string(procs.children().size()) + " processes stopped in " + std::to_string(worst_s).substr(0, 5) +
      " s (" + std::to_string(unclean) + " unclean); total " +
      std::to_string((MonotonicNs() - t_start_ns) * 1e-9).substr(0, 5) + " s");
  if (a.json) std::printf("%s\n", report.dump(2).c_str());
  const bool failed = AnyUnanswered(outcome) || unclean > 0;
  if (!a.keep && !failed) {
    std::error_code ec;
    fs::remove_all(a.work_dir, ec);
    if (ec) say("could not remove " + a.work_dir + ": " + ec.message());
  } else {
    say("configs and service logs kept in " + a.work_dir);
  }
  if (failed) throw CLI::RuntimeError(kExitFailure);
}

}  // namespace

void RegisterDemoCommand(CLI::App& app) {
  auto args = std::make_shared<DemoArgs>();
  auto* cmd =
      app.add_subcommand("demo", "Run a whole team on this machine: the simulator live (default) or a recorded run");
  cmd->add_option("--dataset", args->dataset, "Dataset root (default: simulate config/scenarios/default.yaml)");
  cmd->add_option("--run", args->run, "Run stamp or location directory (default: the first run)");
  cmd->add_option("--scenario", args->scenario, "Simulator scenario when no --dataset is given");
  cmd->add_option("--displacement", args->displacement, "Pose source of the moving robot: t265, mocap or odom")
      ->check(CLI::IsMember({"t265", "mocap", "odom"}));
  cmd->add_option("--speed", args->speed, "Replay speed factor (default 2; 1 = recorded pace)")
      ->check(CLI::Range(0.1, 100.0));
  cmd->add_option("--timeout", args->timeout_s,
                  "Give up on answers after S seconds (default 0: the run's length at the chosen speed + 30 s)")
      ->check(CLI::Range(0.0, 86400.0));
  cmd->add_option("--work-dir", args->work_dir, "Where configs and service logs go (default: a new /tmp dir)");
  cmd->add_flag("--keep", args->keep, "Keep the work directory");
  cmd->add_flag("--secure", args->secure,
                "DDS Security: a keystore for this run (work dir), every robot and the demo authenticated, "
                "each robot allowed to publish only its own topics, all data encrypted (docs/security.md)");
  cmd->add_option("--discovery", args->discovery,
                  "DDS discovery: simple (Fast DDS's default), server (a Fast DDS Discovery Server on 127.0.0.1, "
                  "fast-discovery-server, every participant its client) or auto (default: server for teams of more "
                  "than 8 robots, whose SIMPLE discovery grows with the team squared)")
      ->check(CLI::IsMember({"auto", "simple", "server"}));
  cmd->add_flag("--json", args->json, "End with one JSON object on stdout");
  cmd->add_flag("--repeat", args->repeat,
                "After the first round, request every moving robot's next motion again each time a round is "
                "answered, until the run ends (soak runs)");
  cmd->add_flag("--team-mode", args->team_mode,
                "Team mode: every robot's aoa-engine publishes its bearings to all neighbours after each of its "
                "motion windows (aoa_engine.auto_publish) and the demo asks nothing; reports each link's first");
  cmd->add_option("--subcarriers", args->subcarriers,
                  "aoa-engine subcarriers: all_slope_removed (default: all 30, as ~8 eigen-channel profiles per link; "
                  "most accurate) or centre (one profile per link)")
      ->check(CLI::IsMember(SubcarrierModeNames(), CLI::ignore_case));
  cmd->add_option("--profile-tolerance", args->profile_tolerance,
                  "aoa-engine profile_tolerance: eigen-channel profile error bound, fraction of the maximum "
                  "(default 0.01; 0 = every subcarrier)")
      ->check(CLI::Range(0.0, wsr::config::kMaxProfileTolerance));
  cmd->add_option("--streaming-links", args->streaming_links,
                  "aoa-engine max_streaming_links: links whose profile is summed while their window is open "
                  "(default 4; 0 = every profile at the window's close)")
      ->check(CLI::Range(0, 1000));
  cmd->add_option("--part-interval-s", args->part_interval_s,
                  "pairing-service part_interval_s: how often an open window's new pairs are sent for the aoa-engine "
                  "to sum while it is open (default 0 = off: only the complete window at its close)")
      ->check(CLI::Range(0.0, 60.0));
  cmd->add_flag("--replay-simulated", args->replay_simulated,
                "Without --dataset: replay the simulated run's files instead of running the simulator live");
  cmd->add_option("--fault-restart-engine-after", args->faults.restart_engine_after_s,
                  "Fault injection: kill and restart the moving robot's aoa-engine after S s of replay");
  cmd->add_option("--fault-stop-csi", args->faults.stop_csi_robot, "Fault injection: kill this robot's csi-capture");
  cmd->add_option("--fault-stop-csi-after", args->faults.stop_csi_after_s, "... after S s of replay (default 1)");
  AddDdsFlags(cmd, args->dds);
  cmd->callback(Guarded("demo", [args] { RunDemo(*args); }));
}

}  // namespace wsr::cli
