#pragma once
// The requester side of csi-capture: the round-robin scheduler with its guardrails, the persisted
// packet id, and a FrameSink. Call Tick() often (at least every slot); it sends the request that is
// due, persisting a new id block first when one is needed. SetEnabled(false) while another
// requester holds the channel (the DDS slot token): due slots are then skipped, never queued.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "radio/frame_sink.hpp"
#include "radio/packet_id_state_file.hpp"
#include "wsr/capture/dat_logger.hpp"
#include "wsr/capture/scheduler.hpp"

namespace wsr::csi_capture {

struct SentRequest {
  uint32_t packet_id = 0;
  std::string neighbour;
  csi::MacAddress mac{};
  uint32_t length = 0;
  int64_t monotonic_ns = 0;
  int64_t realtime_ns = 0;
  bool injected = true;  // false when the sink refused the frame (the id is used anyway)
};

// The sidecar's "request_sent" event for a request (what the .dat cannot hold about it).
capture::SidecarEntry RequestSentEntry(const SentRequest& sent);

class RequesterRunner {
 public:
  // Throws CaptureSetupError listing every guardrail error, or naming the state file.
  RequesterRunner(capture::SchedulerConfig config, uint32_t own_ack_len, PacketIdStateFile ids, FrameSink* sink,
                  int64_t start_monotonic_ns);

  std::optional<SentRequest> Tick(int64_t now_monotonic_ns, int64_t now_realtime_ns);
  void SetEnabled(bool enabled) { enabled_ = enabled; }
  bool enabled() const { return enabled_; }
  int64_t next_slot_ns() const { return scheduler_.next_slot_ns(); }
  const capture::RoundRobinScheduler& scheduler() const { return scheduler_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  uint64_t inject_failures() const { return inject_failures_; }
  uint32_t first_id() const { return first_id_; }
  uint32_t last_id() const { return last_id_; }

 private:
  static capture::SchedulerConfig Checked(capture::SchedulerConfig config, uint32_t own_ack_len,
                                          std::vector<std::string>* warnings);
  std::vector<std::string> warnings_;
  capture::RoundRobinScheduler scheduler_;
  PacketIdStateFile ids_;
  FrameSink* sink_;
  bool enabled_ = true;
  uint64_t inject_failures_ = 0;
  uint32_t first_id_ = 0;
  uint32_t last_id_ = 0;
};

}  // namespace wsr::csi_capture
