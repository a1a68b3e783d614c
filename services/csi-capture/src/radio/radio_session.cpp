#include "radio/radio_session.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>

#include <linux/capability.h>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "radio/mon0_injector.hpp"
#include "sources/capabilities.hpp"
#include "wsr/capture/mpdu.hpp"
#include "wsr/core/clock.hpp"

namespace wsr::csi_capture {

using capture::ClassifyFrame;
using capture::ConnectorMessage;
using capture::kCodeCsi;
using capture::kCodeRxMpdu;
using capture::ParseMpdu;
using capture::ReadBfeeCount;
using capture::SidecarEntry;

namespace {

// Asks for SCHED_FIFO 'priority' for the calling thread. Returns "" on success, else a warning that
// says why the kernel refused and how the unit grants it. Without CAP_SYS_NICE a thread may take
// SCHED_FIFO up to RLIMIT_RTPRIO (sched(7)); the shipped unit sets LimitRTPRIO=20 and RestrictRealtime=no
// for this service, so a refusal within that limit is a sandbox (seccomp) or cgroup matter instead.
std::string TryRealtimePriority(int priority) {
  if (priority <= 0) return "";
  sched_param p{};
  p.sched_priority = priority;
  const int rc = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &p);
  if (rc == 0) return "";
  rlimit rt{};
  const long rtprio = ::getrlimit(RLIMIT_RTPRIO, &rt) == 0 ? static_cast<long>(rt.rlim_cur) : 0;
  const bool nice = CheckEffectiveCapabilities({CAP_SYS_NICE}, "").ok();
  std::string why;
  if (rc != EPERM) {
    why = std::strerror(rc);
  } else if (!nice && rtprio < priority) {
    why = "CAP_SYS_NICE is missing";
  } else {
    why = std::string("allowed by ") + (nice ? "CAP_SYS_NICE" : "RLIMIT_RTPRIO " + std::to_string(rtprio)) +
          ", so blocked by RestrictRealtime=yes, a SystemCallFilter= without sched_setscheduler or a cgroup "
          "without real-time budget";
  }
  return "responder.sched_fifo_priority " + std::to_string(priority) + ": SCHED_FIFO refused (" + why +
         ") at RLIMIT_RTPRIO " + std::to_string(rtprio) +
         "; running at normal priority, so the user-space reply latency is not bounded (raise LimitRTPRIO= to " +
         std::to_string(priority) +
         " in a drop-in of wsr-csi-capture.service, or grant CAP_SYS_NICE: "
         "AmbientCapabilities=CAP_NET_ADMIN CAP_NET_RAW CAP_SYS_NICE)";
}

nlohmann::json LatencyJson(const LatencyStats& l) {
  return {{"count", l.count()},
          {"mean_us", l.mean_us()},
          {"p50_us", l.Quantile(0.5)},
          {"p99_us", l.Quantile(0.99)},
          {"max_us", l.max_us()}};
}

}  // namespace

