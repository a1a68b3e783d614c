#pragma once
// Writes a simulated run in exactly the published WSR dataset's layout, so that the tools that read
// the real dataset (wsr eval) read it unchanged:
//   DIR/Dataset/2D-Displacement_raw_data/<set>/<location>/
//       csi_rx_<run>.dat, csi_tx<N>_<run>.dat, rx_trajectory_<run>_.csv,
//       t265_rx_trajectory_<run>_.csv, odom_rx_trajectory_<run>_.csv, groundtruth_positions.json,
//       sim_truth_<run>.json (what the simulator knows and the dataset does not: not read by eval)
//   DIR/config_files/dataset.json  (the real file's structure; MACs of every robot; merged when
//                                   several scenarios write into the same DIR)

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wsr/csi/csi_record.hpp"
#include "wsr/sim/scenario.hpp"
#include "wsr/sim/simulated_team.hpp"

namespace wsr::sim {

// "YYYY-MM-DD_HHMMSS" of a Unix time, UTC.
std::string RunNameFromEpoch(double epoch_s);

// The bytes of one robot's .dat log. With 'torn_tail' the log is cut at the last 4 KiB boundary that
// falls inside a record, as log_to_file's stdio buffer leaves it when the logger is killed.
std::vector<uint8_t> EncodeLog(const std::vector<csi::CsiRecord>& records, bool torn_tail);

// What the simulator knows about one link.
struct LinkTruth {
  std::string name;  // tx<N>
  csi::MacAddress mac{};
  Eigen::Vector3d position_m{0, 0, 0};  // neighbour antenna at the start of the requester's motion
  std::size_t forward_records = 0;      // in the requester's log (replies)
  std::size_t reverse_records = 0;      // in the neighbour's log (requests)
  double azimuth_from_start_deg = 0.0;  // from the requester's antenna where its motion starts
  double polar_from_start_deg = 90.0;
  double azimuth_from_centroid_deg = 0.0;  // from the mean antenna position during the motion
  double polar_from_centroid_deg = 90.0;
  double range_from_start_m = 0.0;  // distance from the requester's antenna where its motion starts
  double range_from_end_m = 0.0;    // ... and where it ends
};

struct RunTruth {
  std::string run_name;
  std::string location_dir;  // absolute or as given: DIR/Dataset/.../<location>
  std::vector<std::string> files;
  double motion_start_sim_s = 0.0;
  double motion_end_sim_s = 0.0;
  Eigen::Vector3d rx_start_m{0, 0, 0};
  std::vector<LinkTruth> links;
  TeamStats stats;
};

// Ground truth of a finished (or never started) team; the motion window is where the requester's
// path is moving.
RunTruth ComputeRunTruth(const SimulatedTeam& team, const std::vector<LoggedRecord>& records);

// Runs 'scenario' to the end and writes it under 'out_dir'. 'run_name' overrides the name derived
// from start_epoch_s. Throws InputError naming the file on I/O failure or on a dataset.json in
// 'out_dir' whose MAC for a robot name disagrees with this scenario.
RunTruth WriteDataset(const Scenario& scenario, const std::string& out_dir, const std::string& run_name = "");

}  // namespace wsr::sim
