// wsr request | echo | status | demo: the command-line side of the DDS system.
// Every participant here is loopback-only unless --profiles names another Fast DDS XML profile.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "wsr/config/scenario_loader.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/error.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/dataset/dataset_layout.hpp"
#include "wsr/dds/codes.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/topics.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::cli {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

[[noreturn]] void Die(const std::string& message, int code = 1) {
  std::fprintf(stderr, "wsr: error: %s\n", message.c_str());
  throw CLI::RuntimeError(code);
}

struct DdsFlags {
  int domain_id = -1;  // -1: $WSR_DDS_DOMAIN or 0
  std::string profiles_file;
};

void AddDdsFlags(CLI::App* cmd, DdsFlags& flags) {
  cmd->add_option("--domain", flags.domain_id, "DDS domain id 0..101 (default $WSR_DDS_DOMAIN or 0)")
      ->check(CLI::Range(0, 101));
  cmd->add_option("--profiles", flags.profiles_file,
                  "Fast DDS XML profiles (default: built-in loopback-only participant)");
}

dds::ParticipantOptions Options(const DdsFlags& flags, const std::string& name) {
  dds::ParticipantOptions o;
  o.domain_id = flags.domain_id;
  if (o.domain_id < 0) {
    const char* env = std::getenv("WSR_DDS_DOMAIN");
    const auto d = dds::ParseDomainId(env ? env : "0");
    if (!d)
      Die(std::string("$WSR_DDS_DOMAIN: '") + env + "' is not a domain id 0.." + std::to_string(dds::kMaxDomainId), 2);
    o.domain_id = *d;
  }
  if (flags.profiles_file.empty()) {
    const char* env = std::getenv("WSR_DDS_PROFILES_FILE");
    if (env) o.profiles_file = env;
  } else {
    o.profiles_file = flags.profiles_file;
  }
  o.name = name;
  return o;
}

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string Requester() { return "wsr-cli-" + std::to_string(::getpid()); }

json BearingJson(const wsr::msg::Bearing& b) {
  json peaks = json::array();
  for (const auto& p : b.top_peaks()) {
    peaks.push_back(
        {{"azimuth_deg", p.azimuth_deg()}, {"elevation_deg", p.elevation_deg()}, {"magnitude", p.magnitude()}});
  }
  return {{"request_id", b.request_id()},
          {"requester", b.requester()},
          {"robot", b.robot()},
          {"neighbour", b.neighbour()},
          {"window_id", b.window_id()},
          {"status", b.status()},
          {"status_name", dds::ToString(static_cast<dds::BearingCode>(b.status()))},
          {"status_message", b.status_message()},
          {"azimuth_deg", b.azimuth_deg()},
          {"elevation_deg", b.elevation_deg()},
          {"profile_variance", b.profile_variance()},
          {"accepted", b.accepted()},
          {"top_peaks", peaks},
          {"packets_forward", b.packets_forward()},
          {"packets_reverse", b.packets_reverse()},
          {"packets_used", b.packets_used()},
          {"compute_time_ms", b.compute_time_ms()},
          {"start_position_m", {b.start_position().x(), b.start_position().y(), b.start_position().z()}},
          {"aperture_centroid_m", {b.aperture_centroid().x(), b.aperture_centroid().y(), b.aperture_centroid().z()}}};
}

// ---- wsr request --------------------------------------------------------------------------------

struct RequestArgs {
  DdsFlags dds;
  std::string robot, neighbour, mode = "latest";
  double timeout_s = 10.0;
  bool json = false;
};

void RunRequest(const RequestArgs& a) {
  if (!dds::IsValidRobotName(a.robot)) Die("--robot '" + a.robot + "' is not a robot name", 2);
  dds::Participant participant(Options(a.dds, "wsr/cli/request"));
  dds::Notifier notifier;
  auto answers = participant.CreateReader<wsr::msg::Bearing, wsr::msg::BearingPubSubType>(
      dds::kBearingTopic, dds::TopicKind::kBearing, 1024, &notifier);
  auto writer = participant.CreateWriter<wsr::msg::BearingRequest, wsr::msg::BearingRequestPubSubType>(
      dds::kBearingRequestTopic, dds::TopicKind::kBearingRequest);
  const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<int>(a.timeout_s * 1000));
  // The request is TRANSIENT_LOCAL, so an engine that matches later still receives it; waiting for a
  // match first only makes "no engine" diagnosable.
  writer->WaitForReaders(1, std::chrono::milliseconds(static_cast<int>(std::min(a.timeout_s, 5.0) * 1000)));
  wsr::msg::BearingRequest r;
  r.header().stamp(dds::WallClockNow());
  r.request_id(static_cast<uint32_t>(Clock::now().time_since_epoch().count() & 0x7fffffff));
  r.requester(Requester());
  r.robot(a.robot);
  r.neighbour(a.neighbour);
  r.mode(static_cast<uint8_t>(a.mode == "next" ? dds::RequestMode::kNextMotion : dds::RequestMode::kLatest));
  r.timeout_s(a.timeout_s);
  writer->Write(r);
  std::set<std::string> waiting;
  bool all = a.neighbour.empty();
  if (!all) waiting.insert(a.neighbour);
  int got = 0;
  while (Clock::now() < deadline) {
    notifier.Wait(std::chrono::milliseconds(50));
    for (auto& [b, rx_ns] : answers->queue().TakeAll()) {
      if (b.requester() != r.requester() || b.request_id() != r.request_id()) continue;
      ++got;
      const double latency_ms = (rx_ns - dds::TimeToNs(b.last_packet_received())) * 1e-6;
      if (a.json) {
        json j = BearingJson(b);
        if (b.last_packet_received().sec() > 0) j["latency_ms"] = latency_ms;
        std::printf("%s\n", j.dump().c_str());
      } else if (b.status() == 0) {
        std::printf("%s -> %s: azimuth %.2f deg, elevation %.2f deg, variance %.3f (%s), %u packets used, window %u\n",
                    b.robot().c_str(), b.neighbour().c_str(), b.azimuth_deg(), b.elevation_deg(), b.profile_variance(),
                    b.accepted() ? "accepted" : "rejected", b.packets_used(), b.window_id());
      } else {
        std::printf("%s -> %s: %s: %s\n", b.robot().c_str(), b.neighbour().c_str(),
                    dds::ToString(static_cast<dds::BearingCode>(b.status())), b.status_message().c_str());
      }
      std::fflush(stdout);
      waiting.erase(b.neighbour());
      if (!all && waiting.empty()) return;
    }
  }
  if (got == 0) Die("no answer from robot " + a.robot + "'s aoa-engine within " + std::to_string(a.timeout_s) + " s");
}

