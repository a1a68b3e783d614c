// The DDS subcommands of 'wsr' as processes: bad flags are usage errors (exit 2) with one clear line,
// `wsr demo` takes a relative --dataset (the README's spelling) and gives the offline bearings, and
// `wsr demo --repeat` answers every motion window of a run.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include "test_data.hpp"
#include "test_domain.hpp"
#include "wsr/dataset/evaluation.hpp"

namespace fs = std::filesystem;
using wsr::test::RunCommand;

namespace {

const std::string kWsr = WSR_CLI_PATH;

std::string Domain() { return std::to_string(wsr::test::ClaimTestDomain()); }

}  // namespace

TEST_CASE("DDS flags and arguments out of range are usage errors with exit code 2", "[sanitize]") {
  const auto high = RunCommand(kWsr + " status --listen 0.1 --domain 300");
  CHECK(high.exit_code == 2);
  CHECK(high.err.find("--domain: '300' is not a domain id 0..101") != std::string::npos);
  const auto env = RunCommand("WSR_DDS_DOMAIN=abc " + kWsr + " status --listen 0.1");
  CHECK(env.exit_code == 2);
  CHECK(env.err.find("$WSR_DDS_DOMAIN: 'abc' is not a domain id") != std::string::npos);
  const auto topic = RunCommand(kWsr + " echo rt/wsr/nonsense --timeout 0.1 --domain " + Domain());
  CHECK(topic.exit_code == 2);
  CHECK(topic.err.find("unknown topic 'rt/wsr/nonsense'") != std::string::npos);
  const auto robot = RunCommand(kWsr + " request --robot 9rx --timeout 0.1 --domain " + Domain());
  CHECK(robot.exit_code == 2);
  CHECK(robot.err.find("--robot '9rx' is not a robot name") != std::string::npos);
  const auto mode = RunCommand(kWsr + " request --robot rx --mode sometimes");
  CHECK(mode.exit_code == 2);
  CHECK(mode.err.find("--mode") != std::string::npos);  // CLI11's own message
  const auto no_dataset = RunCommand(kWsr + " demo --dataset /nonexistent/wsr --domain " + Domain());
  CHECK(no_dataset.exit_code == 2);
  CHECK(no_dataset.err.find("/nonexistent/wsr: not a directory") != std::string::npos);
  const std::string work = wsr::test::MakeTempDir("wsr_demo_bad");
  const auto no_scenario =
      RunCommand(kWsr + " demo --scenario /nonexistent/s.yaml --work-dir " + work + " --domain " + Domain());
  CHECK(no_scenario.exit_code == 2);
  CHECK(no_scenario.err.find("/nonexistent/s.yaml: cannot open the file") != std::string::npos);
  fs::remove_all(work);
  const auto secure_ds = RunCommand(kWsr + " demo --secure --discovery server --domain " + Domain());
  CHECK(secure_ds.exit_code == 2);
  CHECK(secure_ds.err.find("--discovery server with --secure") != std::string::npos);
  // A PATH without fastdds-tools: named before anything starts.
  const auto no_server = RunCommand("PATH=/nonexistent " + kWsr + " demo --discovery server --domain " + Domain());
  CHECK(no_server.exit_code == 2);
  CHECK(no_server.err.find("fast-discovery-server is not in PATH") != std::string::npos);
}

TEST_CASE("No engine answering a request is a runtime failure with exit code 1", "[sanitize]") {
  const auto r = RunCommand(kWsr + " request --robot rx --timeout 0.5 --domain " + Domain());
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("no answer from robot rx's aoa-engine") != std::string::npos);
}

TEST_CASE("wsr demo with a relative --dataset path replays the run and gives the offline bearings") {
  const std::string root = fs::weakly_canonical(wsr::test::RealRunsDir()).string();
  // As the README spells it: a path relative to where wsr runs. The services read their configs in the
  // work directory, here deeper than the working directory: a relative path resolved there would miss.
  const std::string tmp = wsr::test::MakeTempDir("wsr_demo_rel");
  const std::string cwd = tmp + "/cwd";
  fs::create_directories(cwd);
  const std::string relative = fs::relative(root, cwd).string();
  REQUIRE(relative.rfind("..", 0) == 0);
  const auto r = RunCommand("cd " + cwd + " && " + kWsr + " demo --dataset " + relative + " --work-dir " + tmp +
                            "/deeper/work --speed 4 --json --domain " + Domain());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto demo = nlohmann::json::parse(r.out);

  const auto runs = wsr::dataset::FindRuns(root);
  wsr::dataset::EvalOptions options;  // the demo's settings: T265, the default bearing config
  const auto offline = wsr::dataset::EvaluateRun(runs.front(), wsr::dataset::ReadDatasetConfig(root), options);
  REQUIRE(demo["bearings"].size() == offline.samples.size());
  for (const auto& s : offline.samples) {
    const nlohmann::json* b = nullptr;
    for (const auto& x : demo["bearings"]) {
      if (x["neighbour"] == s.neighbour) b = &x;
    }
    REQUIRE(b != nullptr);
    INFO(b->dump());
    REQUIRE((*b)["status"] == "OK");
    CHECK(std::abs((*b)["azimuth_deg"].get<double>() - s.estimated_azimuth_deg) < 1e-9);
    CHECK(std::abs((*b)["groundtruth_azimuth_deg"].get<double>() - s.groundtruth_azimuth_deg) < 1e-9);
    CHECK((*b)["packets_used"].get<std::size_t>() == s.packets_used);
  }
  CHECK(demo["localizations"][0]["ok"].get<bool>());
  fs::remove_all(tmp);
}

TEST_CASE("wsr demo --repeat asks again after each window: a robot that drives twice gets both windows' bearings") {
  // The default scenario with a second semicircle after a pause: two motion windows. The first round is
  // answered from the first window; the second round, asked as soon as the first was answered, from the
  // second. The round asked after that finds only the robot standing until the run ends (NO_MOTION) or
  // is still pending: nothing else.
  std::ifstream in(std::string(WSR_SOURCE_DIR) + "/config/scenarios/default.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string last = "        - {type: wait, duration_s: 0.5}";
  const auto at = text.find(last);
  REQUIRE(at != std::string::npos);
  text.replace(at, last.size(),
               "        - {type: wait, duration_s: 2.5}\n"
               "        - {type: arc, radius_m: 0.32, sweep_deg: 180}\n"
               "        - {type: wait, duration_s: 2.5}");
  const std::string tmp = wsr::test::MakeTempDir("wsr_demo_repeat");
  std::ofstream(tmp + "/twice.yaml") << text;
  const auto r = RunCommand(kWsr + " demo --scenario " + tmp + "/twice.yaml --repeat --work-dir " + tmp +
                            "/work --json --timeout 300 --domain " + Domain());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto demo = nlohmann::json::parse(r.out);
  REQUIRE(demo["bearings"].size() == 3);
  for (const auto& b : demo["bearings"]) CHECK(b["status"] == "OK");
  REQUIRE(demo.contains("repeats"));
  const auto& rep = demo["repeats"];
  INFO(rep.dump());
  CHECK(rep["by_status"].value("OK", 0) == 3);
  const int no_motion = rep["by_status"].value("NO_MOTION", 0);
  CHECK(rep["by_status"].size() == (no_motion > 0 ? 2u : 1u));
  CHECK(rep["requested"].get<int>() == 3 + no_motion + rep["pending_at_end"].get<int>());
  fs::remove_all(tmp);
}
