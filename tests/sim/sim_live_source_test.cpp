// csi-capture's simulated source: what it delivers is exactly the robot's log that `wsr simulate`
// writes for the same scenario (the .dat files are the independent reference), and nothing is
// delivered before its simulated reception time.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "sources/simulated_source.hpp"
#include "wsr/core/error.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/sim/dataset_writer.hpp"
#include "wsr/sim/scenario.hpp"
#include "wsr/sim/simulated_team.hpp"

using namespace wsr;

namespace {

std::vector<std::vector<uint8_t>> Drain(csi_capture::SimulatedCsiSource& source) {
  std::vector<std::vector<uint8_t>> bodies;
  while (!source.AtEnd()) {
    auto m = source.Next(std::chrono::milliseconds(100));
    if (!m) continue;
    REQUIRE(m->code == csi::kBfeeCode);
    bodies.push_back(m->body);
  }
  return bodies;
}

}  // namespace

TEST_CASE("Simulated source delivers each robot's log as wsr simulate writes it") {
  sim::Scenario s = sim::DefaultScenario();
  s.duration_s = 2.5;  // one second of motion is enough to exercise every link
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("wsr-sim-src-" + std::to_string(::getpid()))).string();
  const sim::RunTruth truth = sim::WriteDataset(s, dir).at(0);  // one requester: one run
  std::size_t compared = 0;
  for (const auto& robot : s.robots) {
    const bool requester = robot.role == sim::Role::kRequester;
    const std::string dat =
        truth.location_dir + "/csi_" + (requester ? std::string("rx") : robot.name) + "_" + truth.run_name + ".dat";
    const csi::DatReadResult file = csi::ReadDatFile(dat);
    REQUIRE(!file.records.empty());

    csi_capture::SimulatedSourceConfig c;
    c.robot = robot.name;
    c.speed_factor = 0.0;  // as fast as possible
    csi_capture::SimulatedCsiSource source(s, c);
    const auto bodies = Drain(source);
    INFO(dat);
    // The file is cut at a 4 KiB boundary inside a record (the scenario's torn_tail, like the
    // dataset's stdio-buffered logger): every complete record must be the source's message at the same
    // index, and what the file lacks is less than one buffer plus the torn record.
    REQUIRE(bodies.size() >= file.records.size());
    std::size_t missing_bytes = 0;
    for (std::size_t i = file.records.size(); i < bodies.size(); ++i) missing_bytes += bodies[i].size() + 3;
    CHECK(missing_bytes < 4096 + bodies.back().size() + 3);
    for (std::size_t i = 0; i < file.records.size(); ++i) {
      REQUIRE(bodies[i] == csi::EncodeRecordBody(file.records[i]));
      ++compared;
    }
    CHECK(source.stats().messages == bodies.size());
  }
  CHECK(compared > 1000);
  std::filesystem::remove_all(dir);
}

TEST_CASE("Simulated source paces records by their simulated reception time") {
  sim::Scenario s = sim::DefaultScenario();
  s.duration_s = 0.6;
  csi_capture::SimulatedSourceConfig c;
  c.robot = s.robots.at(s.RequesterIndex()).name;
  c.speed_factor = 2.0;
  const auto start = std::chrono::system_clock::now() + std::chrono::milliseconds(200);
  c.start_at_unix_ms = std::chrono::duration_cast<std::chrono::milliseconds>(start.time_since_epoch()).count();
  const double start_s = 1e-3 * static_cast<double>(c.start_at_unix_ms);
  csi_capture::SimulatedCsiSource source(s, c);
  // The reference: the same team stepped offline gives each record's simulated reception time.
  sim::SimulatedTeam team(s);
  std::vector<double> due_s;
  for (const auto& r : team.RunToEnd().records) {
    if (r.robot == s.RequesterIndex()) due_s.push_back(start_s + r.sim_time_s / c.speed_factor);
  }
  std::size_t i = 0;
  while (!source.AtEnd()) {
    auto m = source.Next(std::chrono::milliseconds(50));
    if (!m) continue;
    REQUIRE(i < due_s.size());
    // Never early (delivery is at or after the due instant; lateness is scheduling, not asserted).
    CHECK(1e-9 * static_cast<double>(m->host_realtime_ns) >= due_s[i] - 1e-6);
    ++i;
  }
  CHECK(i == due_s.size());
}

TEST_CASE("Simulated source refuses a robot that is not in the scenario, naming it") {
  csi_capture::SimulatedSourceConfig c;
  c.robot = "tx9";
  try {
    csi_capture::SimulatedCsiSource source(sim::DefaultScenario(), c);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("'tx9'") != std::string::npos);
  }
}
