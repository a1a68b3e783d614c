#include "localizer_app.hpp"

#include <algorithm>

#include "wsr/core/angles.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::localizer {

namespace {
constexpr std::size_t kMaxDrawnPeaks = 8;
}  // namespace

LocalizerApp::LocalizerApp(const service::ServiceContext& context)
    : context_(context), config_(LoadLocalizerConfig(context.root.Child("localizer"), context.robot)) {
  participant_ = std::make_unique<dds::Participant>(context.ParticipantOptions());
  status_ = std::make_unique<dds::StatusReporter>(*participant_, context.robot.name, context.service);
  localization_ = participant_->CreateWriter<wsr_msgs::msg::Localization, wsr_msgs::msg::LocalizationPubSubType>(
      dds::LocalizationTopic(context.robot.name), dds::TopicKind::kLocalization);
  pose_estimate_ = participant_->CreateWriter<geometry_msgs::msg::PoseWithCovarianceStamped,
                                              geometry_msgs::msg::PoseWithCovarianceStampedPubSubType>(
      dds::PoseEstimateTopic(context.robot.name), dds::TopicKind::kPoseEstimate);
  markers_ =
      participant_->CreateWriter<visualization_msgs::msg::MarkerArray, visualization_msgs::msg::MarkerArrayPubSubType>(
          dds::MarkersTopic(context.robot.name), dds::TopicKind::kMarkers);
  bearings_ = participant_->CreateReader<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      dds::BearingTopic(context.robot.name), dds::TopicKind::kBearing, 1024, &notifier_);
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

void LocalizerApp::HandleBearing(const wsr_msgs::msg::Bearing& msg) {
  std::string invalid;
  const std::optional<localization::LinkBearing> b = dds::FromBearingMsg(msg, &invalid);
  if (!b) {
    // Unreadable: whose it is cannot be trusted either, so every malformed sample is counted.
    ++status_->counters().received;
    ++status_->counters().dropped;
    if (logged_++ < 20) context_.logger->warn("malformed bearing dropped: {}", invalid);
    return;
  }
  ++status_->counters().received;
  if (b->robot != context_.robot.name) {
    // On this robot's own topic, a bearing naming another robot is a forgery or a misconfigured writer.
    ++status_->counters().rejected;
    if (logged_++ < 20)
      context_.logger->warn("bearing for robot '{}' on {}'s topic rejected", b->robot, context_.robot.name);
    return;
  }
  if (!context_.robot.FindNeighbour(b->neighbour)) {
    ++status_->counters().rejected;
    return;
  }
  const bool usable = b->ok && b->accepted && b->profile_variance < config_.variance_threshold;
  last_heard_[b->window_id] = ++heard_seq_;
  window_start_s_[b->window_id] = b->window_start_s;
  if (b->ok) {
    dds::MarkerBearing& d = drawn_[b->window_id][b->neighbour];
    d.neighbour = b->neighbour;
    d.frame_id = msg.header().frame_id();
    d.origin_m = b->origin_position_m;
    d.azimuth_rad = msg.azimuth_rad();
    d.elevation_rad = msg.elevation_rad();
    d.profile_variance = b->profile_variance;
    d.accepted = usable;
    d.peak_azimuth_rad.clear();
    d.peak_magnitude.clear();
    // Peak 0 is the bearing itself; a few more are what a person can tell apart on screen.
    for (std::size_t k = 1; k < msg.top_peaks().size() && k <= kMaxDrawnPeaks; ++k) {
      d.peak_azimuth_rad.push_back(msg.top_peaks()[k].azimuth_rad());
      d.peak_magnitude.push_back(msg.top_peaks()[k].magnitude());
    }
  }
  if (!usable) {
    ++status_->counters().rejected;  // failed or an outlier by the variance threshold
    Prune();
    if (b->ok) Draw(b->window_id, nullptr);
    return;
  }
  auto& window = windows_[b->window_id];
  Ray ray{b->azimuth_deg + config_.azimuth_offset_deg, b->profile_variance,
          (b->origin_position_m - b->start_position_m).head<2>()};
  if (std::isfinite(b->range_m)) {
    // The rays are 2D: the range's horizontal part (the near-field elevation is physical).
    const double horizontal = std::cos(DegToRad(b->elevation_deg));
    ray.range_m = b->range_m * horizontal;
    ray.range_sigma_m = b->range_sigma_m * horizontal;
  }
  window[b->neighbour] = ray;
  Prune();
  Solve(b->window_id);
}

