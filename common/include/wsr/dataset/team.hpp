#pragma once
// Who is who in one recorded run, worked out in one place for `wsr eval`, `wsr aoa` and `wsr demo`:
// the moving robot's MAC, each neighbour's MAC and ground-truth position, and the point the ground
// truth is measured from (the moving robot at the start of its motion, in the truth's frame).

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "wsr/csi/csi_record.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/dataset/dataset_layout.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::dataset {

// What is known of a run. The logs and the trajectory must outlive the call.
struct TeamInputs {
  const std::vector<csi::CsiRecord>* rx_log = nullptr;  // the moving robot's log
  // Each neighbour's name and log, in the order the result keeps.
  std::vector<std::pair<std::string, const std::vector<csi::CsiRecord>*>> neighbour_logs;
  std::optional<csi::MacAddress> rx_mac;                         // known (dataset config, flag); else inferred
  std::map<std::string, csi::MacAddress> neighbour_macs;         // known ones; the others are inferred
  std::map<std::string, Eigen::Vector3d> neighbour_positions_m;  // ground truth (the truth's frame)
  // The moving robot's antenna in the ground truth's frame (motion capture, antenna offset applied);
  // nullptr or empty when there is none.
  const std::vector<trajectory::PoseSample>* truth_trajectory = nullptr;
  double motion_threshold_m = 0.006;  // the bearing settings' motion_threshold_m (this is their default)
};

struct TeamNeighbour {
  std::string name;
  std::optional<csi::MacAddress> mac;         // empty: no MAC of the moving robot's log pairs with its log
  std::optional<Eigen::Vector3d> position_m;  // empty: no ground truth for it
};

struct Team {
  csi::MacAddress rx_mac{};
  std::vector<TeamNeighbour> neighbours;  // in the order of TeamInputs::neighbour_logs
  // The ground truth's origin: the truth trajectory's position at the start of its motion (the start
  // pose when it does not move); empty without a truth trajectory.
  std::optional<Eigen::Vector3d> truth_origin_m;
  trajectory::MotionSegment truth_motion;  // the motion segment of the truth trajectory
  const TeamNeighbour* Find(const std::string& name) const;
};

// Known MACs win; the others come from InferRxMac / InferNeighbourMac (dataset_layout.hpp).
Team ResolveTeam(const TeamInputs& inputs);

// The position at the start of the motion segment of 'poses' (the first pose when it does not move).
// 'poses' must not be empty.
Eigen::Vector3d StartOfMotion(const std::vector<trajectory::PoseSample>& poses, double motion_threshold_m);

// A run of the published layout read for its team: the logs, the ground truth, the motion-capture
// trajectory (with the dataset config's mocap antenna offset) and the team resolved from them.
struct RunTeam {
  csi::DatReadResult rx;
  std::vector<csi::DatReadResult> neighbours;  // in the order of RunFiles::neighbours
  GroundTruth groundtruth;
  std::vector<trajectory::PoseSample> mocap;
  trajectory::TrajectoryReport mocap_report;
  Team team;
};
// Throws InputError naming the run and the file when its motion-capture trajectory or its
// groundtruth_positions.json is missing, or a file cannot be read.
RunTeam ReadRunTeam(const RunFiles& run, const DatasetConfig& config, double motion_threshold_m);

// The antenna offset of 'format' in 'config' (its default when the config has none).
Eigen::Vector3d AntennaOffsetOf(const DatasetConfig& config, trajectory::TrajectoryFormat format);

}  // namespace wsr::dataset
