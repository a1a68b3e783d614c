#include "csi_capture_app.hpp"

#include <linux/capability.h>

#include <cstdio>
#include <fstream>
#include <thread>

#include "radio/air_stats_json.hpp"
#include "radio/mon0_injector.hpp"
#include "radio/udp_loopback_radio.hpp"
#include "source_factory.hpp"
#include "sources/capabilities.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::capture {
namespace {

wsr::msg::RequesterToken ToTokenMsg(const TokenMessage& m) {
  wsr::msg::RequesterToken out;
  out.header().stamp(dds::TimeFromNs(RealtimeNowNs()));
  out.header().frame_id(m.sender);
  out.channel(static_cast<uint16_t>(m.channel));
  out.sender(m.sender);
  out.sender_wants(m.sender_wants);
  out.seq(m.seq);
  out.holder(m.holder);
  out.origin(static_cast<uint8_t>(m.origin));
  out.lease_remaining_us(static_cast<uint32_t>(std::min<int64_t>(m.lease_remaining_ns / 1000, UINT32_MAX)));
  return out;
}

// False (and 'error' set) for a sample no requester could have sent.
bool FromTokenMsg(const wsr::msg::RequesterToken& in, TokenMessage* m, std::string* error) {
  if (in.sender().empty()) {
    *error = "sender is empty";
    return false;
  }
  if (in.origin() > static_cast<uint8_t>(TokenOrigin::kHandover)) {
    *error = "origin " + std::to_string(in.origin()) + " is not 0, 1 or 2";
    return false;
  }
  m->channel = in.channel();
  m->sender = in.sender();
  m->sender_wants = in.sender_wants();
  m->seq = in.seq();
  m->holder = in.holder();
  m->origin = static_cast<TokenOrigin>(in.origin());
  m->lease_remaining_ns = static_cast<int64_t>(in.lease_remaining_us()) * 1000;
  return true;
}

}  // namespace

CsiCaptureApp::CsiCaptureApp(const service::ServiceContext& context)
    : context_(context), config_(csi_capture::LoadCsiCaptureConfig(context.root.Child("csi_capture"), context.robot)) {
  source_ = MakeCsiSource(config_, &kind_);
  participant_ = std::make_unique<dds::Participant>(context.ParticipantOptions());
  status_ = std::make_unique<dds::StatusReporter>(*participant_, context.robot.name, context.service);
  writer_ = participant_->CreateWriter<wsr::msg::CsiFrame, wsr::msg::CsiFramePubSubType>(
      dds::CsiTopic(context.robot.name), dds::TopicKind::kCsi);
  context_.logger->info("source: {}; publishing on {}", source_->Describe(), dds::CsiTopic(context.robot.name));
  SetupRadio();
}

void CsiCaptureApp::SetupRadio() {
  loopback_ = dynamic_cast<UdpLoopbackRadio*>(source_.get());
  netlink_ = dynamic_cast<NetlinkConnectorSource*>(source_.get());
  if (!loopback_ && !netlink_) return;
  if (netlink_ && !config_.radio.Active()) return;  // plain netlink capture: the kernel does the rest
  FrameSink* sink = loopback_;
  if (netlink_ && (config_.radio.requester.enabled || config_.radio.responder.enabled)) {
    RequireEffectiveCapabilities({CAP_NET_RAW}, "to inject on " + config_.radio.mon0_interface);
    injector_ = std::make_unique<Mon0PacketSocketInjector>(config_.radio.mon0_interface);
    sink = injector_.get();
  }
  int64_t first_slot = MonotonicNowNs() + static_cast<int64_t>(config_.radio.requester.start_delay_s * 1e9);
  if (loopback_) {
    // Every process of the loopback air shares t0 (CLOCK_REALTIME); the slot plan starts from it.
    first_slot = MonotonicNowNs() + (loopback_->config().t0_realtime_ns - RealtimeNowNs()) +
                 static_cast<int64_t>(config_.radio.requester.start_delay_s * 1e9);
  }
  NetlinkConnectorSource* nl = netlink_;
  UdpLoopbackRadio* lb = loopback_;
  RadioSession::NextFn next = [lb, nl](int64_t deadline) {
    return lb ? lb->NextUntil(deadline) : nl->NextUntil(deadline);
  };
  CsiSource* src = source_.get();
  radio_ = std::make_unique<RadioSession>(
      config_.radio, next, [src] { return src->stats().overruns; }, sink, first_slot, context_.logger);
  if (config_.radio.requester.enabled && config_.radio.requester.token) {
    token_.emplace(config_.radio.requester.token_config, MonotonicNowNs());
    token_writer_ = participant_->CreateWriter<wsr::msg::RequesterToken, wsr::msg::RequesterTokenPubSubType>(
        dds::kRequesterTokenTopic, dds::TopicKind::kRequesterToken);
    token_reader_ = participant_->CreateReader<wsr::msg::RequesterToken, wsr::msg::RequesterTokenPubSubType>(
        dds::kRequesterTokenTopic, dds::TopicKind::kRequesterToken, 1024, nullptr);
    radio_->SetTransmitAllowed(false);
    context_.logger->info("requester token on {} (channel {}): lease {} ms, turn {} s", dds::kRequesterTokenTopic,
                          config_.radio.channel, config_.radio.requester.token_config.lease_ns / 1'000'000,
                          1e-9 * static_cast<double>(config_.radio.requester.token_config.turn_ns));
  }
  context_.logger->info("radio: kernel {}, ack_len {}, requester {}, responder {}, logger {}",
                        config_.radio.stock_kernel ? "stock" : "wsr", config_.radio.own_ack_len,
                        config_.radio.requester.enabled ? "on" : "off", config_.radio.responder.enabled ? "on" : "off",
                        config_.radio.logger.enabled
                            ? config_.radio.logger.directory + "/" + config_.radio.logger.prefix
                            : std::string("off"));
}

