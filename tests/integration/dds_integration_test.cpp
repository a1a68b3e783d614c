// Integration tests over real processes and real Fast DDS participants on loopback only.
// The offline reference is the core pipeline (wsr::dataset::EvaluateRun, what `wsr eval` runs) on the
// same files: the DDS path must give the same numbers for the same samples.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include "test_data.hpp"
#include "test_domain.hpp"
#include "wsr/config/scenario_loader.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/dataset/evaluation.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/status.hpp"
#include "wsr/dds/topics.hpp"

namespace {

using nlohmann::json;

int TestDomain() { return wsr::test::ClaimTestDomain(); }

std::string WsrBinary() { return std::string(WSR_BINARY_DIR) + "/tools/wsr/wsr"; }

// The team a fault test runs: the dev run when the dataset is present; otherwise the default simulated
// team live (its files, written by the demo into the work dir, are then the offline reference), so the
// fault tests also run on a clone without the data.
struct Team {
  std::string demo_args;     // --dataset ... or --keep --work-dir ...
  std::string dataset_root;  // what the offline reference evaluates
  double variance_tolerance = 1e-9;
  std::string work;  // the simulated team's work dir, removed by Cleanup() ("" for the dataset)
  void Cleanup() const {
    if (!work.empty()) std::filesystem::remove_all(work);
  }
};

Team ChooseTeam(const std::string& tag) {
  if (wsr::test::PathExists(wsr::test::RealRunsDir())) {
    return {"--dataset '" + wsr::test::RealRunsDir() + "'", wsr::test::RealRunsDir(), 1e-9, ""};
  }
  const std::string work = "/tmp/wsr-it-" + tag + "-" + std::to_string(::getpid());
  // Live poses are exact, the files round them to µm (see RequireEqualToOffline).
  return {"--keep --work-dir " + work, work + "/sim", 1e-5, work};
}

// Runs `wsr demo ... --json` and returns the JSON it ends with (stdout), or fails the test.
json RunDemo(const std::string& extra, int* exit_code = nullptr, const std::string& team_args = "") {
  const std::string team = team_args.empty() ? "--dataset '" + wsr::test::RealRunsDir() + "'" : team_args;
  const std::string cmd = WsrBinary() + " demo " + team + " --speed 4 --json --domain " + std::to_string(TestDomain()) +
                          " " + extra + " 2>/tmp/wsr-it-" + std::to_string(::getpid()) + ".log";
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), p)) out += buf;
  const int rc = ::pclose(p);
  if (exit_code) *exit_code = WEXITSTATUS(rc);
  INFO("command: " << cmd << "\nstdout: " << out);
  REQUIRE(!out.empty());
  return json::parse(out);
}

// The offline results for one sample, both ways the aoa-engine may compute it: 'batch' as `wsr eval` does
// (the default eigen-channel profile), 'streamed' over every channel (profile_tolerance 0), what a
// profile summed while the window's parts arrived gives (pipeline::StreamingBearing). Which one a live
// bearing took depends on whether a part of its window came before the close, so both are references.
struct OfflineSample {
  wsr::dataset::Sample batch;
  wsr::dataset::Sample streamed;
};
using OfflineSamples = std::map<std::string, OfflineSample>;

OfflineSamples OfflineOf(const wsr::dataset::RunFiles& run, const wsr::dataset::DatasetConfig& config,
                         wsr::dataset::EvalOptions options) {
  OfflineSamples out;
  const auto batch = wsr::dataset::EvaluateRun(run, config, options);
  options.bearing.profile_tolerance = 0.0;
  const auto streamed = wsr::dataset::EvaluateRun(run, config, options);
  for (const auto& s : batch.samples) out[s.neighbour].batch = s;
  for (const auto& s : streamed.samples) out[s.neighbour].streamed = s;
  return out;
}

// The offline results for the demo's run (the first run of the dataset) with the demo's settings:
// T265 displacement, default BearingConfig, channel from the ground truth.
OfflineSamples Offline(const std::string& dataset_root = "") {
  const std::string root = dataset_root.empty() ? wsr::test::RealRunsDir() : dataset_root;
  const auto runs = wsr::dataset::FindRuns(root);
  wsr::dataset::EvalOptions options;
  options.displacement = wsr::trajectory::TrajectoryFormat::kT265;
  return OfflineOf(runs.front(), wsr::dataset::ReadDatasetConfig(root), options);
}

const json* Find(const json& demo, const std::string& neighbour) {
  for (const auto& b : demo["bearings"]) {
    if (b["neighbour"] == neighbour) return &b;
  }
  return nullptr;
}

// 'variance_tolerance': 1e-9 for a replay of the same files; a live simulator publishes poses at full
// precision while the files hold them rounded to the trajectory CSV's digits, which moves the
// variance in the 7th digit (and leaves the grid cell of the maximum unchanged). A streamed bearing's
// sums are float32 blocks rather than the batch's one pass: its variance agrees to 1e-5 (the profiles to
// ~2e-6 of the maximum, streaming_bearing_test).
void RequireEqualToOffline(const json& b, const OfflineSample& offline, double variance_tolerance = 1e-9) {
  const wsr::dataset::Sample& s = offline.batch;
  INFO("neighbour " << s.neighbour << ": " << b.dump());
  REQUIRE(b["status"] == "OK");
  REQUIRE(s.status == wsr::pipeline::BearingStatus::kOk);
  REQUIRE(offline.streamed.status == wsr::pipeline::BearingStatus::kOk);
  // Same samples → same numbers: the grid cell is identical, the variance equal to rounding.
  const double variance = b["profile_variance"].get<double>();
  const bool as_batch = std::abs(variance - s.profile_variance) < variance_tolerance;
  const bool as_streamed = std::abs(variance - offline.streamed.profile_variance) < std::max(variance_tolerance, 1e-5);
  INFO("offline variance " << s.profile_variance << " (batch), " << offline.streamed.profile_variance << " (streamed)");
  CHECK((as_batch || as_streamed));
  const wsr::dataset::Sample& same = as_batch ? s : offline.streamed;
  CHECK(std::abs(b["azimuth_deg"].get<double>() - same.estimated_azimuth_deg) < 1e-9);
  CHECK(b["packets_used"].get<std::size_t>() == s.packets_used);
  CHECK(b["accepted"].get<bool>() == !same.rejected);
  CHECK(std::abs(b["groundtruth_azimuth_deg"].get<double>() - s.groundtruth_azimuth_deg) < 1e-9);
}

