#include "csi_capture_app.hpp"

#include <thread>

#include "wsr/core/clock.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::csi_capture {

using capture::ConnectorMessage;

namespace {

dds::SourceKind WireKind(CsiSourceKind kind) {
  switch (kind) {
    case CsiSourceKind::kDatReplay:
      return dds::SourceKind::kDatReplay;
    case CsiSourceKind::kNetlink:
      return dds::SourceKind::kNetlink;
    case CsiSourceKind::kSimulated:
      return dds::SourceKind::kSimulated;
    case CsiSourceKind::kLoopbackRadio:
      return dds::SourceKind::kLoopbackRadio;
  }
  return dds::SourceKind::kDatReplay;
}

}  // namespace

CsiCaptureApp::CsiCaptureApp(const service::ServiceContext& context)
    : context_(context), config_(LoadCsiCaptureConfig(context.root.Child("csi_capture"), context.robot)) {
  made_ = MakeCsiSource(config_.source);
  source_ = made_.source.get();
  kind_ = WireKind(made_.kind);
  participant_ = std::make_unique<dds::Participant>(context.ParticipantOptions());
  status_ = std::make_unique<dds::StatusReporter>(*participant_, context.robot.name, context.service);
  writer_ = participant_->CreateWriter<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      dds::CsiTopic(context.robot.name), dds::TopicKind::kCsi);
  for (const auto& nb : context.robot.neighbours) {
    links_[nb.mac] = {participant_->CreateWriter<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
                          dds::LinkCsiTopic(context.robot.name, nb.name), dds::TopicKind::kCsi),
                      0};
  }
  context_.logger->info("source: {}; publishing on {} and per neighbour on {}", source_->Describe(),
                        dds::CsiTopic(context.robot.name), dds::LinkCsiTopic(context.robot.name, "<neighbour>"));
  if (made_.radio && config_.RunsRadio()) SetupRadio();
}

void CsiCaptureApp::SetupRadio() {
  radio_ = std::make_unique<RadioSession>(config_.radio, *made_.radio);
  for (const RadioNote& note : radio_->notes()) {
    if (note.warning)
      context_.logger->warn("{}", note.text);
    else
      context_.logger->info("{}", note.text);
  }
  if (config_.radio.requester.enabled && config_.radio.requester.token) {
    token_.emplace(config_.radio.requester.token_config, MonotonicNs());
    token_writer_ = participant_->CreateWriter<wsr_msgs::msg::RequesterToken, wsr_msgs::msg::RequesterTokenPubSubType>(
        dds::kRequesterTokenTopic, dds::TopicKind::kRequesterToken);
    token_reader_ = participant_->CreateReader<wsr_msgs::msg::RequesterToken, wsr_msgs::msg::RequesterTokenPubSubType>(
        dds::kRequesterTokenTopic, dds::TopicKind::kRequesterToken, 1024, nullptr);
    status_->Watch(*token_reader_);
    radio_->SetTransmitAllowed(false);
    context_.logger->info("requester token on {} (channel {}): lease {} ms, turn {} s", dds::kRequesterTokenTopic,
                          config_.radio.channel, config_.radio.requester.token_config.lease_ns / 1'000'000,
                          1e-9 * static_cast<double>(config_.radio.requester.token_config.turn_ns));
  }
  context_.logger->info("radio: {}", radio_->Describe());
}

void CsiCaptureApp::WriteToken(const capture::TokenMessage& m) {
  if (token_writer_->Write(dds::ToTokenMsg(m, WallClockNs())))
    ++token_published_;
  else
    ++token_write_errors_;
}

void CsiCaptureApp::PumpToken(int64_t now) {
  for (auto& [msg, received_ns] : token_reader_->queue().TakeAll()) {
    (void)received_ns;
    std::string error;
    const auto m = dds::FromTokenMsg(msg, &error);
    if (!m) {
      if (token_dropped_++ < 20) context_.logger->warn("dropped requester token sample: {}", error);
      continue;
    }
    token_->OnMessage(*m, MonotonicNs());
  }
  token_->SetWants(radio_->RequesterActive(now));
  const auto out = token_->Poll(now);
  // Stop transmitting before a handover leaves: the new holder starts when it reads it.
  radio_->SetTransmitAllowed(token_->MayTransmit(now));
  if (out) WriteToken(*out);
}

