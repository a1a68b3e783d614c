#include "demo_team.hpp"

#include <algorithm>

#include "wsr/core/error.hpp"
#include "wsr/dataset/team.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

namespace wsr::cli {
namespace {

double FirstHostTime(const std::vector<csi::CsiRecord>& records) {
  for (const csi::CsiRecord& r : records) {
    if (r.format == csi::RecordFormat::kWsr) return r.HostTimeS();
  }
  return 0.0;
}

}  // namespace

const DemoRobot* DemoTeam::Find(const std::string& name) const {
  for (const DemoRobot& r : robots) {
    if (r.name == name) return &r;
  }
  return nullptr;
}

double DemoTeam::ReferenceTimeOf(const DemoRobot& robot) const {
  const double ref = robot.moving ? rx_reference_time_s : robot.csi_first_s - lead_s;
  return ref > 0 ? ref : 0.0;
}

const dataset::RunFiles& SelectRun(const std::vector<dataset::RunFiles>& runs, const std::string& which,
                                   const std::string& root) {
  if (runs.empty()) throw InputError(root + ": no runs");
  if (which.empty()) return runs.front();
  for (const auto& r : runs) {
    if (r.run == which || r.location == which || r.location + "/" + r.run == which) return r;
  }
  throw InputError("no run '" + which + "' under " + root);
}

DemoTeam ResolveDemoTeam(const dataset::RunFiles& run, const dataset::DatasetConfig& config,
                         trajectory::TrajectoryFormat displacement) {
  const auto traj_it = run.trajectories.find(displacement);
  if (traj_it == run.trajectories.end()) {
    throw InputError("run " + run.run + " has no '" + ToString(displacement) + "' trajectory");
  }
  // The motion threshold the engines use (their default), so that the truth is `wsr eval`'s.
  const dataset::RunTeam rt = dataset::ReadRunTeam(run, config, pipeline::BearingConfig{}.motion_threshold_m);

  DemoTeam team;
  team.location = run.location;
  team.run = run.run;
  team.channel = rt.groundtruth.channel;
  team.displacement = displacement;
  team.trajectory_path = traj_it->second;
  team.antenna_offset_m = dataset::AntennaOffsetOf(config, displacement);
  team.truth_origin_m = *rt.team.truth_origin_m;

  DemoRobot rx;
  rx.name = "rx";
  rx.moving = true;
  rx.csi_path = run.rx_csi_path;
  rx.mac = rt.team.rx_mac;
  rx.csi_first_s = FirstHostTime(rt.rx.records);
  team.robots.push_back(rx);
  for (std::size_t i = 0; i < run.neighbours.size(); ++i) {
    const dataset::TeamNeighbour& member = rt.team.neighbours[i];
    if (!member.mac) {
      team.left_out.push_back("skipping " + member.name + ": cannot identify its MAC");
      continue;
    }
    DemoRobot r;
    r.name = member.name;
    r.csi_path = run.neighbours[i].csi_path;
    r.mac = *member.mac;
    r.position_m = member.position_m;
    r.csi_first_s = FirstHostTime(rt.neighbours[i].records);
    team.robots.push_back(r);
  }

  const trajectory::MotionSegment& seg = rt.team.truth_motion;
  double z_min = 1e9, z_max = -1e9;
  for (std::size_t i = seg.empty() ? 0 : seg.begin; i < (seg.empty() ? rt.mocap.size() : seg.end); ++i) {
    z_min = std::min(z_min, rt.mocap[i].position_m.z());
    z_max = std::max(z_max, rt.mocap[i].position_m.z());
  }
  team.spatial = z_max - z_min > 0.10;

  const std::vector<trajectory::PoseSample> traj = trajectory::ReadTrajectoryFile(team.trajectory_path, displacement);
  const double csi_first_s = rx.csi_first_s;
  team.rx_reference_time_s = std::min(traj.front().t_s, csi_first_s > 0 ? csi_first_s : traj.front().t_s);
  team.lead_s = csi_first_s > 0 ? csi_first_s - team.rx_reference_time_s : 0.0;
  team.duration_s = std::max(traj.back().t_s, csi_first_s) - team.rx_reference_time_s;
  return team;
}

}  // namespace wsr::cli
