#pragma once
// A nav_msgs/Odometry topic (what a ROS 2 robot already publishes) as a pose source: each valid
// sample becomes an antenna pose, the offset rotated by the heading change since the first sample.

#include <deque>
#include <memory>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>
#include <Eigen/Core>

#include "sources/pose_source.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr_idl/wsr_interfacesPubSubTypes.h"

namespace wsr::pose_provider {

class OdometrySource : public PoseSource {
 public:
  // Subscribes on 'participant'; malformed samples are logged (the first 20) on 'logger' and counted.
  OdometrySource(const OdometryTopicConfig& config, const Eigen::Vector3d& antenna_offset_m,
                 dds::Participant& participant, std::shared_ptr<spdlog::logger> logger);

  PoseSourceKind kind() const override { return PoseSourceKind::kOdometryTopic; }
  std::optional<trajectory::PoseSample> Next(std::chrono::milliseconds timeout) override;
  PoseSourceStats stats() const override { return stats_; }
  std::vector<std::pair<std::string, uint64_t>> Counters() const override;
  std::string Describe() const override { return "from " + config_.topic; }
  std::string FrameId() const override { return frame_id_.value_or(std::string()); }

 private:
  OdometryTopicConfig config_;
  Eigen::Vector3d antenna_offset_m_;
  std::shared_ptr<spdlog::logger> logger_;
  dds::Notifier notifier_;
  std::unique_ptr<dds::Reader<nav_msgs::msg::Odometry>> reader_;
  std::deque<trajectory::PoseSample> ready_;
  std::optional<trajectory::PoseSample> first_;  // the frame in which the antenna offset is measured
  std::optional<std::string> frame_id_;          // the first sample's header.frame_id: the stream's frame
  uint64_t frame_changed_ = 0;
  PoseSourceStats stats_;
};

}  // namespace wsr::pose_provider
