#include "pose_provider_config.hpp"

#include "wsr/config/scenario_loader.hpp"

namespace wsr::pose_provider {

namespace {

const std::vector<std::pair<std::string, PoseSourceKind>>& SourceChoices() {
  static const std::vector<std::pair<std::string, PoseSourceKind>> choices{
      {"trajectory_file", PoseSourceKind::kTrajectoryFile},
      {"odometry_topic", PoseSourceKind::kOdometryTopic},
      {"static", PoseSourceKind::kStatic},
      {"simulated", PoseSourceKind::kSimulated}};
  return choices;
}

// The sub-section of one source kind into 'c'.
void LoadKind(const config::Node& s, PoseSourceKind kind, PoseProviderConfig& c) {
  switch (kind) {
    case PoseSourceKind::kTrajectoryFile: {
      const config::Node t = s.Child("trajectory_file");
      c.trajectory_path = t.Path("file");
      c.trajectory_format = t.Enum("format",
                                   {{"mocap", TrajectoryFormat::kMocap},
                                    {"t265", TrajectoryFormat::kT265},
                                    {"odom", TrajectoryFormat::kOdom},
                                    {"generic", TrajectoryFormat::kGeneric}},
                                   TrajectoryFormat::kMocap);
      c.speed_factor = t.Double("speed_factor", 1.0, 0.0, 1000.0);
      c.reference_time_s = t.Double("reference_time_s", 0.0, 0.0, 1e10);
      c.start_at_unix_ms = static_cast<int64_t>(t.Double("start_at_unix_ms", 0.0, 0.0, 1e14));
      return;
    }
    case PoseSourceKind::kOdometryTopic: {
      const config::Node t = s.Child("odometry_topic");
      c.odometry_topic = t.String("topic");
      if (c.odometry_topic.rfind("rt/", 0) != 0) {
        t.Fail("topic", "'" + c.odometry_topic + "' must be a DDS topic name (ROS /x/odom is rt/x/odom)");
      }
      return;
    }
    case PoseSourceKind::kSimulated: {
      const config::Node t = s.Child("simulated");
      c.scenario_path = t.Path("scenario_file");
      c.sim_robot = t.String("robot", "");
      c.sim_sensor = t.Enum(
          "sensor",
          {{"mocap", sim::PoseSensor::kMocap}, {"t265", sim::PoseSensor::kT265}, {"odom", sim::PoseSensor::kOdom}},
          sim::PoseSensor::kT265);
      c.speed_factor = t.Double("speed_factor", 1.0, 0.0, 1000.0);
      c.start_at_unix_ms = static_cast<int64_t>(t.Double("start_at_unix_ms", 0.0, 0.0, 1e14));
      c.sim_truth_rate_hz = t.Double("truth_rate_hz", 5.0, 0.1, 1000.0);
      return;
    }
    case PoseSourceKind::kStatic: {
      const config::Node t = s.Child("static");
      c.static_position_m = t.Vector3("position_m");
      c.static_rate_hz = t.Double("rate_hz", 5.0, 0.1, 1000.0);
      return;
    }
  }
}

}  // namespace

PoseProviderConfig LoadPoseProviderConfig(const config::Node& s, const config::RobotConfig& robot) {
  PoseProviderConfig c;
  c.source = s.Enum("source", SourceChoices(), PoseSourceKind::kTrajectoryFile);
  c.frame_id = s.String("frame_id", "world");
  const bool offset_given = s.Has("antenna_offset_m");
  c.antenna_offset_m = s.Vector3("antenna_offset_m", Eigen::Vector3d::Zero());
  c.wait_for_readers = s.Int("wait_for_readers", 0, 0, 1000);
  c.wait_for_readers_timeout_s = s.Double("wait_for_readers_timeout_s", 10.0, 0.0, 3600.0);
  c.status_period_s = s.Double("status_period_s", 1.0, 0.05, 60.0);
  LoadKind(s, c.source, c);
  // The other kinds' sections, when present, are checked too (into a scratch copy).
  for (const auto& [name, kind] : SourceChoices()) {
    if (kind == c.source || !s.Has(name)) continue;
    PoseProviderConfig scratch;
    LoadKind(s, kind, scratch);
  }
  if (c.source == PoseSourceKind::kSimulated) {
    c.scenario = config::LoadScenarioFile(c.scenario_path);
    if (c.sim_robot.empty()) c.sim_robot = robot.name;
    bool found = false;
    for (const auto& r : c.scenario->robots) found = found || r.name == c.sim_robot;
    if (!found) {
      s.Child("simulated").Fail("robot", "scenario " + c.scenario_path + " has no robot '" + c.sim_robot + "'");
    }
    if (!offset_given) {
      const auto& sensors = c.scenario->sensors;
      c.antenna_offset_m = c.sim_sensor == sim::PoseSensor::kMocap  ? sensors.mocap.antenna_offset_m
                           : c.sim_sensor == sim::PoseSensor::kOdom ? sensors.odom.antenna_offset_m
                                                                    : sensors.t265.antenna_offset_m;
    }
  }
  s.Close();
  return c;
}

}  // namespace wsr::pose_provider
