#pragma once
// Where csi-capture gets its connector messages from: the kernel (netlink), a .dat replay, the
// simulator or the loopback radio. Every source yields exactly what the netlink connector would
// deliver, so everything downstream is identical whatever the source.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace wsr::capture {

// One connector message: the code byte (0xBB CSI, 0xC1 received MPDU, ...) and its body.
struct ConnectorMessage {
  uint8_t code = 0;
  std::vector<uint8_t> body;
  int64_t host_realtime_ns = 0;   // CLOCK_REALTIME at reception
  int64_t host_monotonic_ns = 0;  // CLOCK_MONOTONIC at reception
};

struct SourceStats {
  uint64_t messages = 0;
  uint64_t overruns = 0;       // socket buffer overruns (ENOBUFS) or dropped by the source
  uint64_t invalid = 0;        // malformed datagrams/records, skipped
  uint64_t skipped_bytes = 0;  // replay: bytes of the file in no delivered record (resyncs, torn tail, padding)
  uint64_t bfee_gaps = 0;      // messages missing according to bfee_count (u16 wrap)
};

class CsiSource {
 public:
  virtual ~CsiSource() = default;
  // Waits up to 'timeout' for the next message; nullopt on timeout or at the end of a finite source.
  virtual std::optional<ConnectorMessage> Next(std::chrono::milliseconds timeout) = 0;
  // True once a finite source (replay) has delivered everything.
  virtual bool AtEnd() const = 0;
  virtual SourceStats stats() const = 0;
  virtual std::string Describe() const = 0;  // for logs: "netlink group 26", "replay FILE", ...
};

}  // namespace wsr::capture
