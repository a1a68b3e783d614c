#pragma once
// The round-robin requester ("TDMA" glue) as a state machine driven by a time the caller passes in:
// one request per slot, N requests per neighbour visit, one global packet id per requester.
// Ids start at 2 (0 is never valid and 1 was the legacy TX sentinel), only grow, stay below 2^31
// (the driver builds them in a signed int) and survive restarts through a reserved-block scheme: the
// caller persists reserved_until() whenever TakePersistRequest() says so, before sending the id.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wsr/csi/csi_record.hpp"

namespace wsr::capture {

inline constexpr uint32_t kFirstPacketId = 2;
inline constexpr uint32_t kMaxPacketId = 0x7FFFFFFF;

struct Neighbour {
  std::string name;
  csi::MacAddress mac{};
  uint32_t request_length = 0;  // the neighbour's ack_len: odd, unique, >= 33
};

struct SchedulerConfig {
  csi::MacAddress own_mac{};
  std::vector<Neighbour> neighbours;
  int requests_per_visit = 1;          // N: 1 = WSR's per-packet interleave
  int64_t slot_period_ns = 1'000'000;  // one request per slot
  uint32_t id_block = 4096;            // ids reserved (and persisted) per state-file write
};

struct PlannedRequest {
  uint32_t packet_id = 0;
  std::size_t neighbour = 0;  // index into SchedulerConfig::neighbours
  uint32_t length = 0;
  int64_t slot_ns = 0;  // nominal slot start
};

class RoundRobinScheduler {
 public:
  // 'persisted_next_id' is what the state file holds (kFirstPacketId when there is none); 'start_ns'
  // is the time of the first slot. Throws std::invalid_argument for an empty neighbour table, N < 1,
  // a non-positive period or an id outside [2, 2^31).
  RoundRobinScheduler(SchedulerConfig config, uint32_t persisted_next_id, int64_t start_ns);

  // The request due at 'now_ns', if any. A caller that fell behind by whole slots gets one request
  // now and the missed slots are skipped and counted, never sent in a burst (bursts overlap replies).
  std::optional<PlannedRequest> Poll(int64_t now_ns);
  int64_t next_slot_ns() const { return next_slot_ns_; }

  // Set when a new id block was reserved: persist this value before sending the request.
  std::optional<uint32_t> TakePersistRequest();
  uint32_t next_id() const { return next_id_; }
  uint32_t reserved_until() const { return reserved_until_; }
  bool exhausted() const { return next_id_ > kMaxPacketId - 1; }
  uint64_t sent() const { return sent_; }
  uint64_t skipped_slots() const { return skipped_slots_; }
  const SchedulerConfig& config() const { return config_; }

 private:
  SchedulerConfig config_;
  uint32_t next_id_;
  uint32_t reserved_until_;  // first id not covered by the persisted reservation
  std::optional<uint32_t> persist_;
  int64_t next_slot_ns_;
  std::size_t neighbour_ = 0;
  int in_visit_ = 0;
  uint64_t sent_ = 0;
  uint64_t skipped_slots_ = 0;
};

// Guardrails of a neighbour table (see docs/capture.md). Errors make the configuration unusable.
struct GuardrailReport {
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
  bool ok() const { return errors.empty(); }
};
// 'own_length' is this robot's own ack_len (0 = none configured). Refuses even lengths, lengths
// below 33, duplicate lengths/names/MACs, the magic MAC, and an own length or MAC a neighbour uses;
// warns when some L_k equals L_j + 1 (driver-reported reply) or L_j + 5 (reply as seen on air).
GuardrailReport CheckNeighbourTable(const std::vector<Neighbour>& neighbours, uint32_t own_length,
                                    const csi::MacAddress& own_mac);

}  // namespace wsr::capture
