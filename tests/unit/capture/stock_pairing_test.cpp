#include <catch2/catch.hpp>

#include "wsr/capture/connector.hpp"
#include "wsr/capture/mpdu.hpp"
#include "wsr/capture/stock_pairing.hpp"

using namespace wsr::capture;

namespace {
const wsr::csi::MacAddress kPeer{0x00, 0x21, 0x6a, 0x53, 0x89, 0xd2};
const wsr::csi::MacAddress kOther{0x00, 0x21, 0x6a, 0x53, 0x89, 0xe3};

wsr::csi::CsiRecord StockRecord(uint16_t bfee) {
  wsr::csi::CsiRecord r;
  r.format = wsr::csi::RecordFormat::kStock;
  r.timestamp_low_us = 123456 + bfee;
  r.bfee_count = bfee;
  r.nrx = 3;
  r.ntx = 1;
  r.rssi_a_db = 40;
  r.agc_db = 30;
  r.antenna_sel = 36;
  r.rate_flags = 0x101;
  r.iq.resize(2 * 30 * 3);
  for (std::size_t i = 0; i < r.iq.size(); ++i) r.iq[i] = static_cast<int8_t>((i * 37 + bfee) % 200 - 100);
  return r;
}
ConnectorMessage Csi(uint16_t bfee, int64_t t_ns) {
  ConnectorMessage m;
  m.code = kCodeCsi;
  m.body = wsr::csi::EncodeRecordBody(StockRecord(bfee));
  m.host_realtime_ns = t_ns;
  return m;
}
ConnectorMessage Mpdu(const std::vector<uint8_t>& frame) {
  ConnectorMessage m;
  m.code = kCodeRxMpdu;
  m.body = frame;
  return m;
}
}  // namespace

TEST_CASE("stock mode: a 0xBB takes the MAC and id of the preceding good 0xC1") {
  StockModePairer p;
  const auto reply = BuildReplyMpdu(BuildRequestMpdu(kOther, 1000, 57).data(), 57, kPeer);
  CHECK_FALSE(p.Feed(Mpdu(reply)));
  const int64_t t = 1624839918625254000LL;
  const auto out = p.Feed(Csi(7, t));
  REQUIRE(out);
  REQUIRE(out->body.size() == 38 + 192);
  const auto d = wsr::csi::DecodeRecordBody(out->body.data(), out->body.size());
  REQUIRE(d.record);
  CHECK(d.record->format == wsr::csi::RecordFormat::kWsr);
  CHECK(d.record->mac == kPeer);
  CHECK(d.record->packet_id == 1000);
  CHECK(d.record->host_time_sec == 1624839918u);
  CHECK(d.record->host_time_usec == 625254u);
  // Everything from the stock record is kept bit for bit.
  const auto s = StockRecord(7);
  CHECK(d.record->iq == s.iq);
  CHECK(d.record->bfee_count == 7);
  CHECK(d.record->timestamp_low_us == s.timestamp_low_us);
  CHECK(p.last_frame()->length == 62);
}

TEST_CASE("stock mode: bad-FCS MPDUs never label, repeats and orphans are dropped") {
  StockModePairer p;
  CHECK_FALSE(p.Feed(Csi(1, 0)));  // nothing before it
  CHECK(p.stats().csi_no_mpdu == 1);

  const auto a = BuildRequestMpdu(kPeer, 5, 59);
  p.Feed(Mpdu(a));
  REQUIRE(p.Feed(Csi(2, 0)));
  // A CSI whose own MPDU failed its CRC: the 0xC1 is sent but ignored; the 0xBB would repeat (peer, 5).
  auto bad = BuildRequestMpdu(kPeer, 6, 59);
  bad[33] ^= 0x10;
  p.Feed(Mpdu(bad));
  CHECK_FALSE(p.Feed(Csi(3, 0)));
  CHECK(p.stats().mpdus_bad == 1);
  CHECK(p.stats().csi_repeat == 1);

  p.Feed(Mpdu(BuildRequestMpdu(kPeer, 7, 59)));
  const auto out = p.Feed(Csi(4, 0));
  REQUIRE(out);
  CHECK(wsr::csi::DecodeRecordBody(out->body.data(), out->body.size()).record->packet_id == 7);

  ConnectorMessage junk;
  junk.code = kCodeCsi;
  junk.body.assign(100, 0);
  CHECK_FALSE(p.Feed(junk));
  CHECK(p.stats().csi_invalid == 1);
  CHECK(p.stats().csi_out == 2);
}

TEST_CASE("stock mode: WSR-extended bodies pass unchanged, repeats still dropped") {
  StockModePairer p;
  wsr::csi::CsiRecord r = StockRecord(9);
  r.format = wsr::csi::RecordFormat::kWsr;
  r.mac = kPeer;
  r.packet_id = 42;
  ConnectorMessage m;
  m.code = kCodeCsi;
  m.body = wsr::csi::EncodeRecordBody(r);
  const auto out = p.Feed(m);
  REQUIRE(out);
  CHECK(out->body == m.body);
  CHECK_FALSE(p.Feed(m));  // duplicated frame on air: same (MAC, id)
  CHECK(p.stats().csi_already_wsr == 2);
}

TEST_CASE("frame roles for the sidecar") {
  FrameContext f;
  f.addr1 = kMagicMac;
  f.length = 57;
  CHECK(std::string(ClassifyFrame(f, 57, false)) == "request");
  CHECK(std::string(ClassifyFrame(f, 61, false)) == "overheard_request");
  f.length = 62;
  CHECK(std::string(ClassifyFrame(f, 59, true)) == "reply");
  CHECK(std::string(ClassifyFrame(f, 61, false)) == "overheard_reply");
  f.addr1 = kPeer;
  CHECK(std::string(ClassifyFrame(f, 57, false)) == "foreign");
}