// The demo's localization is the offline one of the same rays, batch or streamed (as its bearings).
void RequireOfflineLocalization(const json& loc, const wsr::dataset::RunFiles& run,
                                const wsr::dataset::DatasetConfig& config, wsr::dataset::EvalOptions options,
                                double tolerance_m) {
  const auto batch = wsr::dataset::EvaluateRun(run, config, options);
  options.bearing.profile_tolerance = 0.0;
  const auto streamed = wsr::dataset::EvaluateRun(run, config, options);
  REQUIRE(batch.localization.ok);
  REQUIRE(streamed.localization.ok);
  const Eigen::Vector2d live(loc["position"][0].get<double>(), loc["position"][1].get<double>());
  INFO("offline " << batch.localization.rx_est_m.transpose() << " (batch), "
                  << streamed.localization.rx_est_m.transpose() << " (streamed)");
  CHECK(((live - batch.localization.rx_est_m.head<2>()).cwiseAbs().maxCoeff() < tolerance_m ||
         (live - streamed.localization.rx_est_m.head<2>()).cwiseAbs().maxCoeff() < tolerance_m));
}

// Every offline sample has its demo bearing, equal to it (RequireEqualToOffline).
void RequireAllEqualToOffline(const json& demo, const OfflineSamples& offline, double variance_tolerance = 1e-9) {
  for (const auto& [name, s] : offline) {
    const json* b = Find(demo, name);
    REQUIRE(b != nullptr);
    RequireEqualToOffline(*b, s, variance_tolerance);
  }
}

}  // namespace

TEST_CASE("Dev run replayed over DDS gives the offline bearings and a localization", "[sanitize]") {
  int rc = 0;
  const json demo = RunDemo("", &rc);
  const auto offline = Offline();
  REQUIRE(demo["bearings"].size() == offline.size());
  RequireAllEqualToOffline(demo, offline);
  REQUIRE(demo["localizations"].size() == 1);
  const json& loc = demo["localizations"][0];
  INFO(loc.dump());
  CHECK(loc["ok"].get<bool>());
  // The offline localization of the same rays (wsr eval's); the services must find the same point.
  const auto runs = wsr::dataset::FindRuns(wsr::test::RealRunsDir());
  RequireOfflineLocalization(loc, runs.front(), wsr::dataset::ReadDatasetConfig(wsr::test::RealRunsDir()), {}, 1e-6);
  CHECK(rc == 0);
}

TEST_CASE("The default simulated team runs live through the five services and equals the offline run", "[sanitize]") {
  // No data needed: `wsr demo` without --dataset steps config/scenarios/default.yaml live in every
  // csi-capture and pose-provider (source: simulated) and also writes the run's files. The offline
  // pipeline on those files is the reference: same scenario and seed, so same samples, same numbers.
  const std::string work = "/tmp/wsr-it-live-" + std::to_string(::getpid());
  const std::string cmd = WsrBinary() + " demo --speed 4 --json --keep --work-dir " + work + " --domain " +
                          std::to_string(TestDomain()) + " 2>" + work + ".log";
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), p)) out += buf;
  const int rc = WEXITSTATUS(::pclose(p));
  INFO("command: " << cmd << "\nstdout: " << out);
  REQUIRE(rc == 0);
  const json demo = json::parse(out);
  std::ifstream cfg(work + "/rx.yaml");
  std::string config((std::istreambuf_iterator<char>(cfg)), std::istreambuf_iterator<char>());
  CHECK(config.find("source: simulated") != std::string::npos);  // live, not a replay of the files

  const auto runs = wsr::dataset::FindRuns(work + "/sim");
  REQUIRE(runs.size() == 1);
  wsr::dataset::EvalOptions options;
  options.displacement = wsr::trajectory::TrajectoryFormat::kT265;
  const auto offline = OfflineOf(runs.front(), wsr::dataset::ReadDatasetConfig(work + "/sim"), options);
  REQUIRE(offline.size() == 3);
  REQUIRE(demo["bearings"].size() == 3);
  for (const auto& [neighbour, s] : offline) {
    const json* b = Find(demo, neighbour);
    REQUIRE(b != nullptr);
    RequireEqualToOffline(*b, s, 1e-5);
    // The physics: LOS at 3.6-4 m, 20 dB. Against the start pose the error is dominated by the
    // near-field offset of a 1 m aperture (docs/simulation.md section 6: 4.2-4.6 deg mean), so 8 deg
    // bounds it with margin while catching a wrong sign, axis or neighbour.
    CHECK(std::abs((*b)["error_deg"].get<double>()) < 8.0);
  }
  REQUIRE(demo["localizations"].size() == 1);
  CHECK(demo["localizations"][0]["ok"].get<bool>());
  RequireOfflineLocalization(demo["localizations"][0], runs.front(), wsr::dataset::ReadDatasetConfig(work + "/sim"),
                             options, 1e-4);
  std::filesystem::remove_all(work);
}

