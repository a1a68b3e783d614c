// `wsr simulate` end to end through the real binary, and `wsr eval` reading its output unchanged.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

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

TEST_CASE("wsr simulate refuses a bad scenario with its error name and exit code 2") {
  const std::string out = TempDir("bad");
  const Result r =
      Run(kWsr + " simulate --scenario " + kSource + "/tests/data/bad_scenarios/bad_mac.yaml --out " + out);
  CHECK(r.code == 2);
  CHECK(r.output.find("bad_mac") != std::string::npos);
  CHECK(r.output.find("robots[1].mac") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}
