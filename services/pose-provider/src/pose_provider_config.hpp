#pragma once
// The pose-provider's section of a robot's config (pose_provider:), DDS-free so that it is testable
// alone. `source:` picks the pose source; each kind has its own sub-section. Every sub-section present
// is validated, the chosen one is used (the others may stay in the file for switching).

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "wsr/config/node.hpp"
#include "wsr/config/robot_config.hpp"
#include "wsr/sim/scenario.hpp"
#include "wsr/sim/simulated_team.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::pose_provider {

enum class PoseSourceKind { kTrajectoryFile, kOdometryTopic, kStatic, kSimulated };

struct PoseProviderConfig {
  PoseSourceKind source = PoseSourceKind::kTrajectoryFile;
  std::string frame_id = "world";
  Eigen::Vector3d antenna_offset_m{0, 0, 0};  // simulated without one: the scenario's sensor offset
  // trajectory_file
  std::string trajectory_path;
  TrajectoryFormat trajectory_format = TrajectoryFormat::kMocap;
  double speed_factor = 1.0;      // 0 = as fast as possible
  double reference_time_s = 0.0;  // recorded time at the start instant; 0 = first pose
  int64_t start_at_unix_ms = 0;
  // odometry_topic
  std::string odometry_topic;
  // static
  Eigen::Vector3d static_position_m{0, 0, 0};
  double static_rate_hz = 5.0;
  // simulated (speed_factor and start_at_unix_ms as above)
  std::string scenario_path;
  std::optional<sim::Scenario> scenario;  // loaded from scenario_path when the source is simulated
  std::string sim_robot;                  // scenario robot name (default: robot.name)
  sim::PoseSensor sim_sensor = sim::PoseSensor::kT265;
  double sim_truth_rate_hz = 5.0;  // robots without pose sensors: true position at this rate
  // common
  int wait_for_readers = 0;
  double wait_for_readers_timeout_s = 10.0;
  double status_period_s = 1.0;
};

// Reads and closes the section (and, for source: simulated, loads the scenario).
PoseProviderConfig LoadPoseProviderConfig(const config::Node& section, const config::RobotConfig& robot);

}  // namespace wsr::pose_provider
