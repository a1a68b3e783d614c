// What the simulator writes, read back with the core's own readers: .dat framing byte for byte, the
// round-robin protocol's ids/MACs/clocks, and the published dataset layout.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "sim_support.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/dataset/dataset_layout.hpp"
#include "wsr/trajectory/trajectory.hpp"

using namespace wsr;
namespace fs = std::filesystem;

namespace {

sim::Scenario ShortTeam() {
  sim::Scenario s = sim::DefaultScenario();
  s.duration_s = 3.0;
  return s;
}

std::string TempDir(const std::string& tag) {
  const fs::path p = fs::temp_directory_path() / ("wsr_sim_test_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

}  // namespace

TEST_CASE("simulated .dat logs parse with the core reader and re-encode byte-exactly") {
  const sim::Scenario s = ShortTeam();
  const auto run = simtest::RunScenario(s);
  for (std::size_t robot = 0; robot < s.robots.size(); ++robot) {
    const std::vector<csi::CsiRecord> logged = simtest::RecordsOf(run.out, robot);
    REQUIRE(logged.size() > 300);
    INFO("robot " << s.robots[robot].name);

    SECTION("complete log") {
      const std::vector<uint8_t> bytes = sim::EncodeLog(logged, false);
      const csi::DatReadResult parsed = csi::ParseDat(bytes.data(), bytes.size());
      CHECK(parsed.issues.empty());
      REQUIRE(parsed.records.size() == logged.size());
      CHECK(parsed.stats.wsr_records == logged.size());
      for (std::size_t i = 0; i < logged.size(); ++i) {
        const std::vector<uint8_t> again = csi::EncodeDatRecord(parsed.records[i]);
        REQUIRE(parsed.spans[i].size == again.size());
        REQUIRE(std::equal(again.begin(), again.end(),
                           bytes.begin() + static_cast<std::ptrdiff_t>(parsed.spans[i].offset)));
        CHECK(again.size() == 2 + 231);  // 3×1 WSR record: L = 231
        CHECK(parsed.records[i].packet_id == logged[i].packet_id);
        CHECK(parsed.records[i].mac == logged[i].mac);
        CHECK(parsed.records[i].iq == logged[i].iq);
      }
    }
    SECTION("torn at a 4 KiB boundary like log_to_file") {
      const std::vector<uint8_t> bytes = sim::EncodeLog(logged, true);
      CHECK(bytes.size() % 4096 == 0);
      const csi::DatReadResult parsed = csi::ParseDat(bytes.data(), bytes.size());
      CHECK(parsed.stats.torn_tail == 1);
      CHECK(parsed.stats.bad_record == 0);
      // Only whole records before the cut survive, unchanged.
      CHECK(parsed.records.size() == bytes.size() / 233);
      for (std::size_t i = 0; i < parsed.records.size(); ++i) {
        CHECK(csi::EncodeDatRecord(parsed.records[i]) == csi::EncodeDatRecord(logged[i]));
      }
    }
  }
}

TEST_CASE("round-robin protocol: ids, MACs and unsynchronised clocks as in the dataset") {
  const sim::Scenario s = ShortTeam();
  sim::SimulatedTeam team(s);
  const sim::StepOutput out = team.RunToEnd();
  const std::size_t rq = team.requester();
  const auto& nbs = team.neighbours();
  const std::vector<csi::CsiRecord> rx_log = simtest::RecordsOf(out, rq);

  std::set<csi::MacAddress> nb_macs;
  for (std::size_t nb : nbs) nb_macs.insert(s.robots[nb].mac);
  uint32_t prev = 0;
  for (const csi::CsiRecord& r : rx_log) {
    CHECK(nb_macs.count(r.mac) == 1);  // the requester logs replies, stamped with the replier's MAC
    CHECK(r.packet_id > prev);         // one global counter, increasing
    prev = r.packet_id;
    CHECK(r.nrx == 3);
    CHECK(r.ntx == 1);
  }
  for (std::size_t k = 0; k < nbs.size(); ++k) {
    const std::vector<csi::CsiRecord> log = simtest::RecordsOf(out, nbs[k]);
    REQUIRE(!log.empty());
    uint32_t last = 0;
    for (const csi::CsiRecord& r : log) {
      CHECK(r.mac == s.robots[rq].mac);  // a neighbour logs the requests, with the requester's MAC
      CHECK(r.packet_id >= 2);
      CHECK((r.packet_id - s.radio.first_packet_id) % nbs.size() == k);  // round-robin slot k
      CHECK(r.packet_id > last);
      last = r.packet_id;
    }
    // The same packet on both clocks: neighbour time − requester time = its clock offset minus the
    // turnaround and airtime (≤ 0.22 ms), far from the truth without an offset.
    const auto fwd = channel::FilterByMac(rx_log, s.robots[nbs[k]].mac);
    const channel::PairingResult pairs = channel::PairByPacketId(fwd, log);
    REQUIRE(!pairs.pairs.empty());
    for (const channel::PacketPair& p : pairs.pairs) {
      const double dt = log[p.reverse].HostTimeS() - fwd[p.forward].HostTimeS();
      const double offset = s.robots[nbs[k]].clock_offset_s;
      CHECK(dt <= offset - 50e-6 + 1e-6);
      CHECK(dt >= offset - 250e-6 - 1e-6);
    }
  }
  // Requests every 2.7 ms ± 0.05 ms: consecutive ids in the requester's log are ≈ 2.7 ms apart.
  int checked = 0;
  for (std::size_t i = 1; i < rx_log.size(); ++i) {
    if (rx_log[i].packet_id != rx_log[i - 1].packet_id + 1) continue;
    const double dt = rx_log[i].HostTimeS() - rx_log[i - 1].HostTimeS();
    CHECK(dt == Approx(2.7e-3).margin(0.2e-3));
    ++checked;
  }
  CHECK(checked > 500);
}

TEST_CASE("WriteDataset writes the published layout that the dataset reader finds") {
  const std::string root = TempDir("layout");
  sim::Scenario s = ShortTeam();
  const sim::RunTruth truth = sim::WriteDataset(s, root).at(0);  // one requester: one run
  CHECK(truth.run_name == "2021-06-28_002512");                  // 1624839912 s, UTC

  const auto runs = dataset::FindRuns(root);
  REQUIRE(runs.size() == 1);
  const dataset::RunFiles& r = runs[0];
  CHECK(r.set == "LOS_Set_Sim");
  CHECK(r.location == "sim_default_L1");
  CHECK(r.run == truth.run_name);
  CHECK(fs::path(r.rx_csi_path).filename() == "csi_rx_2021-06-28_002512.dat");
  REQUIRE(r.neighbours.size() == 3);
  CHECK(fs::path(r.neighbours[0].csi_path).filename() == "csi_tx2_2021-06-28_002512.dat");
  CHECK(r.trajectories.count(trajectory::TrajectoryFormat::kMocap) == 1);
  CHECK(r.trajectories.count(trajectory::TrajectoryFormat::kT265) == 1);
  CHECK(r.trajectories.count(trajectory::TrajectoryFormat::kOdom) == 1);
  CHECK(fs::path(r.trajectories.at(trajectory::TrajectoryFormat::kMocap)).filename() ==
        "rx_trajectory_2021-06-28_002512_.csv");
  REQUIRE(!r.groundtruth_path.empty());

  const dataset::GroundTruth gt = dataset::ReadGroundTruth(r.groundtruth_path);
  CHECK(gt.channel == 108);
  const dataset::DatasetConfig cfg = dataset::ReadDatasetConfig(root);
  REQUIRE(cfg.rx_mac.has_value());
  CHECK(*cfg.rx_mac == s.robots[0].mac);
  for (std::size_t i = 1; i < s.robots.size(); ++i) {
    const auto& rb = s.robots[i];
    REQUIRE(gt.neighbour_positions_m.count(rb.name) == 1);
    CHECK((gt.neighbour_positions_m.at(rb.name) - rb.trajectory.start_m).norm() < 1e-9);
    REQUIRE(cfg.neighbour_macs.count(rb.name) == 1);
    CHECK(cfg.neighbour_macs.at(rb.name) == rb.mac);
  }
  CHECK((cfg.antenna_offset_m.at(trajectory::TrajectoryFormat::kOdom) - s.sensors.odom.antenna_offset_m).norm() <
        1e-12);

  // Trajectory files: parse with the core reader, rates as configured, every line ends with ','.
  const std::pair<trajectory::TrajectoryFormat, double> rates[] = {{trajectory::TrajectoryFormat::kMocap, 44.0},
                                                                   {trajectory::TrajectoryFormat::kT265, 100.0},
                                                                   {trajectory::TrajectoryFormat::kOdom, 13.0}};
  for (const auto& [format, rate] : rates) {
    const std::string path = r.trajectories.at(format);
    const auto poses = trajectory::ReadTrajectoryFile(path, format);
    REQUIRE(poses.size() > 10);
    const double measured = (poses.size() - 1) / (poses.back().t_s - poses.front().t_s);
    CHECK(measured == Approx(rate).epsilon(0.05));
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty()) CHECK(line.back() == ',');
    }
  }
  // The .dat logs in the folder are the ones the reader parses, torn like the dataset's.
  const csi::DatReadResult rx = csi::ReadDatFile(r.rx_csi_path);
  CHECK(rx.stats.torn_tail == 1);
  CHECK(fs::file_size(r.rx_csi_path) % 4096 == 0);
  CHECK(rx.records.size() + 20 >=
        truth.links[0].forward_records + truth.links[1].forward_records + truth.links[2].forward_records);

  // A second scenario into the same root adds its set and keeps the MACs; a conflicting MAC is refused.
  sim::Scenario other = s;
  other.output.set_name = "NLOS_Set_Sim";
  sim::WriteDataset(other, root);
  CHECK(dataset::FindRuns(root).size() == 2);
  sim::Scenario conflict = s;
  conflict.robots[1].mac = *csi::ParseMac("02:00:00:00:00:01");
  CHECK_THROWS_AS(sim::WriteDataset(conflict, root), InputError);
  fs::remove_all(root);
}
