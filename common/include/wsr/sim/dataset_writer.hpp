#pragma once
// Writes a simulated run in exactly the published WSR dataset's layout, so that the tools that read
// the real dataset (wsr eval) read it unchanged:
//   DIR/Dataset/2D-Displacement_raw_data/<set>/<location>/
//       csi_rx_<run>.dat, csi_tx<N>_<run>.dat, rx_trajectory_<run>_.csv,
//       t265_rx_trajectory_<run>_.csv, odom_rx_trajectory_<run>_.csv, groundtruth_positions.json,
//       sim_truth_<run>.json (what the simulator knows and the dataset does not: not read by eval)
//   DIR/config_files/dataset.json  (the real file's structure; MACs of every robot; merged when
//                                   several scenarios write into the same DIR)
// With several requesters there is one run per requester, each in a location of its own,
// <location>_<requester>: that requester's log is csi_rx, its sensors the trajectories, and every other
// robot is a tx<N> (TxNames); dataset.json then gives each location's moving robot in
// rx_mac_by_location (docs/simulation.md, "Several requesters: one run each").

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

// The name each robot has as a neighbour in a run (its log csi_<name>_<run>.dat): a neighbour's own
// (tx<N>); a requester's own when it is tx<N>, else tx<M+1>, tx<M+2>, ... in the file's order, M the
// highest tx number in the team (1 when there is none). The same in every run of the team.
std::vector<std::string> TxNames(const Scenario& scenario);

// What the simulator knows about one link.
struct LinkTruth {
  std::string name;        // tx<N> (TxNames)
  std::size_t robot = 0;   // index into Scenario::robots
  bool requester = false;  // the other end asks too
  csi::MacAddress mac{};
  // Antenna at the start of the requester's motion; for a robot that itself moves during that motion
  // (moves_during_motion: farther than 6 mm from there) its mean position over the motion.
  Eigen::Vector3d position_m{0, 0, 0};
  bool moves_during_motion = false;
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
  std::size_t requester = 0;  // index into Scenario::robots
  std::string run_name;
  std::string location_dir;  // absolute or as given: DIR/Dataset/.../<location>
  std::vector<std::string> files;
  double motion_start_sim_s = 0.0;
  double motion_end_sim_s = 0.0;
  Eigen::Vector3d rx_start_m{0, 0, 0};
  std::vector<LinkTruth> links;
  TeamStats stats;
};

// Ground truth of a finished (or never started) team for the run of 'requester' (index into
// Scenario::robots): the motion window is where its path is moving, the links go to every other robot
// in the file's order. Without 'requester': the only one (throws ScenarioError with several).
RunTruth ComputeRunTruth(const SimulatedTeam& team, const std::vector<LoggedRecord>& records, std::size_t requester);
RunTruth ComputeRunTruth(const SimulatedTeam& team, const std::vector<LoggedRecord>& records);

// Runs 'scenario' to the end and writes it under 'out_dir': one run per requester, in the file's
// order. 'run_name' overrides the name derived from start_epoch_s. Throws InputError naming the file
// on I/O failure or on a dataset.json in 'out_dir' whose MAC for a robot name (or a location's moving
// robot) disagrees with this scenario.
std::vector<RunTruth> WriteDataset(const Scenario& scenario, const std::string& out_dir,
                                   const std::string& run_name = "");

}  // namespace wsr::sim
