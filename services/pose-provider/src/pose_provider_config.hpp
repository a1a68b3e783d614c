#pragma once
// The pose-provider's section of a robot's config (pose_provider:), DDS-free so that it is testable
// alone. `source:` picks the pose source; each kind has its own sub-section and config struct. Every
// sub-section present is validated, the chosen one is used (the others may stay in the file for
// switching).

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "wsr/config/node.hpp"
#include "wsr/config/robot_config.hpp"
#include "wsr/sim/scenario.hpp"
#include "wsr/sim/simulated_team.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::pose_provider {

enum class PoseSourceKind { kTrajectoryFile, kOdometryTopic, kStatic, kSimulated };
// "trajectory_file", "odometry_topic", "static", "simulated" (the section names).
const std::vector<std::pair<std::string, PoseSourceKind>>& PoseSourceChoices();
const char* ToString(PoseSourceKind kind);

// trajectory_file: a recorded trajectory replayed at its recorded pace.
struct TrajectoryFileConfig {
  std::string path;
  trajectory::TrajectoryFormat format = trajectory::TrajectoryFormat::kMocap;
  double speed_factor = 1.0;      // 1 = recorded pace, 0 = as fast as possible
  double reference_time_s = 0.0;  // recorded time due at the start instant; 0 = the first pose's
  int64_t start_at_unix_ms = 0;   // wall-clock start instant; 0 = when the source starts
};

// odometry_topic: a nav_msgs/Odometry topic (a ROS 2 robot's odometry).
struct OdometryTopicConfig {
  std::string topic;  // DDS name, rt/<robot>/odom for ROS /<robot>/odom
};

// static: one fixed position, stamped with the wall clock.
struct StaticPoseConfig {
  Eigen::Vector3d position_m{0, 0, 0};
  double rate_hz = 5.0;
};

// simulated: the scenario stepped live (the same team csi-capture's simulated source runs).
struct SimulatedPoseConfig {
  std::string scenario_path;
  std::optional<sim::Scenario> scenario;  // loaded from scenario_path when the source is simulated
  std::string robot;                      // scenario robot name (default: robot.name)
  sim::PoseSensor sensor = sim::PoseSensor::kT265;
  double speed_factor = 1.0;     // simulated s per wall-clock s; 0 = as fast as possible
  int64_t start_at_unix_ms = 0;  // wall-clock instant of simulation time 0; 0 = when the source starts
  double truth_rate_hz = 5.0;    // robots without pose sensors: true position at this rate
};

struct PoseProviderConfig {
  PoseSourceKind source = PoseSourceKind::kTrajectoryFile;
  std::string frame_id = "odom";              // REP-105; an Odometry input keeps its own header.frame_id
  Eigen::Vector3d antenna_offset_m{0, 0, 0};  // simulated without one: the scenario's sensor offset
  TrajectoryFileConfig trajectory_file;
  OdometryTopicConfig odometry_topic;
  StaticPoseConfig static_pose;  // section `static:`
  SimulatedPoseConfig simulated;
  int wait_for_readers = 0;
  double wait_for_readers_timeout_s = 10.0;
  double status_period_s = 1.0;
};

// Reads and closes the section (and, for source: simulated, loads the scenario).
PoseProviderConfig LoadPoseProviderConfig(const config::Node& section, const config::RobotConfig& robot);

}  // namespace wsr::pose_provider