void CsiCaptureApp::Publish(ConnectorMessage&& message) {
  auto& counters = status_->counters();
  ++counters.received;
  if (message.code != csi::kBfeeCode) {
    ++non_csi_;  // 0xC1 etc.: the netlink connector delivers them too; not CSI
    return;
  }
  std::string error;
  auto frame = dds::ToCsiFrameMsg(message, context_.robot.name, config_.frame_id, frame_seq_, kind_, &error);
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
  // The link's copy is what the neighbour pairs with: written whether or not the whole stream took it.
  const auto mac = csi::ParseMac(frame->peer_mac());
  const auto link = mac ? links_.find(*mac) : links_.end();
  if (link == links_.end()) {
    // Other transmitters on the channel (access points, foreign frames) or a robot missing from
    // robot.neighbours, which then cannot pair with this robot.
    ++unlisted_peer_frames_;
    if (mac && unlisted_peers_logged_.size() < 8 && unlisted_peers_logged_.insert(*mac).second) {
      context_.logger->info("frames of {}, which is not in robot.neighbours, go on {} only", frame->peer_mac(),
                            dds::CsiTopic(context_.robot.name));
    }
    return;
  }
  if (link->second.writer->Write(*frame))
    ++link->second.published;
  else
    ++counters.errors;
}

int CsiCaptureApp::MatchedReaders() const {
  int n = writer_->MatchedReaders();
  for (const auto& [mac, link] : links_) n += link.writer->MatchedReaders();
  return n;
}

// The last frames must reach the readers before the participant goes: a datagram lost on a loaded
// loopback is repaired only while its writer lives. One budget for all writers, within TimeoutStopSec.
// (integration_capture_service once saw 9704 of 9705 logged frames under load.)
void CsiCaptureApp::WaitForCsiAcks(std::chrono::milliseconds budget) {
  const int64_t deadline_ns = MonotonicNs() + std::chrono::nanoseconds(budget).count();
  const auto wait = [&](dds::Writer<wsr_msgs::msg::CsiFrame>& w) {
    const int64_t left_ms = (deadline_ns - MonotonicNs()) / 1'000'000;
    if (left_ms > 0) w.WaitForAcks(std::chrono::milliseconds(left_ms));
  };
  wait(*writer_);
  for (auto& [mac, link] : links_) wait(*link.writer);
}

// STARTING until the configured readers matched (or the timeout), then READY. False when stopped.
bool CsiCaptureApp::Start(std::chrono::milliseconds period) {
  status_->PublishNow(dds::ServiceState::kStarting, source_->Describe());
  if (config_.wait_for_readers > 0) {
    // Readers of the whole stream and of the links together: the robot's own pairing-service reads the
    // first, each neighbour's its link (VOLATILE: what is written before a match is lost, pitfall 3).
    const bool ok =
        dds::WaitUntil([&] { return MatchedReaders() >= config_.wait_for_readers; },
                       std::chrono::milliseconds(static_cast<int>(config_.wait_for_readers_timeout_s * 1000)),
                       [&] {
                         status_->Tick(dds::ServiceState::kStarting, "waiting for readers", period);
                         context_.notifier->Tick();
                         return !stop_.load();
                       });
    if (stop_) return false;
    context_.logger->info("{} of {} readers matched{}", MatchedReaders(), config_.wait_for_readers,
                          ok ? "" : " (timeout: starting anyway)");
  }
  context_.notifier->Ready(source_->Describe());
  return true;
}

int CsiCaptureApp::Run() {
  const auto period = std::chrono::milliseconds(static_cast<int>(config_.status_period_s * 1000));
  return radio_ ? RunRadio(period) : RunPlain(period);
}

