#include "pose_provider_config.hpp"

#include "wsr/config/scenario_loader.hpp"

namespace wsr::pose_provider {

const std::vector<std::pair<std::string, PoseSourceKind>>& PoseSourceChoices() {
  static const std::vector<std::pair<std::string, PoseSourceKind>> choices{
      {"trajectory_file", PoseSourceKind::kTrajectoryFile},
      {"odometry_topic", PoseSourceKind::kOdometryTopic},
      {"static", PoseSourceKind::kStatic},
      {"simulated", PoseSourceKind::kSimulated}};
  return choices;
}

const char* ToString(PoseSourceKind kind) {
  for (const auto& [name, k] : PoseSourceChoices()) {
    if (k == kind) return name.c_str();
  }
  return "unknown";
}

namespace {

TrajectoryFileConfig LoadTrajectoryFile(const config::Node& t) {
  TrajectoryFileConfig c;
  c.path = t.Path("file");
  c.format = t.Enum("format",
                    {{"mocap", trajectory::TrajectoryFormat::kMocap},
                     {"t265", trajectory::TrajectoryFormat::kT265},
                     {"odom", trajectory::TrajectoryFormat::kOdom},
                     {"generic", trajectory::TrajectoryFormat::kGeneric}},
                    c.format);
  c.speed_factor = t.Double("speed_factor", c.speed_factor, 0.0, 1000.0);
  c.reference_time_s = t.Double("reference_time_s", c.reference_time_s, 0.0, 1e10);
  c.start_at_unix_ms = static_cast<int64_t>(t.Double("start_at_unix_ms", 0.0, 0.0, 1e14));
  return c;
}

OdometryTopicConfig LoadOdometryTopic(const config::Node& t) {
  OdometryTopicConfig c;
  c.topic = t.String("topic");
  if (c.topic.rfind("rt/", 0) != 0) {
    t.Fail("topic", "'" + c.topic + "' must be a DDS topic name (ROS /x/odom is rt/x/odom)");
  }
  return c;
}

StaticPoseConfig LoadStatic(const config::Node& t) {
  StaticPoseConfig c;
  c.position_m = t.Vector3("position_m");
  c.rate_hz = t.Double("rate_hz", c.rate_hz, 0.1, 1000.0);
  return c;
}

SimulatedPoseConfig LoadSimulated(const config::Node& t) {
  SimulatedPoseConfig c;
  c.scenario_path = t.Path("scenario_file");
  c.robot = t.String("robot", "");
  c.sensor =
      t.Enum("sensor",
             {{"mocap", sim::PoseSensor::kMocap}, {"t265", sim::PoseSensor::kT265}, {"odom", sim::PoseSensor::kOdom}},
             c.sensor);
  c.speed_factor = t.Double("speed_factor", c.speed_factor, 0.0, 1000.0);
  c.start_at_unix_ms = static_cast<int64_t>(t.Double("start_at_unix_ms", 0.0, 0.0, 1e14));
  c.truth_rate_hz = t.Double("truth_rate_hz", c.truth_rate_hz, 0.1, 1000.0);
  return c;
}

// The sub-section of one source kind into 'c'.
void LoadKind(const config::Node& s, PoseSourceKind kind, PoseProviderConfig& c) {
  const config::Node t = s.Child(ToString(kind));
  switch (kind) {
    case PoseSourceKind::kTrajectoryFile:
      c.trajectory_file = LoadTrajectoryFile(t);
      return;
    case PoseSourceKind::kOdometryTopic:
      c.odometry_topic = LoadOdometryTopic(t);
      return;
    case PoseSourceKind::kStatic:
      c.static_pose = LoadStatic(t);
      return;
    case PoseSourceKind::kSimulated:
      c.simulated = LoadSimulated(t);
      return;
  }
}

}  // namespace

PoseProviderConfig LoadPoseProviderConfig(const config::Node& s, const config::RobotConfig& robot) {
  PoseProviderConfig c;
  c.source = s.Enum("source", PoseSourceChoices(), PoseSourceKind::kTrajectoryFile);
  c.frame_id = s.String("frame_id", c.frame_id);
  const bool offset_given = s.Has("antenna_offset_m");
  c.antenna_offset_m = s.Vector3("antenna_offset_m", Eigen::Vector3d::Zero());
  c.wait_for_readers = s.Int("wait_for_readers", 0, 0, 1000);
  c.wait_for_readers_timeout_s = s.Double("wait_for_readers_timeout_s", 10.0, 0.0, 3600.0);
  c.status_period_s = s.Double("status_period_s", 1.0, 0.05, 60.0);
  LoadKind(s, c.source, c);
  // The other kinds' sections, when present, are checked too (into a scratch copy).
  for (const auto& [name, kind] : PoseSourceChoices()) {
    if (kind == c.source || !s.Has(name)) continue;
    PoseProviderConfig scratch;
    LoadKind(s, kind, scratch);
  }
  if (c.source == PoseSourceKind::kSimulated) {
    SimulatedPoseConfig& sim_config = c.simulated;
    sim_config.scenario = config::LoadScenarioFile(sim_config.scenario_path);
    if (sim_config.robot.empty()) sim_config.robot = robot.name;
    bool found = false;
    for (const auto& r : sim_config.scenario->robots) found = found || r.name == sim_config.robot;
    if (!found) {
      s.Child("simulated")
          .Fail("robot", "scenario " + sim_config.scenario_path + " has no robot '" + sim_config.robot + "'");
    }
    if (!offset_given) {
      const auto& sensors = sim_config.scenario->sensors;
      c.antenna_offset_m = sim_config.sensor == sim::PoseSensor::kMocap  ? sensors.mocap.antenna_offset_m
                           : sim_config.sensor == sim::PoseSensor::kOdom ? sensors.odom.antenna_offset_m
                                                                         : sensors.t265.antenna_offset_m;
    }
  }
  s.Close();
  return c;
}

}  // namespace wsr::pose_provider
