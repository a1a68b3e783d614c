#include "wsr/capture/stock_pairing.hpp"

#include <algorithm>

#include "wsr/capture/connector.hpp"

namespace wsr::capture {
namespace {

void PutLe32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}

// 0 = invalid, else the header size (20 or 38) implied by the body size and its 'len' field.
std::size_t HeaderSize(const std::vector<uint8_t>& body) {
  if (body.size() < csi::kStockHeaderBytes) return 0;
  const int nrx = body[8], ntx = body[9];
  const std::size_t len = body[16] | (body[17] << 8);
  if (nrx < 1 || nrx > 3 || ntx < 1 || ntx > 3 || len != csi::CsiPayloadBytes(nrx * ntx)) return 0;
  if (body.size() == csi::kStockHeaderBytes + len) return csi::kStockHeaderBytes;
  if (body.size() == csi::kWsrHeaderBytes + len) return csi::kWsrHeaderBytes;
  return 0;
}

}  // namespace

std::vector<uint8_t> ExtendStockBody(const std::vector<uint8_t>& stock_body, int64_t realtime_ns,
                                     const csi::MacAddress& mac, uint32_t packet_id) {
  std::vector<uint8_t> out(stock_body.begin(), stock_body.begin() + csi::kStockHeaderBytes);
  const int64_t sec = realtime_ns / 1'000'000'000;
  const int64_t usec = (realtime_ns % 1'000'000'000) / 1000;
  PutLe32(&out, static_cast<uint32_t>(sec));
  PutLe32(&out, static_cast<uint32_t>(usec));
  out.insert(out.end(), mac.begin(), mac.end());
  PutLe32(&out, packet_id);
  out.insert(out.end(), stock_body.begin() + csi::kStockHeaderBytes, stock_body.end());
  return out;
}

const char* ClassifyFrame(const FrameContext& frame, uint32_t my_ack_len, bool i_am_requester) {
  if (frame.addr1 != kMagicMac) return "foreign";
  if (frame.length % 2 == 1) return frame.length == my_ack_len ? "request" : "overheard_request";
  return i_am_requester ? "reply" : "overheard_reply";
}

std::optional<ConnectorMessage> StockModePairer::Feed(const ConnectorMessage& msg) {
  if (msg.code == kCodeRxMpdu) {
    ++stats_.mpdus;
    const auto view = ParseMpdu(msg.body.data(), msg.body.size());
    // The 0xC1 is sent before the driver's CRC check: only a good FCS may label a record.
    if (!view || !view->fcs_ok) {
      ++stats_.mpdus_bad;
      return std::nullopt;
    }
    last_frame_ = FrameContext{view->length, view->addr1, view->addr3, view->packet_id};
    return std::nullopt;
  }
  if (msg.code != kCodeCsi) return std::nullopt;
  ++stats_.csi_in;
  const std::size_t header = HeaderSize(msg.body);
  if (header == 0) {
    ++stats_.csi_invalid;
    return std::nullopt;
  }
  ConnectorMessage out = msg;
  csi::MacAddress mac{};
  uint32_t id = 0;
  if (header == csi::kWsrHeaderBytes) {
    ++stats_.csi_already_wsr;
    std::copy(msg.body.begin() + 28, msg.body.begin() + 34, mac.begin());
    id = msg.body[34] | (msg.body[35] << 8) | (msg.body[36] << 16) | (static_cast<uint32_t>(msg.body[37]) << 24);
  } else {
    if (!last_frame_) {
      ++stats_.csi_no_mpdu;
      return std::nullopt;
    }
    mac = last_frame_->addr3;
    id = last_frame_->packet_id;
    out.body = ExtendStockBody(msg.body, msg.host_realtime_ns, mac, id);
  }
  if (have_emitted_ && mac == last_mac_ && id == last_id_) {
    ++stats_.csi_repeat;
    return std::nullopt;
  }
  have_emitted_ = true;
  last_mac_ = mac;
  last_id_ = id;
  ++stats_.csi_out;
  return out;
}

}  // namespace wsr::capture
