#include "wsr/capture/connector.hpp"

#include <cstring>

namespace wsr::capture {
namespace {

uint32_t HostU32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
uint16_t HostU16(const uint8_t* p) {
  uint16_t v;
  std::memcpy(&v, p, 2);
  return v;
}
void PutU32(std::vector<uint8_t>* out, uint32_t v) {
  uint8_t b[4];
  std::memcpy(b, &v, 4);
  out->insert(out->end(), b, b + 4);
}
void PutU16(std::vector<uint8_t>* out, uint16_t v) {
  uint8_t b[2];
  std::memcpy(b, &v, 2);
  out->insert(out->end(), b, b + 2);
}
constexpr std::size_t NlmsgAlign(std::size_t n) { return (n + 3) & ~static_cast<std::size_t>(3); }

}  // namespace

const char* ToString(DatagramError e) {
  switch (e) {
    case DatagramError::kTruncatedHeader:
      return "truncated nlmsghdr";
    case DatagramError::kBadNlmsgLen:
      return "bad nlmsg_len";
    case DatagramError::kNetlinkError:
      return "NLMSG_ERROR";
    case DatagramError::kUnexpectedType:
      return "unexpected nlmsg_type";
    case DatagramError::kTruncatedCnMsg:
      return "truncated cn_msg";
    case DatagramError::kWrongConnectorId:
      return "wrong connector id";
    case DatagramError::kBadCnLen:
      return "bad cn_msg.len";
    case DatagramError::kEmptyPayload:
      return "empty connector payload";
  }
  return "unknown";
}

DatagramParseResult ParseConnectorDatagram(const uint8_t* data, std::size_t size, const ConnectorId& expected) {
  DatagramParseResult result;
  std::size_t offset = 0;
  while (offset < size) {
    const std::size_t left = size - offset;
    const uint8_t* h = data + offset;
    if (left < kNlMsgHdrBytes) {
      result.problems.push_back(
          {DatagramError::kTruncatedHeader, offset, std::to_string(left) + " bytes left, nlmsghdr needs 16"});
      break;
    }
    const uint32_t nl_len = HostU32(h);
    const uint16_t nl_type = HostU16(h + 4);
    if (nl_len < kNlMsgHdrBytes || nl_len > left) {
      result.problems.push_back(
          {DatagramError::kBadNlmsgLen, offset,
           "nlmsg_len " + std::to_string(nl_len) + " with " + std::to_string(left) + " bytes left"});
      break;
    }
    const std::size_t next = offset + NlmsgAlign(nl_len);
    const std::size_t payload = nl_len - kNlMsgHdrBytes;
    const uint8_t* cn = h + kNlMsgHdrBytes;
    if (nl_type == kNlmsgNoop) {
      offset = next;
      continue;
    }
    if (nl_type == kNlmsgError) {
      result.problems.push_back({DatagramError::kNetlinkError, offset, "kernel sent NLMSG_ERROR"});
      offset = next;
      continue;
    }
    if (nl_type != kNlmsgDone) {
      result.problems.push_back({DatagramError::kUnexpectedType, offset,
                                 "nlmsg_type " + std::to_string(nl_type) + ", expected NLMSG_DONE (3)"});
      offset = next;
      continue;
    }
    if (payload < kCnMsgBytes) {
      result.problems.push_back(
          {DatagramError::kTruncatedCnMsg, offset, "payload " + std::to_string(payload) + " bytes, cn_msg needs 20"});
      offset = next;
      continue;
    }
    const uint32_t idx = HostU32(cn);
    const uint32_t val = HostU32(cn + 4);
    const uint16_t cn_len = HostU16(cn + 16);
    if (idx != expected.idx || val != expected.val) {
      result.problems.push_back({DatagramError::kWrongConnectorId, offset,
                                 "cn_msg.id {" + std::to_string(idx) + "," + std::to_string(val) + "}, expected {" +
                                     std::to_string(expected.idx) + "," + std::to_string(expected.val) + "}"});
      offset = next;
      continue;
    }
    if (cn_len != payload - kCnMsgBytes) {
      result.problems.push_back({DatagramError::kBadCnLen, offset,
                                 "cn_msg.len " + std::to_string(cn_len) + " but nlmsg carries " +
                                     std::to_string(payload - kCnMsgBytes) + " data bytes"});
      offset = next;
      continue;
    }
    if (cn_len == 0) {
      result.problems.push_back({DatagramError::kEmptyPayload, offset, "cn_msg.len 0 (no code byte)"});
      offset = next;
      continue;
    }
    DatagramMessage msg;
    msg.code = cn[kCnMsgBytes];
    msg.body.assign(cn + kCnMsgBytes + 1, cn + kCnMsgBytes + cn_len);
    result.messages.push_back(std::move(msg));
    offset = next;
  }
  return result;
}

std::vector<uint8_t> BuildConnectorDatagram(uint8_t code, const uint8_t* body, std::size_t body_size,
                                            const ConnectorId& id, uint32_t seq) {
  const std::size_t data_len = 1 + body_size;
  std::vector<uint8_t> out;
  out.reserve(kNlMsgHdrBytes + kCnMsgBytes + data_len);
  PutU32(&out, static_cast<uint32_t>(kNlMsgHdrBytes + kCnMsgBytes + data_len));  // nlmsg_len
  PutU16(&out, kNlmsgDone);                                                      // nlmsg_type
  PutU16(&out, 0);                                                               // nlmsg_flags
  PutU32(&out, seq);                                                             // nlmsg_seq
  PutU32(&out, 0);                                                               // nlmsg_pid
  PutU32(&out, id.idx);
  PutU32(&out, id.val);
  PutU32(&out, seq);  // cn_msg.seq
  PutU32(&out, 0);    // cn_msg.ack
  PutU16(&out, static_cast<uint16_t>(data_len));
  PutU16(&out, 0);  // flags
  out.push_back(code);
  out.insert(out.end(), body, body + body_size);
  return out;
}

uint32_t BfeeGapCounter::Observe(uint16_t bfee_count) {
  if (!have_last_) {
    have_last_ = true;
    last_ = bfee_count;
    return 0;
  }
  const uint16_t step = static_cast<uint16_t>(bfee_count - last_);  // u16 wrap
  last_ = bfee_count;
  if (step == 0) {
    ++repeats_;
    return 0;
  }
  if (step > 0x8000) {
    ++resets_;
    return 0;
  }
  gaps_ += step - 1u;
  return step - 1u;
}

bool ReadBfeeCount(const std::vector<uint8_t>& body, uint16_t* bfee_count) {
  if (body.size() < 6) return false;
  *bfee_count = static_cast<uint16_t>(body[4] | (body[5] << 8));
  return true;
}

}  // namespace wsr::capture
