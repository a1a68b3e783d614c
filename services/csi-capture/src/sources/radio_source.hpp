#pragma once
// What the radio loop (radio/radio_session.hpp) needs of a source that is a radio: the kernel's netlink
// connector on a robot, or the loopback air in tests. The factory hands it out next to the CsiSource
// (the same object), so nothing has to guess the source's type.

#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "radio/frame_sink.hpp"
#include "wsr/capture/csi_source.hpp"

namespace wsr::csi_capture {

class RadioSource {
 public:
  virtual ~RadioSource() = default;
  // The next message before a CLOCK_MONOTONIC deadline (ns): the requester's slots are sub-millisecond.
  // nullopt at the deadline, or early when a signal interrupted the wait (the caller checks its stop flag).
  virtual std::optional<capture::ConnectorMessage> NextUntil(int64_t deadline_monotonic_ns) = 0;
  virtual capture::SourceStats stats() const = 0;
  // Where this robot's requests and user-space replies go when the source carries them itself (the
  // loopback air); null for a NIC, whose frames the radio session injects on mon0.
  virtual FrameSink* OwnSink() = 0;
  // CLOCK_REALTIME instant (ns) the requester's start delay counts from: the shared t0 of a loopback
  // team; 0 = when the radio session starts.
  virtual int64_t SlotOriginWallNs() const = 0;
  // The source's own counters for the summary file (the loopback air's under "air"); none by default.
  virtual void AddToSummary(nlohmann::json* summary) const { (void)summary; }
};

}  // namespace wsr::csi_capture
