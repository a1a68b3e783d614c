#include "localizer_app.hpp"

#include "wsr/core/angles.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::localizer {

LocalizerApp::LocalizerApp(const service::ServiceContext& context)
    : context_(context), config_(LoadLocalizerConfig(context.root.Child("localizer"), context.robot)) {
  participant_ = std::make_unique<dds::Participant>(context.ParticipantOptions());
  status_ = std::make_unique<dds::StatusReporter>(*participant_, context.robot.name, context.service);
  localization_ = participant_->CreateWriter<wsr::msg::Localization, wsr::msg::LocalizationPubSubType>(
      dds::kLocalizationTopic, dds::TopicKind::kLocalization);
  pose_estimate_ = participant_->CreateWriter<geometry_msgs::msg::PoseWithCovarianceStamped,
                                              geometry_msgs::msg::PoseWithCovarianceStampedPubSubType>(
      dds::PoseEstimateTopic(context.robot.name), dds::TopicKind::kPoseEstimate);
  bearings_ = participant_->CreateReader<wsr::msg::Bearing, wsr::msg::BearingPubSubType>(
      dds::kBearingTopic, dds::TopicKind::kBearing, 1024, &notifier_);
  status_->Watch(*bearings_);
  for (const auto& nb : context.robot.neighbours) {
    if (config_.positions_from_pose_topics) {
      neighbour_poses_[nb.name] =
          participant_->CreateReader<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(
              dds::PoseTopic(nb.name), dds::TopicKind::kPose, 16, &notifier_);
      status_->Watch(*neighbour_poses_[nb.name]);
    } else if (nb.position_m) {
      positions_m_[nb.name] = *nb.position_m;
    }
  }
}

void LocalizerApp::HandleBearing(const wsr::msg::Bearing& msg) {
  std::string invalid;
  const std::optional<localization::LinkBearing> b = dds::FromBearingMsg(msg, &invalid);
  if (!b) {
    // Unreadable: whose it is cannot be trusted either, so every malformed sample is counted.
    ++status_->counters().received;
    ++status_->counters().dropped;
    if (logged_++ < 20) context_.logger->warn("malformed bearing dropped: {}", invalid);
    return;
  }
  if (b->robot != context_.robot.name) return;  // another robot's bearing
  ++status_->counters().received;
  if (!context_.robot.FindNeighbour(b->neighbour)) {
    ++status_->counters().rejected;
    return;
  }
  if (!b->ok || !b->accepted || b->profile_variance >= config_.variance_threshold) {
    ++status_->counters().rejected;  // failed or an outlier by the variance threshold
    return;
  }
  auto& window = windows_[b->window_id];
  window[b->neighbour] =
      Ray{b->azimuth_deg + config_.azimuth_offset_deg, b->profile_variance, b->aperture_centroid_m.head<2>()};
  while (windows_.size() > static_cast<std::size_t>(config_.windows_kept)) windows_.erase(windows_.begin());
  Solve(b->window_id);
}

void LocalizerApp::Solve(uint32_t window_id) {
  std::vector<localization::BearingRay> rays;
  std::vector<std::string> used;
  for (const auto& [nb, ray] : windows_[window_id]) {
    const auto pos = positions_m_.find(nb);
    if (pos == positions_m_.end()) continue;  // position not known (yet)
    // The bearing was measured from the aperture centroid; the solution is the window's start pose.
    rays.push_back(
        {pos->second.head<2>(), DegToRad(ray.azimuth_deg), localization::RayWeight(ray.variance), ray.centroid_m});
    used.push_back(nb);
  }
  if (static_cast<int>(rays.size()) < config_.options.min_rays) {
    wsr::msg::Localization m;
    localization::LocalizationResult r;
    r.status = std::to_string(rays.size()) + " usable bearing(s) in window " + std::to_string(window_id) + ", " +
               std::to_string(config_.options.min_rays) + " needed";
    m = dds::ToLocalizationMsg(context_.robot.name, window_id, r, used);
    if (localization_->Write(m)) ++status_->counters().published;
    return;
  }
  const localization::LocalizationResult r = localization::IntersectRays(rays, config_.options);
  if (localization_->Write(dds::ToLocalizationMsg(context_.robot.name, window_id, r, used))) {
    ++status_->counters().published;
  }
  if (r.ok) {
    ++solved_;
    if (pose_estimate_->Write(dds::ToPoseEstimateMsg(r, config_.frame_id))) ++status_->counters().published;
    context_.logger->info("window {}: position ({:.3f}, {:.3f}) m from {} rays, rms {:.3f} m", window_id,
                          r.position_m.x(), r.position_m.y(), r.rays_used, r.rms_residual_m);
  } else {
    ++failed_;
    context_.logger->info("window {}: no position: {}", window_id, r.status);
  }
}

int LocalizerApp::Run() {
  const auto period = std::chrono::milliseconds(static_cast<int>(config_.status_period_s * 1000));
  status_->PublishNow(dds::ServiceState::kRunning, "ready");
  context_.notifier->Ready("localizing " + context_.robot.name);
  while (!stop_) {
    notifier_.Wait(std::chrono::milliseconds(50));
    for (auto& [name, reader] : neighbour_poses_) {
      for (auto& [msg, rx_ns] : reader->queue().TakeAll()) {
        (void)rx_ns;
        std::string error;
        const auto pose = dds::FromPoseMsg(msg, &error);
        if (pose) {
          positions_m_[name] = pose->position_m;
        } else {
          ++status_->counters().dropped;
        }
      }
    }
    for (auto& [msg, rx_ns] : bearings_->queue().TakeAll()) {
      (void)rx_ns;
      HandleBearing(msg);
    }
    status_->SetCounter("solved", solved_);
    status_->SetCounter("failed", failed_);
    status_->SetCounter("known_positions", positions_m_.size());
    status_->Tick(dds::ServiceState::kRunning, "ready", period);
    context_.notifier->Tick();
  }
  status_->PublishNow(dds::ServiceState::kStopping, "shutting down");
  return 0;
}

}  // namespace wsr::localizer
