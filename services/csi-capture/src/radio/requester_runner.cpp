#include "radio/requester_runner.hpp"

#include "sources/capture_error.hpp"
#include "wsr/capture/mpdu.hpp"

namespace wsr::csi_capture {

capture::SchedulerConfig RequesterRunner::Checked(capture::SchedulerConfig config, uint32_t own_ack_len,
                                                  std::vector<std::string>* warnings) {
  const capture::GuardrailReport rep = capture::CheckNeighbourTable(config.neighbours, own_ack_len, config.own_mac);
  *warnings = rep.warnings;
  if (!rep.ok()) {
    std::string msg = "requester: neighbour table refused:";
    for (const auto& e : rep.errors) msg += "\n  " + e;
    for (const auto& w : rep.warnings) msg += "\n  (warning) " + w;
    throw CaptureSetupError(msg);
  }
  return config;
}

RequesterRunner::RequesterRunner(capture::SchedulerConfig config, uint32_t own_ack_len, PacketIdStateFile ids,
                                 FrameSink* sink, int64_t start_monotonic_ns)
    : scheduler_(Checked(std::move(config), own_ack_len, &warnings_), ids.Load(), start_monotonic_ns),
      ids_(std::move(ids)),
      sink_(sink) {}

std::optional<SentRequest> RequesterRunner::Tick(int64_t now_monotonic_ns, int64_t now_realtime_ns) {
  if (!enabled_) return std::nullopt;
  const auto req = scheduler_.Poll(now_monotonic_ns);
  if (!req) return std::nullopt;
  // The id block must be on disk before any id of it is on air: a crash then restarts past it.
  if (const auto p = scheduler_.TakePersistRequest()) ids_.Store(*p);
  const capture::Neighbour& n = scheduler_.config().neighbours[req->neighbour];
  SentRequest s;
  s.packet_id = req->packet_id;
  s.neighbour = n.name;
  s.mac = n.mac;
  s.length = req->length;
  s.monotonic_ns = now_monotonic_ns;
  s.realtime_ns = now_realtime_ns;
  s.injected = sink_->Inject(capture::BuildRequestMpdu(scheduler_.config().own_mac, req->packet_id, req->length));
  if (!s.injected) ++inject_failures_;
  if (first_id_ == 0) first_id_ = s.packet_id;
  last_id_ = s.packet_id;
  return s;
}

capture::SidecarEntry RequestSentEntry(const SentRequest& sent) {
  capture::SidecarEntry e;
  e.event = "request_sent";
  e.monotonic_ns = sent.monotonic_ns;
  e.realtime_ns = sent.realtime_ns;
  e.neighbour = sent.neighbour;
  e.mac = sent.mac;
  e.packet_id = sent.packet_id;
  e.frame_length = sent.length;
  return e;
}

}  // namespace wsr::csi_capture
