#pragma once
// Mode B ("stock CSI-tool kernel", connector_log = 0x5): the kernel sends a raw received MPDU (0xC1,
// before its CRC check) and then the CSI (0xBB, stock 20-byte header) of the same frame. This turns
// each 0xBB into the WSR-extended record the modified kernel would have written, by attaching the
// addr3 and id of the last good-FCS 0xC1 and the host receive time. A 0xBB whose (MAC, id) repeats
// the previous emitted record is dropped: it would be a CSI without its own good MPDU.
// Also used in WSR mode to drop repeated (MAC, id) records and to learn each record's frame length.

#include <cstddef>
#include <cstdint>
#include <optional>

#include "wsr/capture/csi_source.hpp"
#include "wsr/capture/mpdu.hpp"

namespace wsr::capture {

struct StockPairingStats {
  uint64_t mpdus = 0;            // 0xC1 messages seen
  uint64_t mpdus_bad = 0;        // too short or bad FCS (ignored)
  uint64_t csi_in = 0;           // 0xBB messages seen
  uint64_t csi_out = 0;          // records emitted
  uint64_t csi_no_mpdu = 0;      // 0xBB before any good 0xC1 (dropped)
  uint64_t csi_repeat = 0;       // (MAC, id) equal to the previous record (dropped)
  uint64_t csi_invalid = 0;      // body neither stock nor WSR size (dropped)
  uint64_t csi_already_wsr = 0;  // WSR-extended body passed through unchanged
};

// What was learnt about the frame a record belongs to (from its 0xC1).
struct FrameContext {
  std::size_t length = 0;  // MPDU length incl. FCS
  csi::MacAddress addr1{};
  csi::MacAddress addr3{};
  uint32_t packet_id = 0;
};

class StockModePairer {
 public:
  // Feed every message in arrival order. Returns the (WSR-extended) 0xBB to log, or nullopt for 0xC1,
  // other codes and dropped records.
  std::optional<ConnectorMessage> Feed(const ConnectorMessage& msg);
  // Context of the last good 0xC1 (the frame of the record just returned, in Mode B).
  const std::optional<FrameContext>& last_frame() const { return last_frame_; }
  const StockPairingStats& stats() const { return stats_; }

 private:
  std::optional<FrameContext> last_frame_;
  bool have_emitted_ = false;
  csi::MacAddress last_mac_{};
  uint32_t last_id_ = 0;
  StockPairingStats stats_;
};

// Role of a record's frame for the sidecar: "foreign" (addr1 not magic), "request" (odd length =
// my ack_len), "overheard_request" (odd, another length), "reply" (even, I am the requester),
// "overheard_reply" (even, I am a responder).
const char* ClassifyFrame(const FrameContext& frame, uint32_t my_ack_len, bool i_am_requester);

// Inserts the 18 WSR bytes (tv_sec, tv_usec, MAC, id; little-endian) after the 20-byte stock header.
std::vector<uint8_t> ExtendStockBody(const std::vector<uint8_t>& stock_body, int64_t realtime_ns,
                                     const csi::MacAddress& mac, uint32_t packet_id);

}  // namespace wsr::capture
