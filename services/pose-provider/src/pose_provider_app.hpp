#pragma once
// pose-provider: publishes this robot's antenna pose (geometry_msgs/PoseStamped on rt/wsr/<robot>/pose)
// from the PoseSource its config chose (sources/: a trajectory file at recorded pace, a
// nav_msgs/Odometry topic, a static position, or the simulator live — the same team csi-capture's
// simulated source runs, so poses and CSI agree). Sources apply the antenna offset, so consumers get
// antenna positions.

#include <atomic>
#include <memory>
#include <string>

#include "pose_provider_config.hpp"
#include "sources/pose_source.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/status.hpp"
#include "wsr/service/service_main.hpp"

namespace wsr::pose_provider {

class PoseProviderApp : public service::ServiceApp {
 public:
  explicit PoseProviderApp(const service::ServiceContext& context);
  int Run() override;
  void Stop() override { stop_ = true; }

 private:
  void Heartbeat(dds::ServiceState state, const std::string& detail);
  bool Publish(const trajectory::PoseSample& pose);

  service::ServiceContext context_;
  PoseProviderConfig config_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::StatusReporter> status_;
  std::unique_ptr<dds::Writer<geometry_msgs::msg::PoseStamped>> writer_;
  std::unique_ptr<PoseSource> source_;  // after the participant: the odometry source reads through it
  std::atomic<bool> stop_{false};
};

}  // namespace wsr::pose_provider
