// `wsr simulate` end to end through the real binary, and `wsr eval` reading its output unchanged.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "wsr/dataset/dataset_layout.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kWsr = std::string(WSR_BINARY_DIR) + "/tools/wsr/wsr";
const std::string kSource = WSR_SOURCE_DIR;

struct Result {
  int code = -1;
  std::string output;
};

Result Run(const std::string& command) {
  Result r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string TempDir(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("wsr_sim_cli_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p.string();
}

}  // namespace

TEST_CASE("wsr simulate writes a dataset that wsr eval evaluates unchanged") {
  const std::string out = TempDir("ds");
  const Result sim =
      Run(kWsr + " simulate --scenario " + kSource + "/config/scenarios/default.yaml --out " + out + " --seed 4");
  INFO(sim.output);
  REQUIRE(sim.code == 0);
  CHECK(sim.output.find("tx2") != std::string::npos);
  const auto runs = wsr::dataset::FindRuns(out);
  REQUIRE(runs.size() == 1);
  CHECK(runs[0].neighbours.size() == 3);

  const Result eval = Run(kWsr + " eval --dataset " + out + " --displacement mocap --out " + out + "/eval --jobs 1");
  INFO(eval.output);
  CHECK(eval.code == 0);
  CHECK(fs::exists(out + "/eval/results.json"));
  CHECK(eval.output.find("LOS_Set_Sim") != std::string::npos);
  fs::remove_all(out);
}

namespace {

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  return nlohmann::json::parse(in);
}

double WrapDeg(double d) { return std::remainder(d, 360.0); }

}  // namespace

TEST_CASE("wsr simulate of four requesters writes a run each, and wsr eval evaluates every requester's links") {
  const std::string out = TempDir("team4");
  const Result sim =
      Run(kWsr + " simulate --scenario " + kSource + "/config/scenarios/team4_all_ask.yaml --out " + out);
  INFO(sim.output);
  REQUIRE(sim.code == 0);
  // One run per requester, in a location of its own; the others are tx2..tx5 in the file's order.
  const std::map<std::string, std::vector<std::string>> expected = {{"sim_team4_alpha", {"tx3", "tx4", "tx5"}},
                                                                    {"sim_team4_bravo", {"tx2", "tx4", "tx5"}},
                                                                    {"sim_team4_charlie", {"tx2", "tx3", "tx5"}},
                                                                    {"sim_team4_delta", {"tx2", "tx3", "tx4"}}};
  const auto runs = wsr::dataset::FindRuns(out);
  REQUIRE(runs.size() == 4);
  std::map<std::string, nlohmann::json> truth;  // location → sim_truth
  for (const auto& r : runs) {
    INFO(r.location);
    REQUIRE(expected.count(r.location) == 1);
    std::vector<std::string> names;
    for (const auto& n : r.neighbours) names.push_back(n.name);
    CHECK(names == expected.at(r.location));
    CHECK(r.trajectories.size() == 3);
    truth[r.location] = ReadJson(r.dir + "/sim_truth_" + r.run + ".json");
  }

  // Record counts against the team's: a run's links hold its requester's whole log, and the four logs
  // hold every frame that was not lost (every robot asks here).
  uint64_t logged = 0;
  for (const auto& [location, st] : truth) {
    uint64_t forward = 0;
    for (const auto& [name, link] : st.at("links").items()) forward += link.at("forward_records").get<uint64_t>();
    CHECK(forward == st.at("records_logged").get<uint64_t>());
    logged += st.at("records_logged").get<uint64_t>();
    CHECK(st.at("requests_sent").get<uint64_t>() > 2500);  // a 7.7 s drive ± 0.5 s at 2.7 ms a slot
  }
  const nlohmann::json& any = truth.begin()->second;
  const uint64_t requests = any.at("requests"), lost_requests = any.at("requests_lost"),
                 lost_replies = any.at("replies_lost");
  CHECK(logged == 2 * (requests - lost_requests) - lost_replies);
  // The drives are 10 s apart and a requester wants the air only from 0.5 s before its drive to 0.5 s
  // after (motion_margin_s): between two drives nobody does, so the token is never passed from one to
  // another (each requester finds the channel free). Every request is on the air 70 µs (radio.airtime_us), and so is
  // the reply to each that was not lost (a lost reply was still sent).
  CHECK(any.at("token_handovers").get<uint64_t>() == 0);
  const double frames = static_cast<double>(2 * requests - lost_requests);
  CHECK(any.at("air_busy_s").get<double>() == Approx(frames * 70e-6).epsilon(1e-9));
  CHECK(any.at("air_busy_s").get<double>() < any.at("duration_s").get<double>());
  // Every request slot (radio.request_period_ms = 2.7 ms) carries a request or is idle.
  const double slots = any.at("duration_s").get<double>() / 2.7e-3;
  CHECK(std::abs(static_cast<double>(requests + any.at("idle_slots").get<uint64_t>()) - slots) <= 2.0);

  const Result eval = Run(kWsr + " eval --dataset " + out + " --displacement mocap --out " + out + "/eval --jobs 1");
  INFO(eval.output);
  REQUIRE(eval.code == 0);
  const nlohmann::json results = ReadJson(out + "/eval/results.json");
  REQUIRE(results.at("samples").size() == 12);
  for (const auto& smp : results.at("samples")) {
    const std::string location = smp.at("location"), name = smp.at("neighbour");
    INFO(location << " " << name);
    REQUIRE(smp.at("status") == "ok");
    const nlohmann::json& link = truth.at(location).at("links").at(name);
    CHECK(smp.at("mac") == link.at("mac"));
    CHECK_FALSE(link.at("moves_during_motion").get<bool>());  // the drives never overlap
    // eval's truth is the bearing from this run's requester where its motion starts.
    CHECK(std::abs(WrapDeg(smp.at("groundtruth_azimuth_deg").get<double>() -
                           link.at("azimuth_from_start_deg").get<double>())) < 0.2);
    // The plane-wave bearing is measured from the aperture centroid: within 3 degrees of the simulator's
    // bearing from there (the lone default requester's are 1-2 degrees; these links are 3.4-7.3 m).
    CHECK(std::abs(WrapDeg(smp.at("estimated_azimuth_deg").get<double>() -
                           link.at("azimuth_from_centroid_deg").get<double>())) < 3.0);
    // eval's own error (truth from the start pose) as the lone default team's in the same room: 3.6-4.7
    // degrees, chiefly the parallax of the centroid 0.38 m from the start.
    CHECK(std::abs(smp.at("azimuth_error_deg").get<double>()) < 6.0);
    // Every record of the link in the logs, less the torn tail (the last 4 KiB: at most 18 records of 233 B).
    for (const auto& [eval_key, truth_key] : {std::pair<const char*, const char*>{"packets_forward", "forward_records"},
                                              {"packets_reverse", "reverse_records"}}) {
      const uint64_t in_log = link.at(truth_key), read = smp.at(eval_key);
      CHECK(read <= in_log);
      CHECK(read + 18 >= in_log);
    }
    CHECK(smp.at("packets_used").get<uint64_t>() > 800);
  }
  fs::remove_all(out);
}

TEST_CASE("wsr simulate refuses a bad scenario with its error name and exit code 2") {
  const std::string out = TempDir("bad");
  const Result r =
      Run(kWsr + " simulate --scenario " + kSource + "/tests/data/bad_scenarios/bad_mac.yaml --out " + out);
  CHECK(r.code == 2);
  CHECK(r.output.find("bad_mac") != std::string::npos);
  CHECK(r.output.find("robots[1].mac") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}
