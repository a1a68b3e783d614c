#pragma once
// Request and reply MPDUs of the round-robin exchange, byte for byte as the WSR-modified driver
// expects them (docs/capture.md, "Request MPDU"): a 24-byte non-QoS data header with
// addr1 = addr2 = the CSI tool's magic MAC, addr3 = the sender, a big-endian 32-bit packet id in
// bytes 24..27, filler, and the 4-byte FCS (CRC-32, little-endian). Lengths always include the FCS:
// they are what the receiving driver compares against its ack_len.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "wsr/csi/csi_record.hpp"

namespace wsr::capture {

// The CSI tool's pre-provisioned monitor station; frames to it go out at monitor_tx_rate.
inline constexpr csi::MacAddress kMagicMac{0x00, 0x16, 0xea, 0x12, 0x34, 0x56};
inline constexpr std::size_t kMpduHeaderBytes = 24;
inline constexpr std::size_t kFcsBytes = 4;
inline constexpr std::size_t kAddr1Offset = 4;
inline constexpr std::size_t kAddr2Offset = 10;
inline constexpr std::size_t kAddr3Offset = 16;
inline constexpr std::size_t kIdOffset = 24;
// 24-byte header + 4-byte id + 4-byte FCS + at least one filler byte.
inline constexpr std::size_t kMinRequestLength = 33;
// Reply = request (incl. its FCS) + 1 pad byte + new FCS: the receiver sees L + 5.
inline constexpr std::size_t kReplyExtraBytes = 5;

// IEEE 802.3 CRC-32 (reflected, polynomial 0xEDB88320, init and final xor 0xFFFFFFFF).
uint32_t Crc32(const uint8_t* data, std::size_t size);
// Appends the FCS of 'frame' (little-endian CRC-32), as the hardware does.
void AppendFcs(std::vector<uint8_t>* frame);
// True when the last 4 bytes are the CRC-32 of the rest.
bool FcsValid(const uint8_t* frame, std::size_t size);

// Request of total length 'length' (incl. FCS) carrying 'packet_id'. Filler is a 16-bit LFSR seeded
// from the id, like the reference injector. Throws std::invalid_argument when length < 33.
std::vector<uint8_t> BuildRequestMpdu(const csi::MacAddress& requester, uint32_t packet_id, std::size_t length);

// Reply to 'request' (as received, incl. its FCS): the same bytes with addr3 = 'responder', one pad
// byte, and a new FCS; size() == request size + 5.
std::vector<uint8_t> BuildReplyMpdu(const uint8_t* request, std::size_t size, const csi::MacAddress& responder);

struct MpduView {
  std::size_t length = 0;      // incl. FCS
  uint16_t frame_control = 0;  // bytes 0..1 as a little-endian value (0x0008 = data)
  csi::MacAddress addr1{}, addr2{}, addr3{};
  uint32_t packet_id = 0;  // bytes 24..27, big-endian (what the driver stamps into the record)
  bool fcs_ok = false;
};
// nullopt when the frame is shorter than header + id + FCS (32 bytes).
std::optional<MpduView> ParseMpdu(const uint8_t* frame, std::size_t size);

// Minimal radiotap header for injection on a monitor interface: flags (no FCS in the frame), a
// legacy rate (the dvm driver ignores it for magic-MAC frames: monitor_tx_rate wins) and TX flags
// NOACK (single shot). 12 bytes, little-endian.
std::vector<uint8_t> BuildInjectionRadiotap(uint8_t rate_500kbps = 12);

}  // namespace wsr::capture