TEST_CASE("Every robot of a team asks: each one's bearings to all the others equal the offline runs") {
  // config/scenarios/team4_all_ask.yaml: four requesters that drive in turn while the others stand.
  // `wsr demo` runs them live (the team from the scenario, every robot asked for its next window), and
  // `wsr simulate` writes the same scenario as one run per requester; `wsr eval`'s pipeline on those runs
  // is the reference: same seed, same samples. The live window is cut by the pairing-service's settle
  // rule and the offline one by the trajectory's motion threshold, so a window may hold a few packets
  // more or less (measured: up to 6 of ~900); the azimuth cell must be the same.
  const std::string scenario = std::string(WSR_SOURCE_DIR) + "/config/scenarios/team4_all_ask.yaml";
  const std::string work = "/tmp/wsr-it-allask-" + std::to_string(::getpid());
  const json demo = RunDemo("--keep --work-dir " + work, nullptr, "--scenario '" + scenario + "'");
  const std::string sim = work + "/offline";
  REQUIRE(
      wsr::test::RunCommand(WsrBinary() + " simulate --quiet --scenario '" + scenario + "' --out " + sim).exit_code ==
      0);
  const wsr::sim::Scenario s = wsr::config::LoadScenarioFile(scenario);
  std::map<std::string, std::string> name_of_mac;
  for (const auto& r : s.robots) name_of_mac[wsr::csi::FormatMac(r.mac)] = r.name;

  REQUIRE(demo["bearings"].size() == 12);  // 4 robots × 3 neighbours
  std::map<std::pair<std::string, std::string>, json> live;
  for (const auto& b : demo["bearings"]) live[{b["robot"], b["neighbour"]}] = b;
  const auto runs = wsr::dataset::FindRuns(sim);
  REQUIRE(runs.size() == 4);
  wsr::dataset::EvalOptions options;
  options.displacement = wsr::trajectory::TrajectoryFormat::kT265;
  const auto config = wsr::dataset::ReadDatasetConfig(sim);
  std::size_t compared = 0;
  for (const auto& run : runs) {
    const OfflineSamples result = OfflineOf(run, config, options);
    REQUIRE(result.size() == 3);
    const auto rx_mac = wsr::dataset::RxMacOf(config, run);
    REQUIRE(rx_mac.has_value());
    const std::string robot = name_of_mac.at(wsr::csi::FormatMac(*rx_mac));
    for (const auto& [name, both] : result) {
      const wsr::dataset::Sample& off = both.batch;
      const std::string neighbour = name_of_mac.at(off.mac);
      INFO(robot << " -> " << neighbour);
      const json& b = live.at({robot, neighbour});
      REQUIRE(b["status"] == "OK");
      REQUIRE(off.status == wsr::pipeline::BearingStatus::kOk);
      // Batch or streamed (OfflineSample): on these runs both give the same cell.
      CHECK(std::abs(b["azimuth_deg"].get<double>() - off.estimated_azimuth_deg) < 1e-9);
      CHECK(both.streamed.estimated_azimuth_deg == off.estimated_azimuth_deg);
      CHECK(std::abs(static_cast<double>(b["packets_used"].get<std::size_t>()) - off.packets_used) <= 20.0);
      CHECK(std::abs(b["groundtruth_azimuth_deg"].get<double>() - off.groundtruth_azimuth_deg) < 0.2);
      // The physics, as for the default team (same positions): < 8° against the start pose.
      CHECK(std::abs(b["error_deg"].get<double>()) < 8.0);
      ++compared;
    }
  }
  CHECK(compared == 12);
  // Each robot located from its three still neighbours (the default team's 0.1 m, with margin).
  REQUIRE(demo["localizations"].size() == 4);
  for (const auto& l : demo["localizations"]) {
    INFO(l.dump());
    CHECK(l["ok"].get<bool>());
    CHECK(l["error_m"].get<double>() < 0.5);
  }
  std::filesystem::remove_all(work);
}

TEST_CASE("A requester's radio killed mid-drive: its requests are answered, its neighbours' fail with a status") {
  // team4_all_ask at speed 4: bravo drives 11.5–19.2 s simulated, i.e. 2.9–4.8 s of replay. Its
  // csi-capture (the radio that holds the channel while it drives) is killed at 3.7 s, mid-drive. Nothing may be lost:
  // bravo's own request is answered from the part of the drive it captured (or with a failure status), charlie and
  // delta, who drive after the kill, get NEIGHBOUR_STREAM_STOPPED for bravo naming it, and every other
  // link is answered OK as without the fault.
  const std::string scenario = std::string(WSR_SOURCE_DIR) + "/config/scenarios/team4_all_ask.yaml";
  int rc = 0;
  const json demo = RunDemo("--fault-stop-csi bravo --fault-stop-csi-after 3.7", &rc, "--scenario '" + scenario + "'");
  REQUIRE(demo["bearings"].size() == 12);
  for (const auto& b : demo["bearings"]) {
    const std::string robot = b["robot"], neighbour = b["neighbour"];
    INFO(b.dump());
    REQUIRE(b["status"] != "NO_ANSWER");
    if (robot == "bravo") {
      if (b["status"] != "OK") CHECK_FALSE(b["status_message"].get<std::string>().empty());
    } else if (neighbour == "bravo" && robot != "alpha") {
      CHECK(b["status"] == "NEIGHBOUR_STREAM_STOPPED");
      CHECK(b["status_message"].get<std::string>().find("bravo") != std::string::npos);
    } else {
      CHECK(b["status"] == "OK");
      CHECK(std::abs(b["error_deg"].get<double>()) < 8.0);
    }
  }
  CHECK(rc == 0);  // every request answered
}

TEST_CASE("aoa-engine killed and restarted mid-run still answers the pending request", "[sanitize]") {
  const Team team = ChooseTeam("restart");
  // Killed 1 s into the ~4.6 s run: the request was sent before, the window closes after.
  const json demo = RunDemo("--fault-restart-engine-after 1.0", nullptr, team.demo_args);
  const auto offline = Offline(team.dataset_root);
  REQUIRE(offline.size() == 3);
  RequireAllEqualToOffline(demo, offline, team.variance_tolerance);
  team.Cleanup();
}

TEST_CASE("With link window parts every link is summed while its window is open and equals the offline run") {
  // pairing_service.part_interval_s 0.5: the requester's engine sums each link's profile from the parts
  // (the demo's requests wait for the next window, so every link is wanted from its first part) and
  // checks it against the complete window at the close. Each bearing must then be the streamed
  // reference (every subcarrier), not the one computed at the close.
  const Team team = ChooseTeam("parts");
  const std::string logs = team.work.empty() ? "/tmp/wsr-it-parts-logs-" + std::to_string(::getpid()) : team.work;
  const std::string keep = team.work.empty() ? " --keep --work-dir " + logs : "";
  int rc = 0;
  const json demo = RunDemo("--part-interval-s 0.5" + keep, &rc, team.demo_args);
  CHECK(rc == 0);
  const auto offline = Offline(team.dataset_root);
  REQUIRE(offline.size() == 3);
  for (const auto& [name, s] : offline) {
    const json* b = Find(demo, name);
    REQUIRE(b != nullptr);
    RequireEqualToOffline(*b, s, team.variance_tolerance);
    CHECK(std::abs((*b)["profile_variance"].get<double>() - s.streamed.profile_variance) < 1e-5);
    CHECK(std::abs((*b)["azimuth_deg"].get<double>() - s.streamed.estimated_azimuth_deg) < 1e-9);
  }
  std::ifstream log(logs + "/rx-aoa-engine.log");
  REQUIRE(log.good());
  std::string line;
  int streamed = 0;
  while (std::getline(log, line))
    streamed += line.find("ok az") != std::string::npos && line.find("streamed:") != std::string::npos;
  CHECK(streamed == 3);
  std::filesystem::remove_all(logs);
}