int CsiCaptureApp::RunRadio(std::chrono::milliseconds period) {
  if (!Start(period)) return 0;
  const auto publish = [&](const ConnectorMessage& m) { Publish(ConnectorMessage(m)); };
  // With a token the loop must notice a handover within a couple of ms; else the slots pace it.
  const int64_t max_wait_ns = token_ ? 1'000'000 : 20'000'000;
  while (!stop_) {
    const int64_t now = MonotonicNs();
    if (token_) PumpToken(now);
    radio_->Step(now + max_wait_ns, publish, stop_);
    SetSourceCounters();
    status_->SetCounter("records_logged", radio_->records_logged());
    if (const auto* r = radio_->requester()) status_->SetCounter("requests_sent", r->scheduler().sent());
    if (const auto* p = radio_->responder()) status_->SetCounter("replies_sent", p->replies());
    if (token_) {
      status_->SetCounter("token_holding", token_->state() == capture::ChannelTokenArbiter::State::kHolding ? 1 : 0);
    }
    status_->Tick(dds::ServiceState::kRunning, source_->Describe(), period);
    context_.notifier->Tick();
  }
  if (token_) {
    // Hand the channel to a waiting requester now rather than after a lease.
    radio_->SetTransmitAllowed(false);
    if (const auto m = token_->Release(MonotonicNs())) WriteToken(*m);
    token_writer_->WaitForAcks(std::chrono::milliseconds(200));
  }
  radio_->Close();
  WaitForCsiAcks(std::chrono::milliseconds(300));  // with the frames Close() read off the socket
  WriteSummary(true);
  context_.logger->info("radio stopped: {} records logged, {} frames published", radio_->records_logged(),
                        status_->counters().published.load());
  status_->PublishNow(dds::ServiceState::kStopping, "shutting down");
  return 0;
}

void CsiCaptureApp::WriteSummary(bool stopped_by_signal) const {
  if (config_.radio.summary_file.empty()) return;
  nlohmann::json s = radio_->Summary(context_.robot.name, context_.robot.mac, source_->Describe(), stopped_by_signal);
  s["published"] = status_->counters().published.load();
  s["dropped"] = status_->counters().dropped.load();
  if (token_) {
    const auto& t = token_->stats();
    s["token"] = {{"state", capture::ToString(token_->state())},
                  {"seq", token_->seq()},
                  {"holder", token_->holder()},
                  {"claims", t.claims},
                  {"claims_lost", t.claims_lost},
                  {"acquired_by_claim", t.acquired_by_claim},
                  {"acquired_by_handover", t.acquired_by_handover},
                  {"handovers_sent", t.handovers_sent},
                  {"releases", t.releases},
                  {"lost", t.lost},
                  {"lease_lapses", t.lease_lapses},
                  {"expiries_seen", t.expiries_seen},
                  {"messages_in", t.messages_in},
                  {"messages_ignored", t.messages_ignored},
                  {"published", token_published_},
                  {"write_errors", token_write_errors_},
                  {"dropped", token_dropped_}};
  }
  WriteSummaryFile(config_.radio.summary_file, s);
}

int CsiCaptureApp::RunPlain(std::chrono::milliseconds period) {
  if (!Start(period)) return 0;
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
        SetSourceCounters();
        status_->PublishNow(dds::ServiceState::kFinished, source_->Describe());
        if (config_.exit_at_end) break;
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    SetSourceCounters();
    status_->SetCounter("non_csi_messages", non_csi_);
    status_->SetCounter("matched_readers", static_cast<uint64_t>(MatchedReaders()));
    status_->Tick(finished ? dds::ServiceState::kFinished : dds::ServiceState::kRunning, source_->Describe(), period);
    context_.notifier->Tick();
  }
  WaitForCsiAcks(std::chrono::milliseconds(300));
  status_->PublishNow(dds::ServiceState::kStopping, "shutting down");
  return 0;
}

void CsiCaptureApp::SetSourceCounters() {
  const capture::SourceStats st = source_->stats();
  status_->SetCounter("source_messages", st.messages);
  status_->SetCounter("source_overruns", st.overruns);
  status_->SetCounter("source_invalid", st.invalid);
  status_->SetCounter("source_skipped_bytes", st.skipped_bytes);
  status_->SetCounter("source_bfee_gaps", st.bfee_gaps);
  // A neighbour reads its link's topic: with FINISHED, this count tells it that it has every frame.
  for (const auto& [mac, link] : links_) status_->SetCounter(dds::PublishedFromCounter(mac), link.published);
  status_->SetCounter("unlisted_peer_frames", unlisted_peer_frames_);
}

}  // namespace wsr::csi_capture
