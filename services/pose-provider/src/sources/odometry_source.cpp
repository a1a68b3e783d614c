#include "sources/odometry_source.hpp"

#include "wsr/dds/conversions.hpp"

namespace wsr::pose_provider {

OdometrySource::OdometrySource(const OdometryTopicConfig& config, const Eigen::Vector3d& antenna_offset_m,
                               dds::Participant& participant, std::shared_ptr<spdlog::logger> logger)
    : config_(config), antenna_offset_m_(antenna_offset_m), logger_(std::move(logger)) {
  reader_ = participant.CreateReader<nav_msgs::msg::Odometry, nav_msgs::msg::OdometryPubSubType>(
      config_.topic, dds::TopicKind::kOdometry, 1000, &notifier_);
}

std::vector<std::pair<std::string, uint64_t>> OdometrySource::Counters() const {
  return {{"odometry_writers", static_cast<uint64_t>(reader_->MatchedWriters())}, {"frame_changed", frame_changed_}};
}

std::optional<trajectory::PoseSample> OdometrySource::Next(std::chrono::milliseconds timeout) {
  if (ready_.empty()) {
    notifier_.Wait(timeout);
    for (auto& [msg, rx_ns] : reader_->queue().TakeAll()) {
      (void)rx_ns;
      ++stats_.received;
      std::string error;
      const auto pose = dds::FromOdometryMsg(msg, &error);
      if (!pose) {
        if (stats_.dropped++ < 20) logger_->warn("dropped odometry sample: {}", error);
        continue;
      }
      if (!frame_id_) frame_id_ = msg.header().frame_id();
      if (msg.header().frame_id() != *frame_id_) {
        // One stream, one frame: a sample in another frame cannot join this trajectory.
        if (frame_changed_++ < 20) {
          logger_->warn("dropped odometry sample in frame '{}': the stream is in '{}'", msg.header().frame_id(),
                        *frame_id_);
        }
        ++stats_.dropped;
        continue;
      }
      if (!first_) first_ = *pose;
      // The offset is measured in the first pose's frame: rotate it by the heading change since then.
      ready_.push_back(trajectory::ApplyAntennaOffset({*first_, *pose}, antenna_offset_m_).back());
    }
  }
  if (ready_.empty()) return std::nullopt;
  const trajectory::PoseSample p = ready_.front();
  ready_.pop_front();
  return p;
}

}  // namespace wsr::pose_provider