void LocalizerApp::Prune() {
  // Bounded by window count whatever the senders do: the window heard from longest ago goes first (the
  // one a bearing just arrived for stays). Evicting by smallest id let forged ids near 2^32 push out the
  // real window while it was being filled.
  const auto keep = static_cast<std::size_t>(config_.windows_kept);
  while (last_heard_.size() > keep) {
    const auto oldest = std::min_element(last_heard_.begin(), last_heard_.end(),
                                         [](const auto& a, const auto& b) { return a.second < b.second; });
    windows_.erase(oldest->first);
    drawn_.erase(oldest->first);
    window_start_s_.erase(oldest->first);
    last_heard_.erase(oldest);
  }
}

void LocalizerApp::Draw(uint32_t window_id, const localization::LocalizationResult* fix) {
  dds::MarkerScene scene;
  scene.robot = context_.robot.name;
  scene.stamp_s = window_start_s_[window_id];
  for (const auto& [nb, d] : drawn_[window_id]) scene.bearings.push_back(d);
  if (fix && fix->ok) {
    scene.localized = true;
    scene.map_frame_id = config_.frame_id;
    scene.position_m = fix->position_m;
    scene.covariance_m2 = fix->covariance_m2;
  }
  if (markers_->Write(dds::ToMarkerArrayMsg(scene))) ++status_->counters().published;
}

void LocalizerApp::Solve(uint32_t window_id) {
  std::vector<localization::BearingRay> rays;
  std::vector<std::string> used;
  // The rays are solved for the window's start pose: that is the estimate's instant.
  const dds::LocalizationContext where{context_.robot.name, window_id, config_.frame_id, window_start_s_[window_id]};
  for (const auto& [nb, ray] : windows_[window_id]) {
    const auto pos = positions_m_.find(nb);
    if (pos == positions_m_.end()) continue;  // position not known (yet)
    // The bearing was measured from its origin (the aperture centroid by default); the solution is the
    // window's start pose. A resolved range constrains the position along the ray too.
    localization::BearingRay r{pos->second.head<2>(), DegToRad(ray.azimuth_deg), localization::RayWeight(ray.variance),
                               ray.origin_offset_m};
    r.range_m = ray.range_m;
    r.range_sigma_m = ray.range_sigma_m;
    rays.push_back(r);
    used.push_back(nb);
  }
  if (static_cast<int>(rays.size()) < config_.options.min_rays) {
    wsr_msgs::msg::Localization m;
    localization::LocalizationResult r;
    r.status = std::to_string(rays.size()) + " usable bearing(s) in window " + std::to_string(window_id) + ", " +
               std::to_string(config_.options.min_rays) + " needed";
    m = dds::ToLocalizationMsg(where, r, used);
    if (localization_->Write(m)) ++status_->counters().published;
    Draw(window_id, nullptr);
    return;
  }
  const localization::LocalizationResult r = localization::IntersectRays(rays, config_.options);
  if (localization_->Write(dds::ToLocalizationMsg(where, r, used))) {
    ++status_->counters().published;
  }
  if (r.ok) {
    ++solved_;
    if (pose_estimate_->Write(dds::ToPoseEstimateMsg(where, r))) ++status_->counters().published;
    context_.logger->info("window {}: position ({:.3f}, {:.3f}) m from {} rays, rms {:.3f} m", window_id,
                          r.position_m.x(), r.position_m.y(), r.rays_used, r.rms_residual_m);
  } else {
    ++failed_;
    context_.logger->info("window {}: no position: {}", window_id, r.status);
  }
  Draw(window_id, &r);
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
