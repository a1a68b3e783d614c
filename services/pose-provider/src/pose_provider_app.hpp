#pragma once
// pose-provider: publishes this robot's antenna pose (geometry_msgs/PoseStamped on rt/wsr/<robot>/pose)
// from a trajectory file at recorded pace, from a nav_msgs/Odometry-shaped DDS topic, a static
// position, or the simulator live (the same team csi-capture's simulated source runs, so poses and CSI
// agree). The antenna offset is applied here (wsr::ApplyAntennaOffset), so consumers get antenna
// positions.

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wsr/dds/participant.hpp"
#include "wsr/dds/status.hpp"
#include "wsr/service/service_main.hpp"
#include "wsr/sim/simulated_team.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::pose {

enum class PoseSourceKind { kTrajectoryFile, kOdometryTopic, kStatic, kSimulated };

struct PoseProviderConfig {
  PoseSourceKind source = PoseSourceKind::kTrajectoryFile;
  std::string frame_id = "world";
  Eigen::Vector3d antenna_offset_m{0, 0, 0};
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
  std::string sim_robot;  // scenario robot name; "" = robot.name
  sim::PoseSensor sim_sensor = sim::PoseSensor::kT265;
  bool antenna_offset_given = false;  // else the scenario's offset for that sensor
  double sim_truth_rate_hz = 5.0;     // robots without pose sensors: true position at this rate
  // common
  int wait_for_readers = 0;
  double wait_for_readers_timeout_s = 10.0;
  double status_period_s = 1.0;
};
PoseProviderConfig LoadPoseProviderConfig(const service::ConfigNode& section);

class PoseProviderApp : public service::ServiceApp {
 public:
  explicit PoseProviderApp(const service::ServiceContext& context);
  int Run() override;
  void Stop() override {
    stop_ = true;
    notifier_.Notify();
  }

 private:
  void RunTrajectory();
  void RunOdometry();
  void RunStatic();
  void RunSimulated();
  void Heartbeat(dds::ServiceState state, const std::string& detail);
  bool Publish(const PoseSample& pose);

  service::ServiceContext context_;
  PoseProviderConfig config_;
  std::vector<PoseSample> trajectory_;
  std::optional<sim::SimulatedTeam> team_;
  dds::Notifier notifier_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::StatusReporter> status_;
  std::unique_ptr<dds::Writer<geometry_msgs::msg::PoseStamped>> writer_;
  std::unique_ptr<dds::Reader<nav_msgs::msg::Odometry>> odometry_;
  std::atomic<bool> stop_{false};
  std::optional<PoseSample> first_odometry_;  // the frame in which the antenna offset is measured
};

}  // namespace wsr::pose
