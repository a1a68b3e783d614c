#include "wsr/capture/mpdu.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace wsr::capture {
namespace {

std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

csi::MacAddress MacAt(const uint8_t* p) {
  csi::MacAddress m;
  std::copy(p, p + 6, m.begin());
  return m;
}

}  // namespace

uint32_t Crc32(const uint8_t* data, std::size_t size) {
  static const std::array<uint32_t, 256> kTable = MakeCrcTable();
  uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = kTable[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

void AppendFcs(std::vector<uint8_t>* frame) {
  const uint32_t crc = Crc32(frame->data(), frame->size());
  for (int i = 0; i < 4; ++i) frame->push_back(static_cast<uint8_t>(crc >> (8 * i)));
}

bool FcsValid(const uint8_t* frame, std::size_t size) {
  if (size < kFcsBytes) return false;
  const uint32_t crc = Crc32(frame, size - kFcsBytes);
  const uint8_t* f = frame + size - kFcsBytes;
  const uint32_t got = f[0] | (f[1] << 8) | (f[2] << 16) | (static_cast<uint32_t>(f[3]) << 24);
  return crc == got;
}

std::vector<uint8_t> BuildRequestMpdu(const csi::MacAddress& requester, uint32_t packet_id, std::size_t length) {
  if (length < kMinRequestLength) {
    throw std::invalid_argument("request length " + std::to_string(length) + " is below the minimum " +
                                std::to_string(kMinRequestLength));
  }
  std::vector<uint8_t> f;
  f.reserve(length);
  f.push_back(0x08);  // FC: data, subtype 0, no DS bits
  f.push_back(0x00);
  f.push_back(0xff);  // duration, as the reference injector
  f.push_back(0xff);
  f.insert(f.end(), kMagicMac.begin(), kMagicMac.end());
  f.insert(f.end(), kMagicMac.begin(), kMagicMac.end());
  f.insert(f.end(), requester.begin(), requester.end());
  f.push_back(0x00);  // seq/ctrl
  f.push_back(0x00);
  for (int i = 3; i >= 0; --i) f.push_back(static_cast<uint8_t>(packet_id >> (8 * i)));
  // Filler: 16-bit Fibonacci LFSR (taps 16,14,13,11), never all-zero.
  uint16_t lfsr = static_cast<uint16_t>(packet_id ^ (packet_id >> 16) ^ 0xACE1u);
  if (lfsr == 0) lfsr = 0xACE1u;
  while (f.size() < length - kFcsBytes) {
    const uint16_t bit = ((lfsr >> 0) ^ (lfsr >> 2) ^ (lfsr >> 3) ^ (lfsr >> 5)) & 1u;
    lfsr = static_cast<uint16_t>((lfsr >> 1) | (bit << 15));
    f.push_back(static_cast<uint8_t>(lfsr));
  }
  AppendFcs(&f);
  return f;
}

std::vector<uint8_t> BuildReplyMpdu(const uint8_t* request, std::size_t size, const csi::MacAddress& responder) {
  std::vector<uint8_t> r(request, request + size);
  if (r.size() >= kAddr3Offset + 6) std::copy(responder.begin(), responder.end(), r.begin() + kAddr3Offset);
  r.push_back(0x00);  // the driver's extra byte
  AppendFcs(&r);
  return r;
}

std::optional<MpduView> ParseMpdu(const uint8_t* frame, std::size_t size) {
  if (size < kIdOffset + 4 + kFcsBytes) return std::nullopt;
  MpduView v;
  v.length = size;
  v.frame_control = static_cast<uint16_t>(frame[0] | (frame[1] << 8));
  v.addr1 = MacAt(frame + kAddr1Offset);
  v.addr2 = MacAt(frame + kAddr2Offset);
  v.addr3 = MacAt(frame + kAddr3Offset);
  const uint8_t* id = frame + kIdOffset;
  v.packet_id = (static_cast<uint32_t>(id[0]) << 24) | (id[1] << 16) | (id[2] << 8) | id[3];
  v.fcs_ok = FcsValid(frame, size);
  return v;
}

std::vector<uint8_t> BuildInjectionRadiotap(uint8_t rate_500kbps) {
  // it_version 0, it_pad 0, it_len 12, it_present = FLAGS(1) | RATE(2) | TX_FLAGS(15).
  const uint32_t present = (1u << 1) | (1u << 2) | (1u << 15);
  std::vector<uint8_t> h = {0x00, 0x00, 12, 0x00};
  for (int i = 0; i < 4; ++i) h.push_back(static_cast<uint8_t>(present >> (8 * i)));
  h.push_back(0x00);          // flags: frame carries no FCS (the hardware appends it)
  h.push_back(rate_500kbps);  // rate in 500 kb/s units
  h.push_back(0x08);          // TX flags (u16, 2-aligned at offset 10): IEEE80211_RADIOTAP_F_TX_NOACK
  h.push_back(0x00);
  return h;
}

}  // namespace wsr::capture
