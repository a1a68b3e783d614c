#include "csi_capture_app.hpp"

#include "source_factory.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::capture {

CsiCaptureConfig LoadCsiCaptureConfig(const service::ConfigNode& s) {
  CsiCaptureConfig c;
  c.wait_for_readers = s.Int("wait_for_readers", 0, 0, 1000);
  c.wait_for_readers_timeout_s = s.Double("wait_for_readers_timeout_s", 10.0, 0.0, 3600.0);
  c.exit_at_end = s.Bool("exit_at_end", false);
  c.status_period_s = s.Double("status_period_s", 1.0, 0.05, 60.0);
  return c;
}

CsiCaptureApp::CsiCaptureApp(const service::ServiceContext& context) : context_(context) {
  const service::ConfigNode section = context.root.Child("csi_capture");
  config_ = LoadCsiCaptureConfig(section);
  source_ = MakeCsiSource(section, context.robot, &kind_);
  participant_ = std::make_unique<dds::Participant>(context.ParticipantOptions());
  status_ = std::make_unique<dds::StatusReporter>(*participant_, context.robot.name, context.service);
  writer_ = participant_->CreateWriter<wsr::msg::CsiFrame, wsr::msg::CsiFramePubSubType>(
      dds::CsiTopic(context.robot.name), dds::TopicKind::kCsi);
  context_.logger->info("source: {}; publishing on {}", source_->Describe(), dds::CsiTopic(context.robot.name));
}

void CsiCaptureApp::Publish(ConnectorMessage&& message) {
  auto& counters = status_->counters();
  ++counters.received;
  if (message.code != kBfeeCode) {
    ++non_csi_;  // 0xC1 etc.: the netlink connector delivers them too; not CSI
    return;
  }
  std::string error;
  auto frame = dds::ToCsiFrameMsg(message, context_.robot.name, frame_seq_, kind_, &error);
  if (!frame) {
    ++counters.dropped;
    if (logged_drops_++ < 20) context_.logger->warn("dropped record {}: {}", counters.received.load(), error);
    return;
  }
  if (writer_->Write(*frame)) {
    ++frame_seq_;
    ++counters.published;
  } else {
    ++counters.errors;
  }
}

int CsiCaptureApp::Run() {
  const auto period = std::chrono::milliseconds(static_cast<int>(config_.status_period_s * 1000));
  status_->PublishNow(dds::ServiceState::kStarting, source_->Describe());
  if (config_.wait_for_readers > 0) {
    const bool ok = writer_->WaitForReaders(
        config_.wait_for_readers, std::chrono::milliseconds(static_cast<int>(config_.wait_for_readers_timeout_s * 1000)),
        [&] {
          status_->Tick(dds::ServiceState::kStarting, "waiting for readers", period);
          context_.notifier->Tick();
          return !stop_.load();
        });
    if (stop_) return 0;
    context_.logger->info("{} of {} readers matched{}", writer_->MatchedReaders(), config_.wait_for_readers,
                          ok ? "" : " (timeout: starting anyway)");
  }
  context_.notifier->Ready(source_->Describe());
  bool finished = false;
  while (!stop_) {
    if (!finished) {
      auto message = source_->Next(std::chrono::milliseconds(50));
      if (message) Publish(std::move(*message));
      if (source_->AtEnd()) {
        // FINISHED carries the 'published' count: a reader closes its window once it has that many
        // frames, so no acknowledgement round trip is needed here (it would add a heartbeat period).
        finished = true;
        context_.logger->info("source finished: {} frames published, {} dropped, {} non-CSI",
                              status_->counters().published.load(), status_->counters().dropped.load(), non_csi_);
        status_->SetCounter("non_csi_messages", non_csi_);
        status_->PublishNow(dds::ServiceState::kFinished, source_->Describe());
        if (config_.exit_at_end) break;
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    const SourceStats st = source_->stats();
    status_->SetCounter("source_messages", st.messages);
    status_->SetCounter("source_overruns", st.overruns);
    status_->SetCounter("source_invalid", st.invalid);
    status_->SetCounter("source_bfee_gaps", st.bfee_gaps);
    status_->SetCounter("non_csi_messages", non_csi_);
    status_->SetCounter("matched_readers", static_cast<uint64_t>(writer_->MatchedReaders()));
    status_->Tick(finished ? dds::ServiceState::kFinished : dds::ServiceState::kRunning, source_->Describe(), period);
    context_.notifier->Tick();
  }
  status_->PublishNow(dds::ServiceState::kStopping, "shutting down");
  return 0;
}

}  // namespace wsr::capture