// ---- wsr echo -----------------------------------------------------------------------------------

struct EchoArgs {
  DdsFlags dds;
  std::string topic;
  int count = 0;
  double timeout_s = 0.0;
};

template <typename T, typename PubSub, typename Print>
void Echo(const EchoArgs& a, dds::TopicKind kind, Print print) {
  dds::Participant participant(Options(a.dds, "wsr/cli/echo"));
  dds::Notifier notifier;
  auto reader = participant.CreateReader<T, PubSub>(a.topic, kind, 100000, &notifier);
  const auto start = Clock::now();
  int n = 0;
  while (a.timeout_s <= 0 || Seconds(Clock::now() - start) < a.timeout_s) {
    notifier.Wait(std::chrono::milliseconds(50));
    for (auto& [msg, rx_ns] : reader->queue().TakeAll()) {
      (void)rx_ns;
      std::printf("%s\n", print(msg).dump().c_str());
      std::fflush(stdout);
      if (a.count > 0 && ++n >= a.count) return;
    }
  }
}

json TimeJson(const builtin_interfaces::msg::Time& t) { return dds::FromTimeMsg(t); }

void RunEcho(const EchoArgs& a) {
  const std::string& t = a.topic;
  auto ends = [&](const std::string& s) {
    return t.size() >= s.size() && t.compare(t.size() - s.size(), s.size(), s) == 0;
  };
  if (t == dds::kBearingTopic) {
    Echo<wsr::msg::Bearing, wsr::msg::BearingPubSubType>(a, dds::TopicKind::kBearing, BearingJson);
  } else if (t == dds::kBearingRequestTopic) {
    Echo<wsr::msg::BearingRequest, wsr::msg::BearingRequestPubSubType>(
        a, dds::TopicKind::kBearingRequest, [](const auto& r) {
          return json{{"request_id", r.request_id()}, {"requester", r.requester()}, {"robot", r.robot()},
                      {"neighbour", r.neighbour()},   {"mode", r.mode()},           {"timeout_s", r.timeout_s()}};
        });
  } else if (t == dds::kStatusTopic) {
    Echo<wsr::msg::ServiceStatus, wsr::msg::ServiceStatusPubSubType>(a, dds::TopicKind::kStatus, [](const auto& s) {
      json c = json::object();
      for (const auto& k : s.counters()) c[k.name()] = k.value();
      return json{{"robot", s.robot()},
                  {"service", s.service()},
                  {"pid", s.pid()},
                  {"state", dds::ToString(static_cast<dds::ServiceState>(s.state()))},
                  {"detail", s.detail()},
                  {"received", s.received()},
                  {"published", s.published()},
                  {"dropped", s.dropped()},
                  {"rejected", s.rejected()},
                  {"errors", s.errors()},
                  {"counters", c}};
    });
  } else if (t == dds::kLocalizationTopic) {
    Echo<wsr::msg::Localization, wsr::msg::LocalizationPubSubType>(a, dds::TopicKind::kLocalization, [](const auto& l) {
      return json{{"robot", l.robot()},
                  {"window_id", l.window_id()},
                  {"ok", l.ok()},
                  {"status", l.status_message()},
                  {"position_m", {l.x_m(), l.y_m()}},
                  {"rays_used", l.rays_used()},
                  {"neighbours", l.neighbours_used()}};
    });
  } else if (t == dds::kAoaProfileTopic) {
    Echo<wsr::msg::AoaProfile, wsr::msg::AoaProfilePubSubType>(a, dds::TopicKind::kAoaProfile, [](const auto& p) {
      return json{{"robot", p.robot()},         {"neighbour", p.neighbour()}, {"request_id", p.request_id()},
                  {"n_azimuth", p.n_azimuth()}, {"n_polar", p.n_polar()},     {"values", p.values().size()}};
    });
  } else if (ends("/csi")) {
    Echo<wsr::msg::CsiFrame, wsr::msg::CsiFramePubSubType>(a, dds::TopicKind::kCsi, [](const auto& f) {
      return json{{"robot", f.robot()},
                  {"frame_seq", f.frame_seq()},
                  {"peer_mac", f.peer_mac()},
                  {"packet_id", f.packet_id()},
                  {"host_time", TimeJson(f.host_time())},
                  {"nrx", f.nrx()},
                  {"ntx", f.ntx()},
                  {"rssi_db", {f.rssi_a_db(), f.rssi_b_db(), f.rssi_c_db()}},
                  {"payload_bytes", f.payload().size()}};
    });
  } else if (ends("/pose")) {
    Echo<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(
        a, dds::TopicKind::kPose, [](const auto& p) {
          const auto& q = p.pose().position();
          return json{{"stamp", TimeJson(p.header().stamp())},
                      {"frame_id", p.header().frame_id()},
                      {"position_m", {q.x(), q.y(), q.z()}}};
        });
  } else if (ends("/pose_estimate")) {
    Echo<geometry_msgs::msg::PoseWithCovarianceStamped, geometry_msgs::msg::PoseWithCovarianceStampedPubSubType>(
        a, dds::TopicKind::kPoseEstimate, [](const auto& p) {
          const auto& q = p.pose().pose().position();
          return json{
              {"frame_id", p.header().frame_id()},
              {"position_m", {q.x(), q.y()}},
              {"covariance_xx_xy_yy", {p.pose().covariance()[0], p.pose().covariance()[1], p.pose().covariance()[7]}}};
        });
  } else if (ends("/link_window")) {
    Echo<wsr::msg::LinkWindow, wsr::msg::LinkWindowPubSubType>(a, dds::TopicKind::kLinkWindow, [](const auto& w) {
      return json{{"robot", w.robot()},
                  {"neighbour", w.neighbour()},
                  {"window_id", w.window_id()},
                  {"status", w.status()},
                  {"pairs", w.packet_time_s().size()},
                  {"poses", w.pose_time_s().size()},
                  {"packets_forward", w.packets_forward()},
                  {"packets_reverse", w.packets_reverse()}};
    });
  } else {
    Die("unknown topic '" + t +
            "' (rt/wsr/bearing, rt/wsr/bearing_request, rt/wsr/status, rt/wsr/localization, "
            "rt/wsr/aoa_profile, rt/wsr/<robot>/{csi,pose,pose_estimate,link_window})",
        2);
  }
}