TEST_CASE("A neighbour's CSI stream stops: its bearing has a clear status, the others are unaffected") {
  const Team team = ChooseTeam("stop");
  int rc = 0;
  // Killed as the replay starts: tx3 never captures a frame of the moving robot's packets.
  const json demo = RunDemo("--fault-stop-csi tx3 --fault-stop-csi-after 0", &rc, team.demo_args);
  const auto offline = Offline(team.dataset_root);
  const json* stopped = Find(demo, "tx3");
  REQUIRE(stopped != nullptr);
  INFO(stopped->dump());
  CHECK((*stopped)["status"] == "NEIGHBOUR_STREAM_STOPPED");
  CHECK((*stopped)["status_message"].get<std::string>().find("tx3") != std::string::npos);
  CHECK_FALSE((*stopped)["accepted"].get<bool>());
  for (const std::string n : {"tx2", "tx4"}) {
    const json* b = Find(demo, n);
    REQUIRE(b != nullptr);
    RequireEqualToOffline(*b, offline.at(n), team.variance_tolerance);
  }
  team.Cleanup();
}

TEST_CASE("With --discovery server the team discovers through the server alone and gives the offline bearings") {
  if (wsr::test::RunCommand("command -v fast-discovery-server >/dev/null").exit_code != 0) {
    wsr::test::Skip("fast-discovery-server not installed (Debian's fastdds-tools)");
  }
  // The loopback profile with a unicast peers range of 1: a SIMPLE participant then announces itself to
  // the port of participant index 0 only. Index 0 (the demo's own participant, created first) learns of
  // everyone and answers them, but SIMPLE discovery relays nothing, so no two services ever meet: without
  // --discovery server every service comes up and reports to the demo, and every request ends NO_WINDOW
  // (checked by hand). Through the Discovery Server every client meets every other one: the team can
  // only give its bearings if discovery really went through the server.
  const std::string dir = "/tmp/wsr-it-ds-" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  std::ifstream in(std::string(WSR_SOURCE_DIR) + "/deploy/dds/loopback.xml");
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string range = "<maxInitialPeersRange>32</maxInitialPeersRange>";
  REQUIRE(xml.find(range) != std::string::npos);
  xml.replace(xml.find(range), range.size(), "<maxInitialPeersRange>1</maxInitialPeersRange>");
  const std::string profile = dir + "/loopback-range1.xml";
  std::ofstream(profile) << xml;

  const Team team = ChooseTeam("ds");
  int rc = 0;
  const json demo = RunDemo("--discovery server --profiles " + profile, &rc, team.demo_args);
  CHECK(rc == 0);
  const auto offline = Offline(team.dataset_root);
  REQUIRE(offline.size() == 3);
  RequireAllEqualToOffline(demo, offline, team.variance_tolerance);
  team.Cleanup();
  std::filesystem::remove_all(dir);
}

