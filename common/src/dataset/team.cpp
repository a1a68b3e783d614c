#include "wsr/dataset/team.hpp"

#include "wsr/core/error.hpp"

namespace wsr::dataset {

const TeamNeighbour* Team::Find(const std::string& name) const {
  for (const TeamNeighbour& n : neighbours) {
    if (n.name == name) return &n;
  }
  return nullptr;
}

Eigen::Vector3d StartOfMotion(const std::vector<trajectory::PoseSample>& poses, double motion_threshold_m) {
  const trajectory::MotionSegment seg = trajectory::DetectMotionSegment(poses, motion_threshold_m);
  return poses[seg.empty() ? 0 : seg.begin].position_m;
}

Team ResolveTeam(const TeamInputs& in) {
  Team team;
  if (in.rx_mac) {
    team.rx_mac = *in.rx_mac;
  } else {
    std::vector<std::vector<csi::CsiRecord>> logs;
    for (const auto& [name, log] : in.neighbour_logs) logs.push_back(*log);
    team.rx_mac = InferRxMac(logs);
  }
  for (const auto& [name, log] : in.neighbour_logs) {
    TeamNeighbour n;
    n.name = name;
    const auto known = in.neighbour_macs.find(name);
    if (known != in.neighbour_macs.end()) {
      n.mac = known->second;
    } else if (in.rx_log) {
      n.mac = InferNeighbourMac(*in.rx_log, *log, team.rx_mac);
    }
    const auto pos = in.neighbour_positions_m.find(name);
    if (pos != in.neighbour_positions_m.end()) n.position_m = pos->second;
    team.neighbours.push_back(std::move(n));
  }
  if (in.truth_trajectory && !in.truth_trajectory->empty()) {
    team.truth_motion = trajectory::DetectMotionSegment(*in.truth_trajectory, in.motion_threshold_m);
    team.truth_origin_m = (*in.truth_trajectory)[team.truth_motion.empty() ? 0 : team.truth_motion.begin].position_m;
  }
  return team;
}

Eigen::Vector3d AntennaOffsetOf(const DatasetConfig& config, trajectory::TrajectoryFormat format) {
  const auto it = config.antenna_offset_m.find(format);
  return it != config.antenna_offset_m.end() ? it->second : DefaultAntennaOffset(format);
}

RunTeam ReadRunTeam(const RunFiles& run, const DatasetConfig& config, double motion_threshold_m) {
  const auto mocap_it = run.trajectories.find(trajectory::TrajectoryFormat::kMocap);
  if (mocap_it == run.trajectories.end()) {
    throw InputError(run.dir + ": run " + run.run + " has no motion-capture trajectory (rx_trajectory_" + run.run +
                     "_.csv) for the ground truth");
  }
  if (run.groundtruth_path.empty()) throw InputError(run.dir + ": missing groundtruth_positions.json");
  RunTeam out;
  out.groundtruth = ReadGroundTruth(run.groundtruth_path);
  out.rx = csi::ReadDatFile(run.rx_csi_path);
  for (const NeighbourFiles& n : run.neighbours) out.neighbours.push_back(csi::ReadDatFile(n.csi_path));
  out.mocap = trajectory::ApplyAntennaOffset(
      trajectory::ReadTrajectoryFile(mocap_it->second, trajectory::TrajectoryFormat::kMocap, &out.mocap_report),
      AntennaOffsetOf(config, trajectory::TrajectoryFormat::kMocap));

  TeamInputs in;
  in.rx_log = &out.rx.records;
  for (std::size_t i = 0; i < run.neighbours.size(); ++i) {
    in.neighbour_logs.emplace_back(run.neighbours[i].name, &out.neighbours[i].records);
  }
  in.rx_mac = RxMacOf(config, run);
  in.neighbour_macs = config.neighbour_macs;
  in.neighbour_positions_m = out.groundtruth.neighbour_positions_m;
  in.truth_trajectory = &out.mocap;
  in.motion_threshold_m = motion_threshold_m;
  out.team = ResolveTeam(in);
  return out;
}

}  // namespace wsr::dataset
