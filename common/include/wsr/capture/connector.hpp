#pragma once
// The netlink connector datagrams the CSI tool's driver multicasts to user space: nlmsghdr (16 B,
// host byte order) + cn_msg (20 B: idx, val, seq, ack, len, flags) + len bytes of data, data[0] being
// the message code. Parsing validates every length and the connector id; building is used by tests
// and by the fake kernel.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace wsr::capture {

// Connector id of the CSI tool: idx = CN_NETLINK_USERS + 0xf (11 + 15 = 26 on the 4.15 kernels), val = 1.
inline constexpr uint32_t kCsiConnectorIdx = 26;
inline constexpr uint32_t kCsiConnectorVal = 1;
// Message codes the driver emits (see docs/capture.md).
inline constexpr uint8_t kCodeCsi = 0xBB;     // beamforming feedback (CSI record)
inline constexpr uint8_t kCodeRxMpdu = 0xC1;  // raw received MPDU incl. FCS, sent before the CRC check
inline constexpr uint8_t kCodeNoise = 0xD0;   // noise as a 4-byte int

inline constexpr std::size_t kNlMsgHdrBytes = 16;
inline constexpr std::size_t kCnMsgBytes = 20;
inline constexpr uint16_t kNlmsgNoop = 1;
inline constexpr uint16_t kNlmsgError = 2;
inline constexpr uint16_t kNlmsgDone = 3;  // the connector sends every message as NLMSG_DONE

struct ConnectorId {
  uint32_t idx = kCsiConnectorIdx;
  uint32_t val = kCsiConnectorVal;
};

enum class DatagramError {
  kTruncatedHeader,   // fewer bytes left than an nlmsghdr
  kBadNlmsgLen,       // nlmsg_len below the header size or beyond the datagram
  kNetlinkError,      // NLMSG_ERROR from the kernel
  kUnexpectedType,    // a type other than NLMSG_DONE/NOOP
  kTruncatedCnMsg,    // message too short for a cn_msg
  kWrongConnectorId,  // cn_msg id is not the configured {idx, val}
  kBadCnLen,          // cn_msg.len disagrees with nlmsg_len
  kEmptyPayload,      // cn_msg.len == 0: no code byte
};
const char* ToString(DatagramError e);

struct DatagramProblem {
  DatagramError error = DatagramError::kBadNlmsgLen;
  std::size_t offset = 0;  // byte offset of the offending nlmsghdr in the datagram
  std::string detail;      // names the field and values
};

struct DatagramMessage {
  uint8_t code = 0;
  std::vector<uint8_t> body;  // data after the code byte
};

struct DatagramParseResult {
  std::vector<DatagramMessage> messages;
  std::vector<DatagramProblem> problems;
};

// Walks every nlmsghdr of one received datagram. A bad message is reported and skipped; a broken
// nlmsg_len ends the walk (the next boundary is unknown).
DatagramParseResult ParseConnectorDatagram(const uint8_t* data, std::size_t size, const ConnectorId& expected = {});

// One datagram exactly as the kernel's cn_netlink_send builds it (nlmsg_len = 16 + 20 + 1 + body).
std::vector<uint8_t> BuildConnectorDatagram(uint8_t code, const uint8_t* body, std::size_t body_size,
                                            const ConnectorId& id = {}, uint32_t seq = 0);

// Counts messages lost between driver and user space from the 16-bit bfee_count of successive
// 0xBB records (the connector's seq is always 0, so this is the only loss signal).
class BfeeGapCounter {
 public:
  // Feeds the next record's bfee_count; returns how many counts were skipped since the previous one.
  // A step of 0 is a repeat; a backward step (more than half the u16 range) is counted as a reset,
  // not as ~65 k lost messages.
  uint32_t Observe(uint16_t bfee_count);
  uint64_t gaps() const { return gaps_; }
  uint64_t repeats() const { return repeats_; }
  uint64_t resets() const { return resets_; }

 private:
  bool have_last_ = false;
  uint16_t last_ = 0;
  uint64_t gaps_ = 0;
  uint64_t repeats_ = 0;
  uint64_t resets_ = 0;
};

// bfee_count of a 0xBB body (offset 4, LE u16); false when the body is too short.
bool ReadBfeeCount(const std::vector<uint8_t>& body, uint16_t* bfee_count);

}  // namespace wsr::capture
