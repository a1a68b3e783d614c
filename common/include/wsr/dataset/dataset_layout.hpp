#pragma once
// The published WSR dataset layout: ROOT/Dataset/.../<SET>/<location>/ holding, per run stamp,
// csi_rx_<run>.dat, csi_tx<N>_<run>.dat, {rx,t265_rx,odom_rx}_trajectory_<run>_.csv, and one
// groundtruth_positions.json per location; ROOT/config_files/dataset.json holds the MACs.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wsr/csi/csi_record.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::dataset {

struct NeighbourFiles {
  std::string name;      // "tx2"
  std::string csi_path;  // csi_tx2_<run>.dat
};

struct RunFiles {
  std::string set;       // "LOS_Set_A"
  std::string location;  // "0627_2D-multi-link_A_L1"
  std::string run;       // "2021-06-27_202550"
  std::string dir;
  std::string rx_csi_path;
  std::vector<NeighbourFiles> neighbours;                            // sorted by name
  std::map<trajectory::TrajectoryFormat, std::string> trajectories;  // present files only
  std::string groundtruth_path;                                      // empty when missing
  bool nlos() const { return set.find("NLOS") != std::string::npos; }
};

// The run of one rx log DIR/csi_rx_<run>.dat: the files of that run in DIR (what is missing stays
// empty); nullopt when the file name is not csi_rx_<run>.dat.
std::optional<RunFiles> RunFilesOf(const std::string& rx_csi_path);

// Every run under 'root' (recursively), sorted by set, location, run. Throws InputError when 'root'
// has no runs at all. Runs with missing pieces are still listed (the caller reports what is missing).
std::vector<RunFiles> FindRuns(const std::string& root);

struct GroundTruth {
  int channel = 108;
  int rx_id = 0;                                                 // true_rx_position: the location number
  std::map<std::string, Eigen::Vector3d> neighbour_positions_m;  // "tx2" → position (mocap frame)
};
// Throws InputError naming the file and the missing/invalid key.
GroundTruth ReadGroundTruth(const std::string& path);

struct DatasetConfig {
  std::optional<csi::MacAddress> rx_mac;
  // "<set>/<location>" → the moving robot's MAC of that location's runs, where it is not the file's one
  // rx_mac (rx_mac_by_location: `wsr simulate` of several requesters writes one location per requester).
  std::map<std::string, csi::MacAddress> rx_mac_by_location;
  std::map<std::string, csi::MacAddress> neighbour_macs;                     // "tx2" → MAC
  std::map<trajectory::TrajectoryFormat, Eigen::Vector3d> antenna_offset_m;  // per displacement source
};
// Reads ROOT/config_files/dataset.json when present (missing keys stay empty); the published
// antenna offsets are the defaults.
DatasetConfig ReadDatasetConfig(const std::string& root);
// The moving robot's MAC of 'run' if the config knows it: its location's, else the file's rx_mac.
std::optional<csi::MacAddress> RxMacOf(const DatasetConfig& config, const RunFiles& run);
Eigen::Vector3d DefaultAntennaOffset(trajectory::TrajectoryFormat format);

// Without a config: the moving robot's MAC is the one most common in the neighbours' logs; each
// neighbour's MAC is the MAC in the moving robot's log whose records, paired by id with the
// neighbour's records of the moving robot, have the most reciprocal channel (correlation of
// subcarrier magnitudes of forward and reverse CSI).
csi::MacAddress InferRxMac(const std::vector<std::vector<csi::CsiRecord>>& neighbour_logs);
std::optional<csi::MacAddress> InferNeighbourMac(const std::vector<csi::CsiRecord>& rx_log,
                                                 const std::vector<csi::CsiRecord>& neighbour_log,
                                                 const csi::MacAddress& rx_mac);

}  // namespace wsr::dataset
