#include "wsr/capture/responder.hpp"

namespace wsr::capture {

const char* ToString(ResponderVerdict v) {
  switch (v) {
    case ResponderVerdict::kReply:
      return "reply";
    case ResponderVerdict::kWrongLength:
      return "wrong length";
    case ResponderVerdict::kTooShort:
      return "too short";
    case ResponderVerdict::kBadFcs:
      return "bad FCS";
    case ResponderVerdict::kNotMagic:
      return "addr not magic";
    case ResponderVerdict::kWrongFrameControl:
      return "frame control not 08 00";
  }
  return "unknown";
}

ResponderDecision DecideReply(const ResponderConfig& config, const uint8_t* frame, std::size_t size) {
  ResponderDecision d;
  // Length first: it is the kernel's only test, and the cheapest.
  if (size != config.my_length) {
    d.verdict = ResponderVerdict::kWrongLength;
    return d;
  }
  const auto view = ParseMpdu(frame, size);
  if (!view) {
    d.verdict = ResponderVerdict::kTooShort;
    return d;
  }
  if (config.require_fcs && !view->fcs_ok) {
    d.verdict = ResponderVerdict::kBadFcs;
    return d;
  }
  if ((config.require_magic_addr1 && view->addr1 != kMagicMac) ||
      (config.require_magic_addr2 && view->addr2 != kMagicMac)) {
    d.verdict = ResponderVerdict::kNotMagic;
    return d;
  }
  if (config.require_data_fc && view->frame_control != 0x0008) {
    d.verdict = ResponderVerdict::kWrongFrameControl;
    return d;
  }
  d.verdict = ResponderVerdict::kReply;
  d.reply = BuildReplyMpdu(frame, size, config.my_mac);
  return d;
}

}  // namespace wsr::capture
