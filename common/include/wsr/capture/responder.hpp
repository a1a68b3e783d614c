#pragma once
// The reply rule of a responder robot. The WSR kernel replies to every good-FCS frame of exactly its
// ack_len, whatever its addresses (a foreign frame of that length triggers a transmission); the
// user-space responder is stricter by default and also requires addr1 == the magic MAC.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "wsr/capture/mpdu.hpp"

namespace wsr::capture {

struct ResponderConfig {
  std::size_t my_length = 0;  // my ack_len (odd, incl. FCS)
  csi::MacAddress my_mac{};
  bool require_magic_addr1 = true;  // false = the kernel's length-only rule
  bool require_magic_addr2 = false;
  bool require_data_fc = false;  // FC == 08 00
  bool require_fcs = true;       // the kernel only sees good-FCS frames at its hook
};

enum class ResponderVerdict { kReply, kWrongLength, kTooShort, kBadFcs, kNotMagic, kWrongFrameControl };
const char* ToString(ResponderVerdict v);

struct ResponderDecision {
  ResponderVerdict verdict = ResponderVerdict::kWrongLength;
  std::vector<uint8_t> reply;  // set when verdict == kReply (size = received + 5)
};

ResponderDecision DecideReply(const ResponderConfig& config, const uint8_t* frame, std::size_t size);

// The responder rule of the WSR kernel itself (length only, good FCS).
inline ResponderConfig KernelResponderConfig(std::size_t my_length, const csi::MacAddress& my_mac) {
  ResponderConfig c;
  c.my_length = my_length;
  c.my_mac = my_mac;
  c.require_magic_addr1 = false;
  return c;
}

}  // namespace wsr::capture