void CsiCaptureApp::WriteToken(const TokenMessage& m) {
  if (token_writer_->Write(ToTokenMsg(m)))
    ++token_published_;
  else
    ++token_write_errors_;
}

void CsiCaptureApp::PumpToken(int64_t now) {
  for (auto& [msg, received_ns] : token_reader_->queue().TakeAll()) {
    (void)received_ns;
    TokenMessage m;
    std::string error;
    if (!FromTokenMsg(msg, &m, &error)) {
      if (token_dropped_++ < 20) context_.logger->warn("dropped requester token sample: {}", error);
      continue;
    }
    token_->OnMessage(m, MonotonicNowNs());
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

// STARTING until the configured readers matched (or the timeout), then READY. False when stopped.
bool CsiCaptureApp::Start(std::chrono::milliseconds period) {
  status_->PublishNow(dds::ServiceState::kStarting, source_->Describe());
  if (config_.wait_for_readers > 0) {
    const bool ok = writer_->WaitForReaders(
        config_.wait_for_readers,
        std::chrono::milliseconds(static_cast<int>(config_.wait_for_readers_timeout_s * 1000)), [&] {
          status_->Tick(dds::ServiceState::kStarting, "waiting for readers", period);
          context_.notifier->Tick();
          return !stop_.load();
        });
    if (stop_) return false;
    context_.logger->info("{} of {} readers matched{}", writer_->MatchedReaders(), config_.wait_for_readers,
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
    const int64_t now = MonotonicNowNs();
    if (token_) PumpToken(now);
    radio_->RunRequests();
    radio_->Receive(radio_->NextSlotNs(now + max_wait_ns), publish, stop_);
    const SourceStats st = source_->stats();
    status_->SetCounter("source_messages", st.messages);
    status_->SetCounter("source_overruns", st.overruns);
    status_->SetCounter("source_invalid", st.invalid);
    status_->SetCounter("source_bfee_gaps", st.bfee_gaps);
    status_->SetCounter("records_logged", radio_->records_logged());
    if (const auto* r = radio_->requester()) status_->SetCounter("requests_sent", r->scheduler().sent());
    if (const auto* p = radio_->responder()) status_->SetCounter("replies_sent", p->replies());
    if (token_) status_->SetCounter("token_holding", token_->state() == ChannelTokenArbiter::State::kHolding ? 1 : 0);
    status_->Tick(dds::ServiceState::kRunning, source_->Describe(), period);
    context_.notifier->Tick();
  }
  if (token_) {
    // Hand the channel to a waiting requester now rather than after a lease.
    radio_->SetTransmitAllowed(false);
    if (const auto m = token_->Release(MonotonicNowNs())) WriteToken(*m);
    token_writer_->WaitForAcks(std::chrono::milliseconds(200));
  }
  radio_->Close();
  WriteSummary(true);
  context_.logger->info("radio stopped: {} records logged, {} frames published", radio_->records_logged(),
                        status_->counters().published.load());
  status_->PublishNow(dds::ServiceState::kStopping, "shutting down");
  return 0;
}

void CsiCaptureApp::WriteSummary(bool stopped_by_signal) const {
  if (config_.radio.summary_file.empty()) return;
  nlohmann::json s = radio_->Summary();
  s["name"] = context_.robot.name;
  s["mac"] = FormatMac(context_.robot.mac);
  s["stopped_by_signal"] = stopped_by_signal;
  s["published"] = status_->counters().published.load();
  s["dropped"] = status_->counters().dropped.load();
  s["source"] = source_->Describe();
  if (loopback_) {
    s["air"] = AirStatsJson(loopback_->air_stats());
  }
  if (token_) {
    const auto& t = token_->stats();
    s["token"] = {{"state", ToString(token_->state())},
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
  const std::string tmp = config_.radio.summary_file + ".tmp";
  {
    std::ofstream out(tmp);
    out << s.dump(2) << "\n";
  }
  std::rename(tmp.c_str(), config_.radio.summary_file.c_str());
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