// ---- wsr status ---------------------------------------------------------------------------------

struct StatusArgs {
  DdsFlags dds;
  double listen_s = 2.5;
  bool json = false;
};

void RunStatus(const StatusArgs& a) {
  dds::Participant participant(Options(a.dds, "wsr/cli/status"));
  dds::Notifier notifier;
  auto reader = participant.CreateReader<wsr::msg::ServiceStatus, wsr::msg::ServiceStatusPubSubType>(
      dds::kStatusTopic, dds::TopicKind::kStatus, 10000, &notifier);
  std::map<std::tuple<std::string, std::string, uint32_t>, wsr::msg::ServiceStatus> latest;
  const auto start = Clock::now();
  while (Seconds(Clock::now() - start) < a.listen_s) {
    notifier.Wait(std::chrono::milliseconds(50));
    for (auto& [s, rx] : reader->queue().TakeAll()) {
      (void)rx;
      latest[{s.robot(), s.service(), s.pid()}] = s;
    }
  }
  json out = json::array();
  if (!a.json) {
    std::printf("%-8s %-16s %7s %-9s %9s %9s %7s %8s %6s  %s\n", "robot", "service", "pid", "state", "received",
                "published", "dropped", "rejected", "errors", "detail");
  }
  for (const auto& [key, s] : latest) {
    if (a.json) {
      json c = json::object();
      for (const auto& k : s.counters()) c[k.name()] = k.value();
      out.push_back({{"robot", s.robot()},
                     {"service", s.service()},
                     {"pid", s.pid()},
                     {"state", dds::ToString(static_cast<dds::ServiceState>(s.state()))},
                     {"uptime_s", s.uptime_s()},
                     {"received", s.received()},
                     {"published", s.published()},
                     {"dropped", s.dropped()},
                     {"rejected", s.rejected()},
                     {"errors", s.errors()},
                     {"detail", s.detail()},
                     {"counters", c}});
    } else {
      std::printf("%-8s %-16s %7u %-9s %9llu %9llu %7llu %8llu %6llu  %s\n", s.robot().c_str(), s.service().c_str(),
                  s.pid(), dds::ToString(static_cast<dds::ServiceState>(s.state())),
                  static_cast<unsigned long long>(s.received()), static_cast<unsigned long long>(s.published()),
                  static_cast<unsigned long long>(s.dropped()), static_cast<unsigned long long>(s.rejected()),
                  static_cast<unsigned long long>(s.errors()), s.detail().c_str());
    }
  }
  if (a.json) std::printf("%s\n", out.dump(2).c_str());
  if (latest.empty() && !a.json)
    std::printf("(no service heard on domain %d within %.1f s)\n", Options(a.dds, "").domain_id, a.listen_s);
}

// ---- wsr demo -----------------------------------------------------------------------------------

std::string SelfDir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  std::string p(buf);
  return p.substr(0, p.find_last_of('/'));
}

bool IsExecutable(const std::string& p) { return ::access(p.c_str(), X_OK) == 0; }

// Installed: next to 'wsr'. Build tree: <build>/services/<svc>/wsr-<svc>. $WSR_SERVICES_DIR wins.
std::string FindService(const std::string& svc) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("WSR_SERVICES_DIR")) {
    candidates.push_back(std::string(env) + "/wsr-" + svc);
    candidates.push_back(std::string(env) + "/" + svc + "/wsr-" + svc);
  }
  const std::string self = SelfDir();
  candidates.push_back(self + "/wsr-" + svc);
  candidates.push_back(self + "/../../services/" + svc + "/wsr-" + svc);
  for (const auto& c : candidates) {
    if (IsExecutable(c)) return c;
  }
  Die("cannot find wsr-" + svc + " (looked next to wsr and in the build tree; set WSR_SERVICES_DIR)");
}

struct Child {
  std::string name;
  pid_t pid = -1;
  int exit_code = -1;
  double stop_s = 0.0;
};

pid_t Spawn(const std::vector<std::string>& argv, const std::string& log_path) {
  const pid_t pid = ::fork();
  if (pid < 0) Die("fork failed");
  if (pid == 0) {
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    // The demo's own signal mask must not leak into the services.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    std::_Exit(127);
  }
  return pid;
}