TEST_CASE("A burst of malformed messages is counted and dropped while the team keeps working", "[sanitize]") {
  const Team team = ChooseTeam("burst");
  const int domain = TestDomain();
  // The demo runs in the background; this process injects garbage on the same domain meanwhile.
  const std::string out_path = "/tmp/wsr-it-burst-" + std::to_string(::getpid()) + ".json";
  const std::string cmd = WsrBinary() + " demo " + team.demo_args + " --speed 2 --json --domain " +
                          std::to_string(domain) + " >" + out_path + " 2>" + out_path + ".log";
  // Catch2 assertions are not thread-safe, and a failed REQUIRE below must not destroy a joinable
  // thread (std::terminate, a SIGABRT that hides the message): the thread only stores the exit code,
  // and the guard joins it on every way out of this scope.
  int demo_rc = -1;
  std::thread demo([&] { demo_rc = std::system(cmd.c_str()); });
  struct Joiner {
    std::thread& t;
    ~Joiner() {
      if (t.joinable()) t.join();
    }
  } joiner{demo};

  wsr::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "wsr/test/burst";
  wsr::dds::Participant participant(o);
  wsr::dds::Notifier notifier;
  auto status = participant.CreateReader<wsr_msgs::msg::ServiceStatus, wsr_msgs::msg::ServiceStatusPubSubType>(
      wsr::dds::kStatusTopic, wsr::dds::TopicKind::kStatus, 100000, &notifier);
  auto csi = participant.CreateWriter<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      wsr::dds::CsiTopic("rx"), wsr::dds::TopicKind::kCsi);
  auto requests = participant.CreateWriter<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
      wsr::dds::kBearingRequestTopic, wsr::dds::TopicKind::kBearingRequest);
  auto answers = participant.CreateReader<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing, 100000, &notifier);
  // On an open domain anyone may write rx's bearing topic (docs/security.md: the secured team refuses it).
  auto forged = participant.CreateWriter<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing);
  // Wait for rx's own pairing-service, which reads rx's whole CSI stream, and the engines.
  REQUIRE(csi->WaitForReaders(1, std::chrono::seconds(30)));
  // Every engine's request reader: a TRANSIENT_LOCAL history reader and its VOLATILE companion, both matched
  // by this durable writer, for each of the 4 robots. Writing before rx's engine matched left it only the
  // last 64 of the burst (the history depth): 0 of 50 bad requests counted, 64 of 300 answered.
  REQUIRE(requests->WaitForReaders(8, std::chrono::seconds(30)));
  // rx's neighbours read rx's CSI of their own packets on their links' topics (docs/dds.md, "Per-link
  // CSI"): a quarter of the burst goes to each of them there, with its MAC, and rx's own pairing-service
  // gets the whole burst.
  std::set<std::string> seen;  // rx's neighbours, by their pairing-services' heartbeats
  const auto names_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (seen.size() < 3 && std::chrono::steady_clock::now() < names_deadline) {
    notifier.Wait(std::chrono::milliseconds(100));
    for (auto& [st, rx] : status->queue().TakeAll()) {
      (void)rx;
      if (st.robot() != "rx" && st.service() == "pairing-service") seen.insert(st.robot());
    }
  }
  REQUIRE(seen.size() == 3);
  const std::vector<std::string> neighbours(seen.begin(), seen.end());
  std::vector<std::unique_ptr<wsr::dds::Writer<wsr_msgs::msg::CsiFrame>>> link_csi;
  for (const std::string& nb : neighbours) {
    link_csi.push_back(participant.CreateWriter<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
        wsr::dds::LinkCsiTopic("rx", nb), wsr::dds::TopicKind::kCsi));
  }
  for (std::size_t i = 0; i < neighbours.size(); ++i) {
    INFO(neighbours[i]);
    REQUIRE(link_csi[i]->WaitForReaders(1, std::chrono::seconds(30)));
  }
  constexpr int kBadFrames = 200;
  constexpr int kBadRequests = 50;
  for (int i = 0; i < kBadFrames; ++i) {
    wsr_msgs::msg::CsiFrame f;
    f.robot("rx");
    f.frame_seq(static_cast<uint32_t>(i));
    f.packet_id(static_cast<uint32_t>(i));
    f.payload(std::vector<uint8_t>(static_cast<std::size_t>(7 + i % 50), static_cast<uint8_t>(i)));  // no valid record
    csi->Write(f);
    if (i % 4 < 3) link_csi[static_cast<std::size_t>(i % 4)]->Write(f);
  }
  for (int i = 0; i < kBadRequests; ++i) {
    wsr_msgs::msg::BearingRequest r;
    r.header().stamp(wsr::dds::WallClockNow());
    r.request_id(static_cast<uint32_t>(1000 + i));
    r.requester("burst");
    r.robot("rx");
    r.mode(static_cast<uint8_t>(7 + i % 100));  // no such mode
    r.timeout_s(1.0);
    requests->Write(r);
  }
  // Well-formed requests stamped ten years ahead: each would hold a pending slot for ten years (256 of
  // them used to lock out every real request). Each must be refused at once, by name.
  constexpr int kFutureRequests = 300;
  const int64_t ten_years_ns = int64_t{10} * 365 * 24 * 3600 * 1000000000;
  for (int i = 0; i < kFutureRequests; ++i) {
    wsr_msgs::msg::BearingRequest r;
    r.header().stamp(wsr::dds::TimeFromNs(wsr::WallClockNs() + ten_years_ns));
    r.request_id(static_cast<uint32_t>(5000 + i));
    r.requester("future");
    r.robot("rx");
    r.neighbour("tx2");
    r.timeout_s(10.0);
    requests->Write(r);
  }
  // Well-formed bearings of rx for windows it never had, ids near 2^32, one per window: as many windows
  // as the localizer keeps. Evicting by smallest id, it used to drop rx's real window whenever a real
  // bearing arrived, and solve it again empty: no localization.
  // Bearings are TRANSIENT_LOCAL (depth 64): a localizer that matches after these writes still gets them.
  REQUIRE(forged->WaitForReaders(1, std::chrono::seconds(30)));
  constexpr int kForgedWindows = 8;  // the localizer's windows_kept
  for (int i = 0; i < kForgedWindows; ++i) {
    wsr_msgs::msg::Bearing b;
    b.header().stamp(wsr::dds::WallClockNow());
    b.header().frame_id("odom");
    b.robot("rx");
    b.neighbour("tx2");
    b.window_id(0xFFFFFFF0u + static_cast<uint32_t>(i));
    b.status(wsr_msgs::msg::Bearing_Constants::STATUS_OK);
    b.azimuth_rad(1.0);
    b.profile_variance(0.1);
    b.accepted(true);
    b.packets_used(500);
    b.range_m(std::nan(""));
    b.range_sigma_m(std::nan(""));
    forged->Write(b);
  }
  // The heartbeats must show the drops (each service publishes counters once per second).
  uint64_t pairing_dropped = 0, engine_dropped = 0;
  int future_answers = 0, future_refused = 0;
  std::map<std::string, uint64_t> neighbour_pairing_dropped;
  std::map<std::string, std::set<std::string>> loss_counters;  // service -> the loss counters it published
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < std::chrono::seconds(20) &&
         (pairing_dropped < kBadFrames || engine_dropped < kBadRequests || neighbour_pairing_dropped.size() < 3 ||
          loss_counters.size() < 3 || future_answers < kFutureRequests ||
          std::any_of(neighbour_pairing_dropped.begin(), neighbour_pairing_dropped.end(),
                      [&](const auto& kv) { return kv.second < kBadFrames; }))) {
    notifier.Wait(std::chrono::milliseconds(100));
    for (auto& [b, rx] : answers->queue().TakeAll()) {
      (void)rx;
      if (b.requester() == "future") {
        ++future_answers;
        if (b.status() == wsr_msgs::msg::Bearing_Constants::STATUS_BAD_REQUEST &&
            b.status_message().find("s ahead of rx's clock") != std::string::npos) {
          ++future_refused;
        }
      }
    }
    for (auto& [s, rx] : status->queue().TakeAll()) {
      (void)rx;
      if (s.robot() == "rx" && s.service() == "pairing-service")
        pairing_dropped = std::max(pairing_dropped, s.dropped());
      if (s.robot() == "rx" && s.service() == "aoa-engine") engine_dropped = std::max(engine_dropped, s.dropped());
      if (s.robot() != "rx" && s.service() == "pairing-service") {
        neighbour_pairing_dropped[s.robot()] = std::max(neighbour_pairing_dropped[s.robot()], s.dropped());
      }
      // Every service that reads a topic says what its queues dropped (StatusReporter::Watch).
      if (s.service() == "pairing-service" || s.service() == "aoa-engine" || s.service() == "localizer") {
        for (const auto& c : s.counters()) {
          if (c.name() == "queue_overflow" || c.name() == "samples_lost") loss_counters[s.service()].insert(c.name());
        }
      }
    }
  }
  demo.join();
  for (const char* service : {"pairing-service", "aoa-engine", "localizer"}) {
    INFO(service);
    CHECK(loss_counters[service] == std::set<std::string>{"queue_overflow", "samples_lost"});
  }
  REQUIRE(demo_rc == 0);
  CHECK(pairing_dropped == kBadFrames);
  CHECK(engine_dropped == kBadRequests);
  CHECK(future_answers == kFutureRequests);
  CHECK(future_refused == kFutureRequests);
  // rx's neighbours read rx's CSI as reverse frames, each on its own link: each dropped its quarter of the
  // burst, and the frames that went only on rx's whole stream reached none of them.
  CHECK(neighbour_pairing_dropped.size() == 3);
  for (const auto& [robot, dropped] : neighbour_pairing_dropped) {
    INFO(robot);
    CHECK(dropped == kBadFrames / 4);
  }
  // And the team still produced the offline bearings.
  std::ifstream in(out_path);
  const json result = json::parse(in);
  const auto offline = Offline(team.dataset_root);
  REQUIRE(offline.size() == 3);
  int accepted = 0;
  for (const auto& [name, s] : offline) {
    const json* b = Find(result, name);
    REQUIRE(b != nullptr);
    RequireEqualToOffline(*b, s, team.variance_tolerance);
    accepted += (*b)["accepted"].get<bool>();
  }
  // The localization of the real window, from every accepted real bearing, the forged windows notwithstanding.
  REQUIRE(result["localizations"].size() == 1);
  INFO(result["localizations"][0].dump());
  CHECK(result["localizations"][0]["ok"].get<bool>());
  CHECK(result["localizations"][0]["rays_used"].get<int>() == accepted);
  std::remove(out_path.c_str());
  std::remove((out_path + ".log").c_str());
  team.Cleanup();
}