RadioSession::RadioSession(RadioSettings settings, RadioSource& radio)
    : settings_(std::move(settings)), radio_(radio), sink_(radio.OwnSink()) {
  if (!sink_ && (settings_.requester.enabled || settings_.responder.enabled)) {
    RequireEffectiveCapabilities({CAP_NET_RAW}, "to inject on " + settings_.mon0_interface);
    injector_ = std::make_unique<Mon0PacketSocketInjector>(settings_.mon0_interface);
    sink_ = injector_.get();
  }
  // Every process of a loopback team shares t0 (CLOCK_REALTIME); the slot plan starts from it.
  const int64_t origin_wall_ns = radio_.SlotOriginWallNs();
  const int64_t origin_ns = MonotonicNs() + (origin_wall_ns > 0 ? origin_wall_ns - WallClockNs() : 0);
  first_slot_ns_ = origin_ns + static_cast<int64_t>(settings_.requester.start_delay_s * 1e9);
  stop_ns_ = settings_.requester.stop_after_s > 0
                 ? first_slot_ns_ + static_cast<int64_t>(settings_.requester.stop_after_s * 1e9)
                 : INT64_MAX;
  // Directories of the state file and logs are created on first use (a fresh robot or test dir).
  std::error_code ec;
  if (settings_.requester.enabled) {
    std::filesystem::create_directories(std::filesystem::path(settings_.requester.id_state_file).parent_path(), ec);
  }
  if (settings_.logger.enabled) std::filesystem::create_directories(settings_.logger.directory, ec);
  if (settings_.requester.enabled) {
    // A requester sharing the channel starts its own id range: ids must differ across requesters
    // too, because a responder's replies to both carry the same MAC in each requester's log.
    PacketIdStateFile ids(settings_.requester.id_state_file);
    if (ids.Load() < settings_.requester.first_packet_id) ids.Store(settings_.requester.first_packet_id);
    requester_.emplace(settings_.requester.scheduler, settings_.own_ack_len,
                       PacketIdStateFile(settings_.requester.id_state_file), sink_, first_slot_ns_);
    for (const auto& w : requester_->warnings()) notes_.push_back({true, "requester: " + w});
    const auto& sc = settings_.requester.scheduler;
    notes_.push_back(
        {false, "requester: " + std::to_string(sc.neighbours.size()) + " neighbours, slot " +
                    std::to_string(sc.slot_period_ns / 1000) + " us, " + std::to_string(sc.requests_per_visit) +
                    " per visit, ids from " + std::to_string(requester_->scheduler().next_id()) + " (" +
                    settings_.requester.id_state_file + "), token " + (settings_.requester.token ? "on" : "off")});
  }
  if (settings_.responder.enabled) {
    responder_.emplace(settings_.responder.rule, sink_);
    const std::string warning = TryRealtimePriority(settings_.responder.sched_fifo_priority);
    if (!warning.empty()) {
      notes_.push_back({true, warning});
    } else if (settings_.responder.sched_fifo_priority > 0) {
      notes_.push_back(
          {false, "responder: SCHED_FIFO priority " + std::to_string(settings_.responder.sched_fifo_priority)});
    }
  }
  if (settings_.logger.enabled) {
    logger_ = std::make_unique<capture::RotatingDatLogger>(settings_.logger.directory, settings_.logger.prefix,
                                                           settings_.logger.rotation, settings_.logger.sidecar);
    const capture::LoggerResume& r = logger_->resume();
    for (const std::string& aside : r.set_aside) notes_.push_back({true, "logger: set aside " + aside});
    if (!r.part.empty()) {
      notes_.push_back({r.torn_bytes_cut > 0 || r.sidecar_lines_dropped > 0,
                        "logger: appending to " + settings_.logger.directory + "/" + r.part + " (" +
                            std::to_string(r.kept_records) + " records kept, a torn last record of " +
                            std::to_string(r.torn_bytes_cut) + " bytes cut, " +
                            std::to_string(r.sidecar_lines_dropped) + " sidecar lines dropped)"});
    }
  }
}

std::string RadioSession::Describe() const {
  return std::string("kernel ") + (settings_.stock_kernel ? "stock" : "wsr") + ", ack_len " +
         std::to_string(settings_.own_ack_len) + ", requester " + (settings_.requester.enabled ? "on" : "off") +
         ", responder " + (settings_.responder.enabled ? "on" : "off") + ", logger " +
         (settings_.logger.enabled ? settings_.logger.directory + "/" + settings_.logger.prefix : std::string("off"));
}

RadioSession::~RadioSession() { Close(); }

void RadioSession::SetTransmitAllowed(bool allowed) {
  allowed_ = allowed;
  if (requester_) requester_->SetEnabled(allowed_);
}

bool RadioSession::RequesterActive(int64_t now_ns) const {
  return requester_ && now_ns < stop_ns_ && !requester_->scheduler().exhausted();
}

void RadioSession::RunRequests() {
  if (!requester_) return;
  const int64_t now = MonotonicNs();
  if (!RequesterActive(now)) {
    requester_->SetEnabled(false);
    return;
  }
  requester_->SetEnabled(allowed_);
  while (auto sent = requester_->Tick(MonotonicNs(), WallClockNs())) {
    ++sent_per_neighbour_[sent->neighbour];
    if (logger_) logger_->WriteEvent(RequestSentEntry(*sent));
  }
}

int64_t RadioSession::NextSlotNs(int64_t fallback) const {
  if (!requester_ || !allowed_ || !RequesterActive(MonotonicNs())) return fallback;
  return std::min(fallback, requester_->next_slot_ns());
}

void RadioSession::Receive(int64_t deadline_ns, const CsiFn& on_csi, const std::atomic<bool>& stop) {
  while (auto m = radio_.NextUntil(deadline_ns)) {
    Handle(*m, on_csi);
    if (stop.load(std::memory_order_relaxed)) break;
    // A steady stream of frames must not make the requester miss its slot.
    if (MonotonicNs() >= deadline_ns) break;
  }
}

void RadioSession::Step(int64_t wait_until_ns, const CsiFn& on_csi, const std::atomic<bool>& stop) {
  RunRequests();
  Receive(NextSlotNs(wait_until_ns), on_csi, stop);
}