// SIGTERM, then waits; SIGKILL after 'grace'. Records each exit code and stop time.
void StopAll(std::vector<Child>& children, double grace_s) {
  for (auto& c : children) {
    if (c.pid > 0) ::kill(c.pid, SIGTERM);
  }
  const auto start = Clock::now();
  for (auto& c : children) {
    if (c.pid <= 0) continue;
    int status = 0;
    while (true) {
      const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
      if (r == c.pid) {
        c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        c.stop_s = Seconds(Clock::now() - start);
        break;
      }
      if (Seconds(Clock::now() - start) > grace_s) {
        ::kill(c.pid, SIGKILL);
        ::waitpid(c.pid, &status, 0);
        c.exit_code = 137;
        c.stop_s = Seconds(Clock::now() - start);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    c.pid = -1;
  }
}

struct DemoArgs {
  DdsFlags dds;
  std::string dataset;
  std::string run;
  std::string scenario;
  std::string displacement = "t265";
  std::string work_dir;
  double speed = 2.0;
  double timeout_s = 120.0;
  bool json = false;
  bool keep = false;
  // Without --dataset: the services run the simulator live (source: simulated); with this flag they
  // replay the files `wsr simulate` wrote instead (same scenario, same numbers).
  bool replay_simulated = false;
  std::string subcarriers;  // aoa-engine's subcarriers mode; "" = its default (all_slope_removed)
  // Fault injection (tests and demonstrations): SIGKILL the first moving robot's aoa-engine this long
  // after the replay started and start a new one; SIGKILL one robot's csi-capture for good.
  double restart_engine_after_s = -1.0;
  std::string stop_csi_robot;
  double stop_csi_after_s = 1.0;
};

struct DemoRobot {
  std::string name;
  MacAddress mac{};
  std::string csi_path;
  std::optional<Eigen::Vector3d> position_m;  // static robots: ground truth
  bool moving = false;
  double csi_first_s = 0.0;
};

std::string MacText(const MacAddress& m) { return FormatMac(m); }

std::string Quote(const std::string& s) {
  json j = s;
  return j.dump();
}

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream o;
  o.precision(17);
  o << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return o.str();
}

double FirstHostTime(const std::string& dat) {
  const DatReadResult r = ReadDatFile(dat);
  for (const auto& rec : r.records) {
    if (rec.format == RecordFormat::kWsr) return rec.HostTimeS();
  }
  return 0.0;
}

std::string FindScenarioDefault() {
  const std::string self = SelfDir();
  for (const std::string& c :
       {self + "/../../../config/scenarios/default.yaml", self + "/../etc/wsr/scenarios/default.yaml",
        std::string("/etc/wsr/scenarios/default.yaml")}) {
    if (::access(c.c_str(), R_OK) == 0) return c;
  }
  return "";
}

void RunDemo(DemoArgs a) {
  const auto t_start = Clock::now();
  auto say = [&](const std::string& s) {
    if (!a.json) {
      std::printf("%s\n", s.c_str());
      std::fflush(stdout);
    } else {
      std::fprintf(stderr, "%s\n", s.c_str());
    }
  };
  // Work directory for configs and service logs.
  if (a.work_dir.empty()) {
    char tmpl[] = "/tmp/wsr-demo-XXXXXX";
    if (!::mkdtemp(tmpl)) Die("cannot create a work directory in /tmp");
    a.work_dir = tmpl;
  } else {
    ::mkdir(a.work_dir.c_str(), 0755);
  }
  const int domain = a.dds.domain_id >= 0 ? a.dds.domain_id : static_cast<int>(::getpid() % 100) + 1;
  a.dds.domain_id = domain;

  // The dataset: given, or simulated from the scenario. A simulated team also runs live: its
  // csi-capture and pose-provider step the same scenario, and the files written here give the
  // ground truth (and equal what the live sources publish).
  bool live_sim = false;
  std::string sim_requester;
  if (a.dataset.empty()) {
    if (a.scenario.empty()) a.scenario = FindScenarioDefault();
    if (a.scenario.empty())
      Die("no --dataset given and config/scenarios/default.yaml not found (use --scenario FILE)", 2);
    a.dataset = a.work_dir + "/sim";
    say("simulating " + a.scenario + " into " + a.dataset);
    char self[4096];
    const ssize_t n = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
    self[n > 0 ? n : 0] = '\0';
    const pid_t pid = Spawn({self, "simulate", "--scenario", a.scenario, "--out", a.dataset, "--quiet"},
                            a.work_dir + "/simulate.log");
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      Die("wsr simulate failed (see " + a.work_dir + "/simulate.log)");
    live_sim = !a.replay_simulated;
    if (live_sim) {
      char resolved[4096];
      if (::realpath(a.scenario.c_str(), resolved)) a.scenario = resolved;
      const sim::Scenario scenario = config::LoadScenarioFile(a.scenario);
      sim_requester = scenario.robots.at(scenario.RequesterIndex()).name;
    }
  }
  std::vector<dataset::RunFiles> runs = dataset::FindRuns(a.dataset);
  const dataset::RunFiles* run = &runs.front();
  if (!a.run.empty()) {
    run = nullptr;
    for (const auto& r : runs) {
      if (r.run == a.run || r.location == a.run || r.location + "/" + r.run == a.run) {
        run = &r;
        break;
      }
    }
    if (!run) Die("no run '" + a.run + "' under " + a.dataset, 2);
  }
  const auto disp = ParseTrajectoryFormat(a.displacement);
  if (!disp || !run->trajectories.count(*disp))
    Die("run " + run->run + " has no '" + a.displacement + "' trajectory", 2);
  if (!run->trajectories.count(TrajectoryFormat::kMocap))
    Die("run " + run->run + " has no mocap trajectory (ground truth)", 2);
  if (run->groundtruth_path.empty()) Die("run " + run->run + " has no groundtruth_positions.json", 2);
  const dataset::GroundTruth gt = dataset::ReadGroundTruth(run->groundtruth_path);
  const dataset::DatasetConfig dcfg = dataset::ReadDatasetConfig(a.dataset);

  // The team: the moving robot "rx" and one static robot per neighbour log.
  std::vector<DemoRobot> team;
  DemoRobot rx;
  rx.name = "rx";
  rx.moving = true;
  rx.csi_path = run->rx_csi_path;
  std::vector<std::vector<CsiRecord>> tx_logs;
  for (const auto& nf : run->neighbours) tx_logs.push_back(ReadDatFile(nf.csi_path).records);
  rx.mac = dcfg.rx_mac ? *dcfg.rx_mac : dataset::InferRxMac(tx_logs);
  rx.csi_first_s = FirstHostTime(rx.csi_path);
  team.push_back(rx);
  const std::vector<CsiRecord> rx_log = ReadDatFile(run->rx_csi_path).records;
  for (std::size_t i = 0; i < run->neighbours.size(); ++i) {
    const auto& nf = run->neighbours[i];
    DemoRobot r;
    r.name = nf.name;
    r.csi_path = nf.csi_path;
    if (dcfg.neighbour_macs.count(nf.name)) {
      r.mac = dcfg.neighbour_macs.at(nf.name);
    } else if (const auto m = dataset::InferNeighbourMac(rx_log, tx_logs[i], rx.mac)) {
      r.mac = *m;
    } else {
      say("skipping " + nf.name + ": cannot identify its MAC");
      continue;
    }
    if (gt.neighbour_positions_m.count(nf.name)) r.position_m = gt.neighbour_positions_m.at(nf.name);
    r.csi_first_s = FirstHostTime(nf.csi_path);
    team.push_back(r);
  }

  // Ground truth: the moving robot's mocap position at the start of its motion (as `wsr eval`).
  const auto mocap = ReadTrajectoryFile(run->trajectories.at(TrajectoryFormat::kMocap), TrajectoryFormat::kMocap);
  const MotionSegment seg = DetectMotionSegment(mocap);
  // A ground robot's aperture is planar; a drone's is not and needs spatial steering (azimuth and
  // elevation). 10 cm of height change over the motion tells them apart.
  double z_min = 1e9, z_max = -1e9;
  for (std::size_t i = seg.empty() ? 0 : seg.begin; i < (seg.empty() ? mocap.size() : seg.end); ++i) {
    z_min = std::min(z_min, mocap[i].position_m.z());
    z_max = std::max(z_max, mocap[i].position_m.z());
  }
  const bool spatial = z_max - z_min > 0.10;
  const Eigen::Vector3d rx_start = mocap[seg.empty() ? 0 : seg.begin].position_m;
  const Eigen::Vector3d offset =
      dcfg.antenna_offset_m.count(*disp) ? dcfg.antenna_offset_m.at(*disp) : dataset::DefaultAntennaOffset(*disp);
  const auto traj = ReadTrajectoryFile(run->trajectories.at(*disp), *disp);
  // Replay alignment: the moving robot's trajectory and CSI share its clock; the neighbours' logs start
  // with the same lead as the moving robot's CSI has over its trajectory.
  const double rx_ref = std::min(traj.front().t_s, rx.csi_first_s > 0 ? rx.csi_first_s : traj.front().t_s);
  const double lead_s = rx.csi_first_s > 0 ? rx.csi_first_s - rx_ref : 0.0;
  const double duration_s = std::max(traj.back().t_s, rx.csi_first_s) - rx_ref;

  say("run " + run->location + "/" + run->run + ": " + std::to_string(team.size()) + " robots, " +
      std::to_string(team.size() * 5) + " service processes, DDS domain " + std::to_string(domain) +
      (live_sim ? ", simulator live at x" : ", replay speed x") + std::to_string(a.speed) +
      (spatial ? ", 3D aperture (spatial steering)" : "") + ", work dir " + a.work_dir);

  auto write_config = [&](const DemoRobot& r, bool replay_phase, int64_t start_ms) {
    const std::string path = a.work_dir + "/" + r.name + (replay_phase ? "-replay" : "") + ".yaml";
    std::ofstream o(path);
    o.precision(17);
    o << "# generated by wsr demo for " << run->location << "/" << run->run << "\n";
    o << "robot:\n  name: " << r.name << "\n  mac: \"" << MacText(r.mac) << "\"\n  neighbours:\n";
    for (const auto& nb : team) {
      if (nb.name == r.name) continue;
      o << "    - name: " << nb.name << "\n      mac: \"" << MacText(nb.mac) << "\"\n";
      if (nb.position_m) o << "      position_m: " << Vec(*nb.position_m) << "\n";
    }
    o << "dds:\n  domain_id: " << domain << "\n";
    if (!a.dds.profiles_file.empty()) o << "  profiles_file: " << Quote(a.dds.profiles_file) << "\n";
    if (live_sim) {
      const std::string sim_name = r.moving ? sim_requester : r.name;
      o << "csi_capture:\n  source: simulated\n  wait_for_readers: " << team.size()
        << "\n  wait_for_readers_timeout_s: 10\n  simulated:\n    scenario_file: " << Quote(a.scenario)
        << "\n    robot: " << sim_name << "\n    speed_factor: " << a.speed << "\n    start_at_unix_ms: " << start_ms
        << "\n";
      o << "pose_provider:\n  wait_for_readers: 1\n  source: simulated\n";
      if (r.moving) o << "  antenna_offset_m: " << Vec(offset) << "\n";
      o << "  simulated:\n    scenario_file: " << Quote(a.scenario) << "\n    robot: " << sim_name
        << "\n    sensor: " << ToString(*disp) << "\n    speed_factor: " << a.speed
        << "\n    start_at_unix_ms: " << start_ms << "\n";
    } else {
      const double ref = r.moving ? rx_ref : r.csi_first_s - lead_s;
      o << "csi_capture:\n  source: dat_replay\n  wait_for_readers: " << team.size()
        << "\n  wait_for_readers_timeout_s: 10\n  dat_replay:\n    file: " << Quote(r.csi_path)
        << "\n    speed_factor: " << a.speed << "\n    reference_time_s: " << (ref > 0 ? ref : 0.0)
        << "\n    start_at_unix_ms: " << start_ms << "\n";
      o << "pose_provider:\n  wait_for_readers: 1\n";
      if (r.moving) {
        o << "  source: trajectory_file\n  antenna_offset_m: " << Vec(offset)
          << "\n  trajectory_file:\n    file: " << Quote(run->trajectories.at(*disp))
          << "\n    format: " << ToString(*disp) << "\n    speed_factor: " << a.speed
          << "\n    reference_time_s: " << rx_ref << "\n    start_at_unix_ms: " << start_ms << "\n";
      } else {
        o << "  source: static\n  static:\n    position_m: " << Vec(r.position_m.value_or(Eigen::Vector3d::Zero()))
          << "\n    rate_hz: 2\n";
      }
    }
    o << "pairing_service:\n  idle_close_s: 1.0\n  reverse_wait_s: 3.0\n  stale_neighbour_s: 2.0\n";
    o << "aoa_engine:\n  auto_publish: false\n  bearing:\n    channel: " << gt.channel << "\n    threads: 2\n";
    if (spatial) o << "    method: spatial\n";
    if (!a.subcarriers.empty()) o << "    subcarriers: " << a.subcarriers << "\n";
    o << "localizer:\n  neighbour_positions: config\n";
    return path;
  };

  std::vector<Child> children;
  auto launch = [&](const DemoRobot& r, const std::string& svc, const std::string& config) {
    Child c;
    c.name = r.name + "/" + svc;
    c.pid = Spawn({FindService(svc), "--config", config}, a.work_dir + "/" + r.name + "-" + svc + ".log");
    children.push_back(c);
  };

  dds::Participant participant(Options(a.dds, "wsr/cli/demo"));
  dds::Notifier notifier;
  auto statuses = participant.CreateReader<wsr::msg::ServiceStatus, wsr::msg::ServiceStatusPubSubType>(
      dds::kStatusTopic, dds::TopicKind::kStatus, 100000, &notifier);
  auto bearings = participant.CreateReader<wsr::msg::Bearing, wsr::msg::BearingPubSubType>(
      dds::kBearingTopic, dds::TopicKind::kBearing, 10000, &notifier);
  auto localizations = participant.CreateReader<wsr::msg::Localization, wsr::msg::LocalizationPubSubType>(
      dds::kLocalizationTopic, dds::TopicKind::kLocalization, 10000, &notifier);
  auto requests = participant.CreateWriter<wsr::msg::BearingRequest, wsr::msg::BearingRequestPubSubType>(
      dds::kBearingRequestTopic, dds::TopicKind::kBearingRequest);

  int exit_code = 0;
  json out = {{"bearings", json::array()}, {"localizations", json::array()}};
  try {
    // Phase 1: the consumers, so that nothing the replay publishes is missed.
    for (const auto& r : team) {
      const std::string cfg = write_config(r, false, 0);
      for (const char* svc : {"pairing-service", "aoa-engine", "localizer"}) launch(r, svc, cfg);
    }
    std::set<std::string> up;
    const auto wait_start = Clock::now();
    while (up.size() < team.size() * 3 && Seconds(Clock::now() - wait_start) < 30.0) {
      notifier.Wait(std::chrono::milliseconds(50));
      for (auto& [s, rx_ns] : statuses->queue().TakeAll()) {
        (void)rx_ns;
        up.insert(s.robot() + "/" + s.service());
      }
      for (auto& c : children) {
        int st = 0;
        if (c.pid > 0 && ::waitpid(c.pid, &st, WNOHANG) == c.pid) {
          c.pid = -1;
          Die(c.name + " exited at startup (see " + a.work_dir + ")");
        }
      }
    }
    if (up.size() < team.size() * 3)
      Die("only " + std::to_string(up.size()) + " of " + std::to_string(team.size() * 3) + " services came up");
    say("consumers up after " + std::to_string(Seconds(Clock::now() - t_start)) + " s; requesting bearings");

    // Requests: every moving robot, every neighbour, the next motion window.
    std::map<std::pair<std::string, std::string>, std::optional<std::pair<wsr::msg::Bearing, int64_t>>> answers;
    uint32_t next_id = 1;
    const double timeout_s = duration_s / std::max(a.speed, 0.01) + 30.0;
    std::map<uint32_t, std::string> request_robot;
    for (const auto& r : team) {
      if (!r.moving) continue;
      wsr::msg::BearingRequest q;
      q.header().stamp(dds::WallClockNow());
      q.request_id(next_id);
      q.requester(Requester());
      q.robot(r.name);
      q.neighbour("");
      q.mode(static_cast<uint8_t>(dds::RequestMode::kNextMotion));
      q.timeout_s(std::min(timeout_s, a.timeout_s));
      requests->Write(q);
      request_robot[next_id++] = r.name;
      for (const auto& nb : team) {
        if (nb.name != r.name) answers[{r.name, nb.name}] = std::nullopt;
      }
    }

    // Phase 2: the producers, starting together.
    const int64_t start_ms = WallClockNs() / 1000000 + 1500;
    for (const auto& r : team) {
      const std::string cfg = write_config(r, true, start_ms);
      for (const char* svc : {"csi-capture", "pose-provider"}) launch(r, svc, cfg);
    }
    say(std::string(live_sim ? "simulating live (" : "replaying (") +
        std::to_string(duration_s / std::max(a.speed, 0.01)) + " s)...");

    std::map<std::string, wsr::msg::Localization> located;
    std::optional<Clock::time_point> all_answered;
    const auto replay_start = Clock::now();
    bool engine_restarted = false, csi_stopped = false;
    auto kill_child = [&](const std::string& name) {
      for (auto& c : children) {
        if (c.name == name && c.pid > 0) {
          ::kill(c.pid, SIGKILL);
          int st = 0;
          ::waitpid(c.pid, &st, 0);
          c.pid = -1;
          c.exit_code = 0;  // killed on purpose
          return true;
        }
      }
      return false;
    };
    while (Seconds(Clock::now() - replay_start) < std::min(timeout_s, a.timeout_s) + 5.0) {
      notifier.Wait(std::chrono::milliseconds(50));
      const double t_replay = Seconds(Clock::now() - replay_start);
      if (a.restart_engine_after_s >= 0 && !engine_restarted && t_replay >= a.restart_engine_after_s) {
        engine_restarted = true;
        const DemoRobot& r = team.front();
        if (kill_child(r.name + "/aoa-engine")) {
          say("fault: killed " + r.name + "/aoa-engine at " + std::to_string(t_replay) + " s; restarting it");
          std::this_thread::sleep_for(std::chrono::milliseconds(300));
          launch(r, "aoa-engine", a.work_dir + "/" + r.name + ".yaml");
        }
      }
      if (!a.stop_csi_robot.empty() && !csi_stopped && t_replay >= a.stop_csi_after_s) {
        csi_stopped = true;
        if (kill_child(a.stop_csi_robot + "/csi-capture")) {
          say("fault: killed " + a.stop_csi_robot + "/csi-capture at " + std::to_string(t_replay) + " s");
        }
      }
      statuses->queue().TakeAll();
      for (auto& [b, rx_ns] : bearings->queue().TakeAll()) {
        if (b.requester() != Requester() || !request_robot.count(b.request_id())) continue;
        auto it = answers.find({b.robot(), b.neighbour()});
        if (it != answers.end() && !it->second) it->second = std::make_pair(b, rx_ns);
      }
      for (auto& [l, rx_ns] : localizations->queue().TakeAll()) {
        (void)rx_ns;
        located[l.robot()] = l;
      }
      const bool done =
          std::all_of(answers.begin(), answers.end(), [](const auto& kv) { return kv.second.has_value(); });
      if (done && !all_answered) all_answered = Clock::now();
      // The localizer solves after each accepted bearing: wait for the one that used all of them.
      int accepted = 0;
      for (const auto& [k, v] : answers) accepted += v && v->first.status() == 0 && v->first.accepted();
      const bool located_all = located.count("rx") && located["rx"].ok() && located["rx"].rays_used() >= accepted;
      if (all_answered && (Seconds(Clock::now() - *all_answered) > 2.0 || located_all)) break;
    }

    // Results.
    if (!a.json) {
      std::printf("\n%-4s %-4s %10s %10s %9s %9s %-9s %6s %10s  %s\n", "from", "to", "az_deg", "truth_deg", "error_deg",
                  "variance", "accepted", "pkts", "latency_ms", "status");
    }
    for (const auto& [key, ans] : answers) {
      const auto& [robot, nb] = key;
      const DemoRobot* nbr = nullptr;
      for (const auto& t : team)
        if (t.name == nb) nbr = &t;
      json j = {{"robot", robot}, {"neighbour", nb}, {"run", run->run}};
      std::optional<double> truth;
      std::optional<double> truth_elevation;
      if (nbr && nbr->position_m) {
        const TrueBearing tb = BearingBetween(rx_start, *nbr->position_m);
        truth = tb.azimuth_deg;
        truth_elevation = 90.0 - tb.polar_deg;
      }
      if (!ans) {
        j["status"] = "NO_ANSWER";
        exit_code = 1;
        if (!a.json)
          std::printf("%-4s %-4s %10s %10s %9s %9s %-9s %6s %10s  no answer\n", robot.c_str(), nb.c_str(), "-", "-",
                      "-", "-", "-", "-", "-");
      } else {
        const auto& [b, rx_ns] = *ans;
        const double latency_ms = (rx_ns - dds::TimeToNs(b.last_packet_received())) * 1e-6;
        j["status"] = dds::ToString(static_cast<dds::BearingCode>(b.status()));
        j["latency_ms"] = latency_ms;
        j["packets_used"] = b.packets_used();
        if (b.status() == 0) {
          j["azimuth_deg"] = b.azimuth_deg();
          j["elevation_deg"] = b.elevation_deg();
          j["profile_variance"] = b.profile_variance();
          j["accepted"] = b.accepted();
          if (truth) {
            j["groundtruth_azimuth_deg"] = *truth;
            if (spatial) {
              j["groundtruth_elevation_deg"] = *truth_elevation;
              j["elevation_error_deg"] = *truth_elevation - b.elevation_deg();
            }
            j["error_deg"] = WrapDeg180(*truth - b.azimuth_deg());
          }
        } else {
          j["status_message"] = b.status_message();
          j["accepted"] = false;
        }
        if (!a.json) {
          if (b.status() == 0) {
            std::printf("%-4s %-4s %10.2f %10s %9s %9.3f %-9s %6u %10.1f  OK\n", robot.c_str(), nb.c_str(),
                        b.azimuth_deg(), truth ? std::to_string(*truth).substr(0, 7).c_str() : "-",
                        truth ? std::to_string(WrapDeg180(*truth - b.azimuth_deg())).substr(0, 6).c_str() : "-",
                        b.profile_variance(), b.accepted() ? "yes" : "no", b.packets_used(), latency_ms);
          } else {
            std::printf("%-4s %-4s %10s %10s %9s %9s %-9s %6u %10s  %s: %s\n", robot.c_str(), nb.c_str(), "-", "-", "-",
                        "-", "no", b.packets_used(), "-", j["status"].get<std::string>().c_str(),
                        b.status_message().c_str());
          }
        }
      }
      out["bearings"].push_back(j);
    }
    for (const auto& r : team) {
      if (!r.moving) continue;
      json j = {{"robot", r.name}, {"run", run->run}};
      const auto it = located.find(r.name);
      if (it == located.end()) {
        j["ok"] = false;
        j["status"] = "no localization published";
      } else {
        const auto& l = it->second;
        j["ok"] = l.ok();
        j["status"] = l.ok() ? "ok" : l.status_message();
        j["rays_used"] = l.rays_used();
        if (l.ok()) {
          j["position"] = {l.x_m(), l.y_m()};
          j["error_m"] = (Eigen::Vector2d(l.x_m(), l.y_m()) - rx_start.head<2>()).norm();
        }
      }
      if (!a.json) {
        if (j["ok"].get<bool>()) {
          std::printf("\nlocalization %s: (%.3f, %.3f) m from %d rays, truth (%.3f, %.3f) m, error %.3f m\n",
                      r.name.c_str(), j["position"][0].get<double>(), j["position"][1].get<double>(),
                      j["rays_used"].get<int>(), rx_start.x(), rx_start.y(), j["error_m"].get<double>());
        } else {
          std::printf("\nlocalization %s: failed: %s\n", r.name.c_str(), j["status"].get<std::string>().c_str());
        }
      }
      out["localizations"].push_back(j);
    }
  } catch (...) {
    StopAll(children, 3.0);
    throw;
  }
  StopAll(children, 3.0);
  double worst = 0.0;
  int unclean = 0;
  for (const auto& c : children) {
    worst = std::max(worst, c.stop_s);
    if (c.exit_code != 0) {
      ++unclean;
      say("service " + c.name + " exited with " + std::to_string(c.exit_code));
    }
  }
  say("\n" + std::to_string(children.size()) + " services stopped in " + std::to_string(worst).substr(0, 5) + " s (" +
      std::to_string(unclean) + " unclean); total " + std::to_string(Seconds(Clock::now() - t_start)).substr(0, 5) +
      " s");
  if (a.json) std::printf("%s\n", out.dump(2).c_str());
  if (!a.keep && exit_code == 0 && unclean == 0) {
    const std::string cmd = "rm -rf '" + a.work_dir + "'";
    if (std::system(cmd.c_str()) != 0) say("could not remove " + a.work_dir);
  } else {
    say("configs and service logs kept in " + a.work_dir);
  }
  if (unclean > 0 && exit_code == 0) exit_code = 1;
  if (exit_code != 0) throw CLI::RuntimeError(exit_code);
}

}  // namespace

