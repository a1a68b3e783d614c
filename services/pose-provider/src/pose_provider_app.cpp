#include "pose_provider_app.hpp"

#include <chrono>
#include <thread>

#include "wsr/dds/conversions.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::pose {

using pose_provider::PoseSourceKind;

PoseProviderApp::PoseProviderApp(const service::ServiceContext& context)
    : context_(context),
      config_(pose_provider::LoadPoseProviderConfig(context.root.Child("pose_provider"), context.robot)) {
  if (config_.source == PoseSourceKind::kTrajectoryFile) {
    trajectory_ = ApplyAntennaOffset(ReadTrajectoryFile(config_.trajectory_path, config_.trajectory_format),
                                     config_.antenna_offset_m);
    if (trajectory_.empty()) throw std::runtime_error(config_.trajectory_path + ": no poses");
    if (config_.reference_time_s <= 0.0) config_.reference_time_s = trajectory_.front().t_s;
  }
  if (config_.source == PoseSourceKind::kSimulated) team_.emplace(*config_.scenario);
  participant_ = std::make_unique<dds::Participant>(context.ParticipantOptions());
  status_ = std::make_unique<dds::StatusReporter>(*participant_, context.robot.name, context.service);
  writer_ = participant_->CreateWriter<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(
      dds::PoseTopic(context.robot.name), dds::TopicKind::kPose);
  if (config_.source == PoseSourceKind::kOdometryTopic) {
    odometry_ = participant_->CreateReader<nav_msgs::msg::Odometry, nav_msgs::msg::OdometryPubSubType>(
        config_.odometry_topic, dds::TopicKind::kOdometry, 1000, &notifier_);
  }
}

void PoseProviderApp::Heartbeat(dds::ServiceState state, const std::string& detail) {
  status_->Tick(state, detail, std::chrono::milliseconds(static_cast<int>(config_.status_period_s * 1000)));
  context_.notifier->Tick();
}

bool PoseProviderApp::Publish(const PoseSample& pose) {
  if (writer_->Write(dds::ToPoseMsg(pose, config_.frame_id))) {
    ++status_->counters().published;
    return true;
  }
  ++status_->counters().errors;
  return false;
}

int PoseProviderApp::Run() {
  status_->PublishNow(dds::ServiceState::kStarting, "starting");
  if (config_.wait_for_readers > 0) {
    writer_->WaitForReaders(config_.wait_for_readers,
                            std::chrono::milliseconds(static_cast<int>(config_.wait_for_readers_timeout_s * 1000)),
                            [&] {
                              Heartbeat(dds::ServiceState::kStarting, "waiting for readers");
                              return !stop_.load();
                            });
  }
  context_.notifier->Ready("publishing " + dds::PoseTopic(context_.robot.name));
  switch (config_.source) {
    case PoseSourceKind::kTrajectoryFile:
      RunTrajectory();
      break;
    case PoseSourceKind::kOdometryTopic:
      RunOdometry();
      break;
    case PoseSourceKind::kStatic:
      RunStatic();
      break;
    case PoseSourceKind::kSimulated:
      RunSimulated();
      break;
  }
  status_->PublishNow(dds::ServiceState::kStopping, "shutting down");
  return 0;
}

void PoseProviderApp::RunTrajectory() {
  using Clock = std::chrono::system_clock;
  const auto start = config_.start_at_unix_ms > 0
                         ? Clock::time_point(std::chrono::milliseconds(config_.start_at_unix_ms))
                         : Clock::now();
  const std::string detail = "replay " + config_.trajectory_path;
  std::size_t next = 0;
  while (!stop_ && next < trajectory_.size()) {
    const PoseSample& p = trajectory_[next];
    const double offset_s = config_.speed_factor > 0 ? (p.t_s - config_.reference_time_s) / config_.speed_factor : 0.0;
    const auto due =
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(0.0, offset_s)));
    const auto now = Clock::now();
    if (due > now + std::chrono::milliseconds(50)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    } else {
      if (due > now) std::this_thread::sleep_until(due);
      ++status_->counters().received;
      Publish(p);
      ++next;
    }
    Heartbeat(dds::ServiceState::kRunning, detail);
  }
  if (stop_) return;
  context_.logger->info("trajectory finished: {} poses published", status_->counters().published.load());
  status_->PublishNow(dds::ServiceState::kFinished, detail);
  while (!stop_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    Heartbeat(dds::ServiceState::kFinished, detail);
  }
}