TEST_CASE("The shipped Fast DDS profiles load, and the loopback one carries samples field for field", "[sanitize]") {
  for (const std::string name : {"loopback.xml", "robot.xml"}) {
    const std::string path = std::string(WSR_SOURCE_DIR) + "/deploy/dds/" + name;
    INFO(path);
    REQUIRE(eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) ==
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    eprosima::fastdds::dds::DomainParticipantQos qos;
    REQUIRE(eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
                "wsr_participant", qos) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
    CHECK_FALSE(qos.transport().use_builtin_transports);
    CHECK_FALSE(qos.transport().user_transports.empty());
  }
  // Two participants from loopback.xml exchange a Bearing; every field survives.
  wsr::dds::ParticipantOptions o;
  o.domain_id = TestDomain();
  o.profiles_file = std::string(WSR_SOURCE_DIR) + "/deploy/dds/loopback.xml";
  wsr::dds::Participant a(o), b(o);
  wsr::dds::Notifier notifier;
  auto reader = b.CreateReader<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing, 10, &notifier);
  auto writer = a.CreateWriter<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(wsr::dds::BearingTopic("rx"),
                                                                                         wsr::dds::TopicKind::kBearing);
  REQUIRE(writer->WaitForReaders(1, std::chrono::seconds(10)));
  wsr_msgs::msg::Bearing sent;
  sent.request_id(42);
  sent.robot("rx");
  sent.neighbour("tx2");
  sent.azimuth_rad(-0.99920);
  sent.profile_variance(0.614);
  sent.accepted(true);
  wsr_msgs::msg::BearingPeak peak;
  peak.azimuth_rad(-0.99920);
  peak.magnitude(1.0);
  sent.top_peaks().push_back(peak);
  REQUIRE(writer->Write(sent));
  std::optional<wsr_msgs::msg::Bearing> got;
  for (int i = 0; i < 100 && !got; ++i) {
    notifier.Wait(std::chrono::milliseconds(50));
    for (auto& [m, rx] : reader->queue().TakeAll()) got = m;
  }
  REQUIRE(got);
  CHECK(*got == sent);
}

TEST_CASE("A TRANSIENT_LOCAL reader hears a VOLATILE writer, gets a durable writer's history, each sample once",
          "[sanitize]") {
  wsr::dds::ParticipantOptions o;
  o.domain_id = TestDomain();
  o.name = "wsr/test/companion";
  wsr::dds::Participant a(o), b(o);
  // A topic of this test's own: no other process's bearings (tests run in parallel on 100 domains).
  const std::string topic = "rt/wsr/test_companion_" + std::to_string(::getpid());
  auto durable =
      a.CreateWriter<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(topic, wsr::dds::TopicKind::kBearing);
  auto send = [](wsr::dds::Writer<wsr_msgs::msg::Bearing>& w, uint32_t id) {
    wsr_msgs::msg::Bearing m;
    m.request_id(id);
    REQUIRE(w.Write(m));
  };
  for (uint32_t id = 1; id <= 3; ++id) send(*durable, id);  // before any reader: history only

  wsr::dds::Notifier notifier;
  auto reader = b.CreateReader<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      topic, wsr::dds::TopicKind::kBearing, 64, &notifier);
  std::vector<uint32_t> got;
  auto collect_until = [&](std::size_t n, std::chrono::milliseconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (got.size() < n && std::chrono::steady_clock::now() < end) {
      notifier.Wait(std::chrono::milliseconds(20));
      for (auto& [m, rx] : reader->queue().TakeAll()) got.push_back(m.request_id());
    }
  };
  collect_until(3, std::chrono::seconds(20));
  REQUIRE(got == std::vector<uint32_t>{1, 2, 3});  // the history, through the history reader

  // Matched by both readers of the pair now: still delivered once.
  REQUIRE(durable->WaitForReaders(2, std::chrono::seconds(20)));
  send(*durable, 4);
  collect_until(4, std::chrono::seconds(20));

  // ROS 2's default publisher is VOLATILE: only the companion matches it (the history reader
  // requests more durability than it offers).
  auto volatile_writer =
      a.CreateWriter<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(topic, wsr::dds::TopicKind::kAoaProfile);
  REQUIRE(volatile_writer->WaitForReaders(1, std::chrono::seconds(20)));
  send(*volatile_writer, 5);
  send(*volatile_writer, 6);
  collect_until(6, std::chrono::seconds(20));
  // Anything duplicated would arrive with the original; give it a second to show.
  collect_until(7, std::chrono::seconds(1));
  CHECK(got == std::vector<uint32_t>{1, 2, 3, 4, 5, 6});
  CHECK(reader->MatchedWriters() == 2);  // both writers, counted once each
  CHECK(volatile_writer->MatchedReaders() == 1);
}

