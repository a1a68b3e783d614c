#include "demo_team.hpp"

#include <algorithm>

#include "wsr/core/error.hpp"
#include "wsr/dataset/team.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"
#include "wsr/sim/dataset_writer.hpp"
#include "wsr/sim/motion.hpp"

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

std::optional<Eigen::Vector3d> DemoTeam::NeighbourTruthM(const std::string& robot, const std::string& neighbour) const {
  const DemoRobot* r = Find(robot);
  if (!r) return std::nullopt;
  const auto it = r->neighbour_truth_m.find(neighbour);
  if (it == r->neighbour_truth_m.end()) return std::nullopt;
  return it->second;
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

  DemoRobot rx;
  rx.name = "rx";
  rx.moving = true;
  rx.csi_path = run.rx_csi_path;
  rx.mac = rt.team.rx_mac;
  rx.csi_first_s = FirstHostTime(rt.rx.records);
  rx.truth_origin_m = *rt.team.truth_origin_m;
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
    if (member.position_m) rx.neighbour_truth_m[r.name] = *member.position_m;
    team.robots.push_back(r);
  }
  team.robots.insert(team.robots.begin(), rx);

  const trajectory::MotionSegment& seg = rt.team.truth_motion;
  double z_min = 1e9, z_max = -1e9;
  for (std::size_t i = seg.empty() ? 0 : seg.begin; i < (seg.empty() ? rt.mocap.size() : seg.end); ++i) {
    z_min = std::min(z_min, rt.mocap[i].position_m.z());
    z_max = std::max(z_max, rt.mocap[i].position_m.z());
  }
  team.spatial = z_max - z_min > 0.10;

  const std::vector<trajectory::PoseSample> traj = trajectory::ReadTrajectoryFile(team.trajectory_path, displacement);
  const double csi_first_s = team.robots.front().csi_first_s;
  team.rx_reference_time_s = std::min(traj.front().t_s, csi_first_s > 0 ? csi_first_s : traj.front().t_s);
  team.lead_s = csi_first_s > 0 ? csi_first_s - team.rx_reference_time_s : 0.0;
  team.duration_s = std::max(traj.back().t_s, csi_first_s) - team.rx_reference_time_s;
  return team;
}

DemoTeam ResolveScenarioTeam(const sim::Scenario& scenario, trajectory::TrajectoryFormat displacement) {
  DemoTeam team;
  team.location = scenario.output.location_name;
  team.run =
      !scenario.output.run_name.empty() ? scenario.output.run_name : sim::RunNameFromEpoch(scenario.start_epoch_s);
  team.channel = scenario.radio.channel;
  team.displacement = displacement;
  const sim::PoseSensorSpec& sensor = displacement == trajectory::TrajectoryFormat::kMocap  ? scenario.sensors.mocap
                                      : displacement == trajectory::TrajectoryFormat::kOdom ? scenario.sensors.odom
                                                                                            : scenario.sensors.t265;
  team.antenna_offset_m = sensor.antenna_offset_m;
  team.duration_s = scenario.EffectiveDurationS();

  std::vector<sim::MotionPath> paths;
  for (const sim::RobotSpec& spec : scenario.robots) paths.emplace_back(spec.trajectory);
  // Whether robot 'i' drives at some time in [t0, t1].
  const auto drives_during = [&paths](std::size_t i, double t0, double t1) {
    for (const auto& [from, to] : paths[i].DriveIntervalsS()) {
      if (from < t1 && to > t0) return true;
    }
    return false;
  };
  std::vector<std::size_t> order = scenario.RequesterIndices();
  std::vector<std::size_t> rest = scenario.NeighbourIndices();
  std::sort(rest.begin(), rest.end(),
            [&scenario](std::size_t a, std::size_t b) { return scenario.robots[a].name < scenario.robots[b].name; });
  order.insert(order.end(), rest.begin(), rest.end());
  for (const std::size_t i : order) {
    const sim::RobotSpec& spec = scenario.robots[i];
    DemoRobot r;
    r.name = spec.name;
    r.sim_name = spec.name;
    r.mac = spec.mac;
    r.moving = spec.role == sim::Role::kRequester;
    if (paths[i].DriveIntervalsS().empty()) r.position_m = paths[i].At(0.0).position_m;
    if (r.moving) {
      const auto drives = paths[i].DriveIntervalsS();
      if (drives.empty()) {
        throw InputError("scenario robot '" + spec.name + "' is a requester that never drives: it has no aperture");
      }
      const auto [t0, t1] = drives.front();
      r.truth_origin_m = paths[i].At(t0).position_m;
      for (std::size_t j = 0; j < scenario.robots.size(); ++j) {
        if (j != i && !drives_during(j, t0, t1))
          r.neighbour_truth_m[scenario.robots[j].name] = paths[j].At(t0).position_m;
      }
      // A ground robot's aperture is planar; one whose antenna height changes more than 10 cm needs spatial
      // steering (as for a dataset run).
      double z_min = 1e9, z_max = -1e9;
      for (int k = 0; k <= 100; ++k) {
        const double z = paths[i].At(t0 + (t1 - t0) * k / 100.0).position_m.z();
        z_min = std::min(z_min, z);
        z_max = std::max(z_max, z);
      }
      team.spatial = team.spatial || z_max - z_min > 0.10;
    }
    team.robots.push_back(r);
  }
  return team;
}

}  // namespace wsr::cli