void RegisterDdsCommands(CLI::App& app) {
  {
    auto args = std::make_shared<RequestArgs>();
    auto* cmd = app.add_subcommand("request", "Ask a robot's aoa-engine for its bearing to a neighbour");
    cmd->add_option("--robot", args->robot, "The measuring (moving) robot")->required();
    cmd->add_option("--neighbour", args->neighbour, "Neighbour robot (default: all neighbours)");
    cmd->add_option("--timeout", args->timeout_s, "Seconds to wait for the answer (default 10)")
        ->check(CLI::Range(0.1, 3600.0));
    cmd->add_option("--mode", args->mode, "latest (complete window) or next (next motion window)")
        ->check(CLI::IsMember({"latest", "next"}));
    cmd->add_flag("--json", args->json, "One JSON object per answer");
    AddDdsFlags(cmd, args->dds);
    cmd->callback([args] { RunRequest(*args); });
  }
  {
    auto args = std::make_shared<EchoArgs>();
    auto* cmd = app.add_subcommand("echo", "Print the samples of a wsr topic as JSON lines");
    cmd->add_option("topic", args->topic, "DDS topic, e.g. rt/wsr/bearing or rt/wsr/rx/pose")->required();
    cmd->add_option("--count", args->count, "Stop after N samples");
    cmd->add_option("--timeout", args->timeout_s, "Stop after S seconds");
    AddDdsFlags(cmd, args->dds);
    cmd->callback([args] { RunEcho(*args); });
  }
  {
    auto args = std::make_shared<StatusArgs>();
    auto* cmd = app.add_subcommand("status", "List live services and their counters (from rt/wsr/status)");
    cmd->add_option("--listen", args->listen_s, "Seconds to listen (default 2.5)")->check(CLI::Range(0.1, 600.0));
    cmd->add_flag("--json", args->json, "JSON output");
    AddDdsFlags(cmd, args->dds);
    cmd->callback([args] { RunStatus(*args); });
  }
  {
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
    cmd->add_option("--timeout", args->timeout_s, "Give up after S seconds (default 120)");
    cmd->add_option("--work-dir", args->work_dir, "Where configs and service logs go (default: a new /tmp dir)");
    cmd->add_flag("--keep", args->keep, "Keep the work directory");
    cmd->add_flag("--json", args->json, "End with one JSON object on stdout");
    cmd->add_option("--subcarriers", args->subcarriers,
                    "aoa-engine subcarriers: all_slope_removed (default: 30 profiles per link, most accurate) or "
                    "centre (one profile per link, ~1/30 of the compute)")
        ->check(CLI::IsMember({"all_slope_removed", "centre", "all_true_frequency"}));
    cmd->add_flag("--replay-simulated", args->replay_simulated,
                  "Without --dataset: replay the simulated run's files instead of running the simulator live");
    cmd->add_option("--fault-restart-engine-after", args->restart_engine_after_s,
                    "Fault injection: kill and restart the moving robot's aoa-engine after S s of replay");
    cmd->add_option("--fault-stop-csi", args->stop_csi_robot, "Fault injection: kill this robot's csi-capture");
    cmd->add_option("--fault-stop-csi-after", args->stop_csi_after_s, "... after S s of replay (default 1)");
    AddDdsFlags(cmd, args->dds);
    cmd->callback([args] { RunDemo(*args); });
  }
}

}  // namespace wsr::cli