void PoseProviderApp::RunOdometry() {
  const std::string detail = "from " + config_.odometry_topic;
  uint64_t logged = 0;
  while (!stop_) {
    notifier_.Wait(std::chrono::milliseconds(100));
    for (auto& [msg, rx_ns] : odometry_->queue().TakeAll()) {
      (void)rx_ns;
      ++status_->counters().received;
      std::string error;
      auto pose = dds::FromOdometryMsg(msg, &error);
      if (!pose) {
        ++status_->counters().dropped;
        if (logged++ < 20) context_.logger->warn("dropped odometry sample: {}", error);
        continue;
      }
      if (!first_odometry_) first_odometry_ = *pose;
      // The offset is measured in the first pose's frame: rotate it by the heading change since then.
      const auto with_offset = ApplyAntennaOffset({*first_odometry_, *pose}, config_.antenna_offset_m);
      Publish(with_offset.back());
    }
    status_->SetCounter("odometry_writers", static_cast<uint64_t>(odometry_->MatchedWriters()));
    Heartbeat(dds::ServiceState::kRunning, detail);
  }
}

void PoseProviderApp::RunStatic() {
  const auto period = std::chrono::duration<double>(1.0 / config_.static_rate_hz);
  auto next = std::chrono::steady_clock::now();
  while (!stop_) {
    if (std::chrono::steady_clock::now() >= next) {
      PoseSample p;
      p.t_s = static_cast<double>(WallClockNs()) * 1e-9;
      p.position_m = config_.static_position_m;
      Publish(p);
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    Heartbeat(dds::ServiceState::kRunning, "static position");
  }
}

}  // namespace wsr::pose

namespace wsr::pose {

// Steps the scenario against the wall clock. The requester publishes its chosen sensor's samples as
// that sensor logs them (its noise, drift and clock); other robots publish their true position on
// their own host clock at truth_rate_hz, as a localization system of their own would.
void PoseProviderApp::RunSimulated() {
  using Clock = std::chrono::system_clock;
  sim::SimulatedTeam& team = *team_;
  std::size_t self = 0;
  for (std::size_t i = 0; i < team.scenario().robots.size(); ++i) {
    if (team.scenario().robots[i].name == config_.sim_robot) self = i;
  }
  const bool requester = self == team.requester();
  const auto start = config_.start_at_unix_ms > 0
                         ? Clock::time_point(std::chrono::milliseconds(config_.start_at_unix_ms))
                         : Clock::now();
  const std::string detail = "simulated " + team.scenario().name + " as " + config_.sim_robot +
                             (requester ? std::string(" (") + sim::ToString(config_.sim_sensor) + ")" : " (truth)");
  const double truth_period_s = 1.0 / config_.sim_truth_rate_hz;
  double next_truth_s = 0.0;
  std::optional<PoseSample> first;
  double done_s = 0.0;  // simulation time published up to
  while (!stop_ && done_s < team.EndTimeS()) {
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (elapsed_s < 0.0 && config_.speed_factor > 0.0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(std::min(50, static_cast<int>(-elapsed_s * 1000) + 1)));
      Heartbeat(dds::ServiceState::kStarting, detail);
      continue;
    }
    const double sim_now_s =
        config_.speed_factor > 0.0 ? std::min(team.EndTimeS(), elapsed_s * config_.speed_factor) : team.EndTimeS();
    // Small steps, so that flat-out runs interleave with heartbeats and stop requests.
    const double step_to_s = std::min(sim_now_s, done_s + 0.05);
    if (requester) {
      // The pose sensors' noise and drift come from the team's random streams: step it.
      const sim::StepOutput out = team.Step(step_to_s);
      for (const sim::PoseOutput& p : out.poses) {
        if (p.sensor != config_.sim_sensor) continue;
        ++status_->counters().received;
        if (!first) first = p.sample;
        Publish(ApplyAntennaOffset({*first, p.sample}, config_.antenna_offset_m).back());
      }
    } else {
      // The truth is geometry alone: no need to step the team (and synthesize everyone's CSI).
      while (next_truth_s <= step_to_s) {
        PoseSample p;
        p.t_s = team.HostTimeS(self, next_truth_s);
        p.position_m = team.TrueState(self, next_truth_s).position_m;
        ++status_->counters().received;
        Publish(p);
        next_truth_s += truth_period_s;
      }
    }
    done_s = step_to_s;
    if (done_s >= sim_now_s) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    Heartbeat(dds::ServiceState::kRunning, detail);
  }
  if (stop_) return;
  context_.logger->info("simulation finished: {} poses published", status_->counters().published.load());
  status_->PublishNow(dds::ServiceState::kFinished, detail);
  while (!stop_) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    Heartbeat(dds::ServiceState::kFinished, detail);
  }
}

}  // namespace wsr::pose
