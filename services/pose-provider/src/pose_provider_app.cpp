#include "pose_provider_app.hpp"

#include <chrono>
#include <thread>

#include "sources/pose_source_factory.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::pose_provider {

namespace {
// The longest a source blocks: heartbeats, watchdog pings and Stop() are served at least this often.
constexpr std::chrono::milliseconds kPoll{50};
}  // namespace

PoseProviderApp::PoseProviderApp(const service::ServiceContext& context)
    : context_(context), config_(LoadPoseProviderConfig(context.root.Child("pose_provider"), context.robot)) {
  participant_ = std::make_unique<dds::Participant>(context.ParticipantOptions());
  status_ = std::make_unique<dds::StatusReporter>(*participant_, context.robot.name, context.service);
  writer_ = participant_->CreateWriter<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(
      dds::PoseTopic(context.robot.name), dds::TopicKind::kPose);
  source_ = MakePoseSource(config_, *participant_, context.logger);
  context.logger->info("source: {}", source_->Describe());
}

void PoseProviderApp::Heartbeat(dds::ServiceState state, const std::string& detail) {
  const PoseSourceStats stats = source_->stats();
  status_->counters().received = stats.received;
  status_->counters().dropped = stats.dropped;
  for (const auto& [name, value] : source_->Counters()) status_->SetCounter(name, value);
  status_->Tick(state, detail, std::chrono::milliseconds(static_cast<int>(config_.status_period_s * 1000)));
  context_.notifier->Tick();
}

bool PoseProviderApp::Publish(const trajectory::PoseSample& pose) {
  const std::string source_frame = source_->FrameId();
  if (writer_->Write(dds::ToPoseMsg(pose, source_frame.empty() ? config_.frame_id : source_frame))) {
    ++status_->counters().published;
    return true;
  }
  ++status_->counters().errors;
  return false;
}

int PoseProviderApp::Run() {
  status_->PublishNow(dds::ServiceState::kStarting, "starting");
  if (config_.wait_for_readers > 0) {
    const bool ok = writer_->WaitForReaders(
        config_.wait_for_readers,
        std::chrono::milliseconds(static_cast<int>(config_.wait_for_readers_timeout_s * 1000)), [&] {
          Heartbeat(dds::ServiceState::kStarting, "waiting for readers");
          return !stop_.load();
        });
    context_.logger->info("{} of {} readers matched{}", writer_->MatchedReaders(), config_.wait_for_readers,
                          ok ? "" : " (timeout: starting anyway)");
  }
  context_.notifier->Ready("publishing " + dds::PoseTopic(context_.robot.name));
  const std::string detail = source_->Describe();
  while (!stop_ && !source_->AtEnd()) {
    if (const std::optional<trajectory::PoseSample> pose = source_->Next(kPoll)) Publish(*pose);
    Heartbeat(source_->Waiting() ? dds::ServiceState::kStarting : dds::ServiceState::kRunning, detail);
  }
  if (!stop_) {
    // A finite source is done: say so with the final count (the pairing-service closes the window on
    // it), and stay up until stopped.
    context_.logger->info("{} finished: {} poses published", detail, status_->counters().published.load());
    status_->PublishNow(dds::ServiceState::kFinished, detail);
    while (!stop_) {
      std::this_thread::sleep_for(kPoll);
      Heartbeat(dds::ServiceState::kFinished, detail);
    }
  }
  status_->PublishNow(dds::ServiceState::kStopping, "shutting down");
  return 0;
}

}  // namespace wsr::pose_provider
