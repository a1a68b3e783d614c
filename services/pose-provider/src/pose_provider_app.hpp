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

#include "pose_provider_config.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/status.hpp"
#include "wsr/service/service_main.hpp"
#include "wsr/sim/simulated_team.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::pose {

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
  pose_provider::PoseProviderConfig config_;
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