TEST_CASE("Every service starts from the shipped robot configs and stops within TimeoutStopSec of SIGTERM") {
  for (const std::string robot : {"rx", "tx2"}) {
    const std::string config = std::string(WSR_SOURCE_DIR) + "/config/robots/" + robot + ".yaml";
    for (const std::string svc : {"csi-capture", "pose-provider", "pairing-service", "aoa-engine", "localizer"}) {
      INFO(robot << " " << svc);
      const std::string bin = std::string(WSR_BINARY_DIR) + "/services/" + svc + "/wsr-" + svc;
      const pid_t pid = ::fork();
      if (pid == 0) {
        const std::string log = "/tmp/wsr-it-svc-" + std::to_string(::getpid()) + ".log";
        std::freopen(log.c_str(), "w", stderr);
        ::execl(bin.c_str(), bin.c_str(), "--config", config.c_str(), "--domain", std::to_string(TestDomain()).c_str(),
                static_cast<char*>(nullptr));
        std::_Exit(127);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));
      int status = 0;
      REQUIRE(::waitpid(pid, &status, WNOHANG) == 0);  // still running: the config loaded
      const auto t0 = std::chrono::steady_clock::now();
      ::kill(pid, SIGTERM);
      ::waitpid(pid, &status, 0);
      const double stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      CHECK(WIFEXITED(status));
      CHECK(WEXITSTATUS(status) == 0);
      // The units' TimeoutStopSec (5 s): past it systemd kills the service. Typically 0.2-0.3 s here; a
      // bound of 1 s failed at load 44 on 2 cores, and is a figure, not the contract.
      CHECK(stop_s < 5.0);
      std::remove(("/tmp/wsr-it-svc-" + std::to_string(pid) + ".log").c_str());
    }
  }
}

TEST_CASE("A config error names the file and the key and exits with 2", "[sanitize]") {
  const std::string path = "/tmp/wsr-it-bad-" + std::to_string(::getpid()) + ".yaml";
  {
    std::ofstream o(path);
    o << "robot:\n  name: rx\n  mac: \"00:21:6A:53:89:D2\"\npairing_service:\n  idle_close_s: -3\n";
  }
  const std::string bin = std::string(WSR_BINARY_DIR) + "/services/pairing-service/wsr-pairing-service";
  const std::string cmd = bin + " --config " + path + " --domain " + std::to_string(TestDomain()) + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[1024];
  while (std::fgets(buf, sizeof(buf), p)) out += buf;
  const int rc = ::pclose(p);
  INFO(out);
  CHECK(WEXITSTATUS(rc) == 2);
  CHECK(out.find(path) != std::string::npos);
  CHECK(out.find("pairing_service.idle_close_s") != std::string::npos);
  std::remove(path.c_str());
}