void RadioSession::Drain(int64_t quiet_ns, int64_t until_ns, const CsiFn& on_csi, const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed) && MonotonicNs() < until_ns) {
    const auto m = radio_.NextUntil(std::min(until_ns, MonotonicNs() + quiet_ns));
    if (!m) break;
    Handle(*m, on_csi);
  }
}

void RadioSession::Handle(const ConnectorMessage& m, const CsiFn& on_csi) {
  if (m.code == kCodeRxMpdu && responder_) {
    double latency = 0;
    if (responder_->OnFrame(m.body, m.host_monotonic_ns, &latency) && logger_) {
      SidecarEntry e;
      e.event = "reply_sent";
      e.monotonic_ns = MonotonicNs();
      e.realtime_ns = WallClockNs();
      e.latency_us = latency;
      if (auto v = ParseMpdu(m.body.data(), m.body.size())) e.packet_id = v->packet_id;
      logger_->WriteEvent(e);
      ++replies_logged_;
    }
  }
  if (m.code == kCodeRxMpdu && logger_ && settings_.logger.log_all_codes) {
    logger_->Write(m.code, m.body, m.host_monotonic_ns, m.host_realtime_ns);
  }
  if (m.code == kCodeCsi) {
    uint16_t bfee = 0;
    if (ReadBfeeCount(m.body, &bfee)) gaps_.Observe(bfee);
  }
  // WSR records pass through (repeats dropped); stock records get MAC/id from the preceding 0xC1.
  auto out = pairer_.Feed(m);
  if (!out) return;
  if (logger_) {
    SidecarEntry side;
    if (const auto& f = pairer_.last_frame()) {
      side.role = ClassifyFrame(*f, settings_.own_ack_len, settings_.requester.enabled);
      side.frame_length = static_cast<uint32_t>(f->length);
      side.mac = f->addr3;
      side.packet_id = f->packet_id;
    }
    side.overruns = radio_.stats().overruns;
    side.bfee_gaps = gaps_.gaps();
    logger_->Write(kCodeCsi, out->body, out->host_monotonic_ns, out->host_realtime_ns, &side);
  }
  ++logged_;
  on_csi(*out);
}

void RadioSession::Close() {
  if (logger_) logger_->Close();
}

nlohmann::json RadioSession::Summary(const std::string& robot, const csi::MacAddress& mac, const std::string& source,
                                     bool stopped_by_signal) const {
  nlohmann::json s;
  s["name"] = robot;
  s["mac"] = csi::FormatMac(mac);
  s["source"] = source;
  s["stopped_by_signal"] = stopped_by_signal;
  s["kernel"] = settings_.stock_kernel ? "stock" : "wsr";
  s["records_logged"] = logged_;
  s["files"] = logger_ ? logger_->files() : std::vector<std::string>{};
  const auto& p = pairer_.stats();
  s["pairer"] = {{"mpdus", p.mpdus},
                 {"mpdus_bad", p.mpdus_bad},
                 {"csi_in", p.csi_in},
                 {"csi_out", p.csi_out},
                 {"csi_no_mpdu", p.csi_no_mpdu},
                 {"csi_repeat", p.csi_repeat},
                 {"csi_invalid", p.csi_invalid}};
  s["bfee_gaps"] = gaps_.gaps();
  if (requester_) {
    const capture::RoundRobinScheduler& sch = requester_->scheduler();
    s["requests"] = {{"sent", sch.sent()},
                     {"first_id", requester_->first_id()},
                     {"last_id", requester_->last_id()},
                     {"skipped_slots", sch.skipped_slots()},
                     {"per_neighbour", sent_per_neighbour_},
                     {"reserved_until", sch.reserved_until()},
                     {"inject_failures", requester_->inject_failures()}};
  }
  if (responder_) {
    s["responder"] = {{"replies", responder_->replies()},
                      {"inject_failures", responder_->inject_failures()},
                      {"latency", LatencyJson(responder_->latency())},
                      {"rejected_wrong_length", responder_->rejected(capture::ResponderVerdict::kWrongLength)},
                      {"rejected_not_magic", responder_->rejected(capture::ResponderVerdict::kNotMagic)},
                      {"rejected_bad_fcs", responder_->rejected(capture::ResponderVerdict::kBadFcs)}};
  }
  radio_.AddToSummary(&s);
  return s;
}

void WriteSummaryFile(const std::string& path, const nlohmann::json& summary) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << summary.dump(2) << "\n";
  }
  std::rename(tmp.c_str(), path.c_str());
}

}  // namespace wsr::csi_capture