TEST_CASE("Samples a full reader queue drops are counted in the status, in total and per topic", "[sanitize]") {
  // A reader whose service is busy: its bounded queue (capacity 4) keeps the newest 4 of 20 requests
  // and drops 16, oldest first. The writer waits for the reader's acks after each sample, so all 20
  // reached the reader's listener and only the queue can have dropped any.
  wsr::dds::ParticipantOptions o;
  o.domain_id = TestDomain();
  o.name = "wsr/test/losses";
  wsr::dds::Participant participant(o);
  auto requests_in = participant.CreateReader<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
      wsr::dds::kBearingRequestTopic, wsr::dds::TopicKind::kBearingRequest, 4, nullptr);
  auto requests = participant.CreateWriter<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
      wsr::dds::kBearingRequestTopic, wsr::dds::TopicKind::kBearingRequest);
  wsr::dds::Notifier notifier;
  auto status_in = participant.CreateReader<wsr_msgs::msg::ServiceStatus, wsr_msgs::msg::ServiceStatusPubSubType>(
      wsr::dds::kStatusTopic, wsr::dds::TopicKind::kStatus, 100, &notifier);
  wsr::dds::StatusReporter reporter(participant, "losses-robot", "test-service");
  reporter.Watch(*requests_in);
  REQUIRE(requests->WaitForReaders(1, std::chrono::seconds(30)));
  constexpr int kSent = 20;
  for (int i = 0; i < kSent; ++i) {
    wsr_msgs::msg::BearingRequest r;
    r.request_id(static_cast<uint32_t>(i + 1));
    r.requester("losses");
    r.robot("losses-robot");
    REQUIRE(requests->Write(r));
    REQUIRE(requests->WaitForAcks(std::chrono::seconds(10)));
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (requests_in->queue_overflow() < kSent - 4 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  CHECK(requests_in->queue_overflow() == kSent - 4);
  const auto kept = requests_in->queue().TakeAll();
  REQUIRE(kept.size() == 4);
  CHECK(kept.front().first.request_id() == kSent - 3);  // the newest four survive

  std::map<std::string, uint64_t> counters;
  while (counters.count("queue_overflow") == 0 &&
         std::chrono::steady_clock::now() < deadline + std::chrono::seconds(10)) {
    reporter.PublishNow(wsr::dds::ServiceState::kRunning, "test");
    notifier.Wait(std::chrono::milliseconds(100));
    for (auto& [s, rx_ns] : status_in->queue().TakeAll()) {
      (void)rx_ns;
      if (s.robot() != "losses-robot") continue;
      for (const auto& c : s.counters()) counters[c.name()] = c.value();
    }
  }
  CHECK(counters["queue_overflow"] == kSent - 4);
  CHECK(counters[std::string("queue_overflow:") + wsr::dds::kBearingRequestTopic] == kSent - 4);
  CHECK(counters["samples_lost"] == 0);
}

TEST_CASE("A robot's CSI reaches each neighbour on that link's topic, the frames of its packets alone", "[sanitize]") {
  // rx's log of the fixture run holds the frames of three transmitters. A real csi-capture replays it on
  // rx's topic and on one topic per neighbour; three readers (as the three neighbours' pairing-services
  // subscribe) read one link each, a fourth the whole stream. The reference is the file itself, counted
  // by the offline reader. Only two of the three are listed as rx's neighbours: the third one's frames
  // go on the whole stream only.
  const std::string dat = wsr::test::FixtureDir() +
                          "/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1/"
                          "csi_rx_2021-06-27_202550.dat";
  const wsr::csi::DatReadResult file = wsr::csi::ReadDatFile(dat);
  std::map<std::string, uint64_t> expected;  // frames per transmitter (WSR records)
  for (const auto& r : file.records) {
    if (r.format == wsr::csi::RecordFormat::kWsr) ++expected[wsr::csi::FormatMac(r.mac)];
  }
  const std::vector<std::string> macs = {"00:21:6A:3F:17:5A", "00:21:6A:30:D2:3C", "00:21:6A:B2:6E:FA"};
  for (const auto& m : macs) REQUIRE(expected[m] > 100);  // each link has real traffic in the file
  uint64_t total = 0;
  for (const auto& [mac, n] : expected) total += n;

  const std::size_t kListed = 2;  // tx2 and tx3; the third transmitter is not in robot.neighbours
  const std::string config = "/tmp/wsr-it-links-" + std::to_string(::getpid()) + ".yaml";
  {
    std::ofstream o(config);
    o << "robot:\n  name: rx\n  mac: \"00:21:6A:53:89:D2\"\n  neighbours:\n";
    for (std::size_t i = 0; i < kListed; ++i) o << "    - {name: tx" << i + 2 << ", mac: \"" << macs[i] << "\"}\n";
    // Four times the recorded pace (3.2 s for the file's 4640 frames over 12.8 s). As fast as possible, the
    // whole stream's burst would outgrow the CSI writer's history (4096 samples, docs/dds.md QoS): a reader
    // held up on a loaded machine then loses the oldest frames, which is the stream's design, not the
    // topic routing this test checks (it lost 43 so on CI with the sanitizer build running alongside).
    o << "csi_capture:\n  source: dat_replay\n  wait_for_readers: 3\n  wait_for_readers_timeout_s: 60\n"
      << "  dat_replay:\n    file: " << dat << "\n    speed_factor: 4\n";
  }
  wsr::dds::ParticipantOptions o;
  o.domain_id = TestDomain();
  o.name = "wsr/test/link_csi";
  wsr::dds::Participant participant(o);
  std::vector<std::unique_ptr<wsr::dds::Reader<wsr_msgs::msg::CsiFrame>>> links;
  for (std::size_t i = 0; i < macs.size(); ++i) {  // the third link's topic has no writer
    links.push_back(participant.CreateReader<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
        wsr::dds::LinkCsiTopic("rx", "tx" + std::to_string(i + 2)), wsr::dds::TopicKind::kCsi, 100000, nullptr));
  }
  auto all = participant.CreateReader<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      wsr::dds::CsiTopic("rx"), wsr::dds::TopicKind::kCsi, 100000, nullptr);
  auto statuses = participant.CreateReader<wsr_msgs::msg::ServiceStatus, wsr_msgs::msg::ServiceStatusPubSubType>(
      wsr::dds::kStatusTopic, wsr::dds::TopicKind::kStatus, 1000, nullptr);

  const std::string bin = std::string(WSR_BINARY_DIR) + "/services/csi-capture/wsr-csi-capture";
  const std::string log = "/tmp/wsr-it-links-" + std::to_string(::getpid()) + ".log";
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    ::execl(bin.c_str(), bin.c_str(), "--config", config.c_str(), "--domain", std::to_string(TestDomain()).c_str(),
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  // Until csi-capture is FINISHED and every frame it counted has arrived (reliable readers, deep queues).
  std::map<std::string, uint64_t> counters;
  std::vector<std::vector<std::string>> got(macs.size());
  uint64_t got_all = 0;
  bool finished = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    for (auto& [s, rx_ns] : statuses->queue().TakeAll()) {
      (void)rx_ns;
      if (s.robot() != "rx" || s.service() != "csi-capture") continue;
      finished = s.state() == static_cast<uint8_t>(wsr::dds::ServiceState::kFinished);
      for (const auto& c : s.counters()) counters[c.name()] = c.value();
    }
    for (std::size_t i = 0; i < macs.size(); ++i) {
      for (auto& [f, rx_ns] : links[i]->queue().TakeAll()) got[i].push_back(f.peer_mac());
    }
    got_all += all->queue().TakeAll().size();
    if (finished && got_all >= total && got[0].size() >= expected[macs[0]] && got[1].size() >= expected[macs[1]]) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  INFO(wsr::test::Slurp(log));
  REQUIRE(finished);
  CHECK(got_all == total);
  for (std::size_t i = 0; i < kListed; ++i) {
    INFO(macs[i]);
    CHECK(got[i].size() == expected[macs[i]]);
    CHECK(std::all_of(got[i].begin(), got[i].end(), [&](const std::string& m) { return m == macs[i]; }));
    // What a neighbour's pairing-service compares its count with.
    CHECK(counters[wsr::dds::PublishedFromCounter(*wsr::csi::ParseMac(macs[i]))] == expected[macs[i]]);
  }
  // The unlisted transmitter: no link topic, no count, its frames on the whole stream only.
  CHECK(got[2].empty());
  CHECK(counters.count(wsr::dds::PublishedFromCounter(*wsr::csi::ParseMac(macs[2]))) == 0);
  CHECK(counters["unlisted_peer_frames"] == expected[macs[2]]);
  // This test's reader of the whole stream + one per listed link: what wait_for_readers counted.
  CHECK(counters["matched_readers"] == 1 + kListed);
  std::remove(config.c_str());
  std::remove(log.c_str());
}
