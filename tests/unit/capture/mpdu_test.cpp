#include <catch2/catch.hpp>

#include <string>

#include "wsr/capture/mpdu.hpp"
#include "wsr/capture/responder.hpp"

using namespace wsr::capture;

namespace {
std::vector<uint8_t> Hex(const std::string& s) {
  std::vector<uint8_t> out;
  for (std::size_t i = 0; i + 1 < s.size(); i += 2)
    out.push_back(static_cast<uint8_t>(std::stoi(s.substr(i, 2), nullptr, 16)));
  return out;
}
const wsr::csi::MacAddress kRequester{0x00, 0x21, 0x6a, 0x30, 0xd2, 0x3c};
const wsr::csi::MacAddress kResponder{0x00, 0x21, 0x6a, 0x53, 0x89, 0xd2};
}  // namespace

TEST_CASE("CRC-32: the standard check value") {
  const std::string s = "123456789";
  CHECK(Crc32(reinterpret_cast<const uint8_t*>(s.data()), s.size()) == 0xCBF43926u);
}

TEST_CASE("request MPDU: byte layout of the documented table and a known FCS") {
  const auto f = BuildRequestMpdu(kRequester, 2, 57);
  REQUIRE(f.size() == 57);
  // Header bytes per the table: FC 08 00, duration ff ff, addr1 = addr2 = magic, addr3 = requester,
  // seq 00 00, id big-endian.
  const auto header = Hex("0800ffff0016ea1234560016ea12345600216a30d23c000000000002");
  CHECK(std::vector<uint8_t>(f.begin(), f.begin() + 28) == header);
  // FCS computed independently with Python's zlib.crc32 over bytes 0..52 of this frame: 0x4fb191e3,
  // stored little-endian.
  CHECK(f[53] == 0xe3);
  CHECK(f[54] == 0x91);
  CHECK(f[55] == 0xb1);
  CHECK(f[56] == 0x4f);
  CHECK(FcsValid(f.data(), f.size()));
  auto bad = f;
  bad[30] ^= 0x01;
  CHECK_FALSE(FcsValid(bad.data(), bad.size()));
  CHECK_THROWS_AS(BuildRequestMpdu(kRequester, 2, 32), std::invalid_argument);

  const auto v = ParseMpdu(f.data(), f.size());
  REQUIRE(v);
  CHECK(v->frame_control == 0x0008);
  CHECK(v->addr1 == kMagicMac);
  CHECK(v->addr2 == kMagicMac);
  CHECK(v->addr3 == kRequester);
  CHECK(v->packet_id == 2);
  CHECK(v->fcs_ok);
}

TEST_CASE("reply MPDU: request + addr3 swap + pad byte + new FCS (L + 5)") {
  const auto req = BuildRequestMpdu(kRequester, 2, 57);
  const auto rep = BuildReplyMpdu(req.data(), req.size(), kResponder);
  REQUIRE(rep.size() == 62);
  CHECK(std::equal(req.begin(), req.begin() + 16, rep.begin()));
  CHECK(std::equal(kResponder.begin(), kResponder.end(), rep.begin() + 16));
  CHECK(std::equal(req.begin() + 22, req.end(), rep.begin() + 22));  // incl. the old FCS
  CHECK(rep[57] == 0x00);
  // zlib.crc32 over bytes 0..57 of this reply: 0x10f13062.
  CHECK(rep[58] == 0x62);
  CHECK(rep[59] == 0x30);
  CHECK(rep[60] == 0xf1);
  CHECK(rep[61] == 0x10);
  const auto v = ParseMpdu(rep.data(), rep.size());
  REQUIRE(v);
  CHECK(v->packet_id == 2);  // the id travels back unchanged
  CHECK(v->addr3 == kResponder);
  CHECK(v->fcs_ok);
}

TEST_CASE("ids are big-endian in the frame across the whole range") {
  for (uint32_t id : {2u, 0x01020304u, 0x7ffffffeu}) {
    const auto f = BuildRequestMpdu(kRequester, id, 33);
    CHECK(f[24] == (id >> 24));
    CHECK(f[27] == (id & 0xff));
    CHECK(ParseMpdu(f.data(), f.size())->packet_id == id);
  }
}

TEST_CASE("radiotap header for injection: 12 bytes, flags/rate/tx-flags present, NOACK") {
  const auto h = BuildInjectionRadiotap();
  REQUIRE(h.size() == 12);
  CHECK(h[2] == 12);
  CHECK(h[3] == 0);
  CHECK(h[4] == 0x06);   // bits 1 (flags) and 2 (rate)
  CHECK(h[5] == 0x80);   // bit 15 (TX flags)
  CHECK(h[8] == 0x00);   // no FCS in the injected frame
  CHECK(h[10] == 0x08);  // IEEE80211_RADIOTAP_F_TX_NOACK
}

TEST_CASE("responder rule: length, magic addr1, FCS") {
  const auto req = BuildRequestMpdu(kRequester, 77, 61);
  ResponderConfig cfg;
  cfg.my_length = 61;
  cfg.my_mac = kResponder;

  auto d = DecideReply(cfg, req.data(), req.size());
  REQUIRE(d.verdict == ResponderVerdict::kReply);
  CHECK(d.reply == BuildReplyMpdu(req.data(), req.size(), kResponder));

  const auto other = BuildRequestMpdu(kRequester, 78, 59);
  CHECK(DecideReply(cfg, other.data(), other.size()).verdict == ResponderVerdict::kWrongLength);
  // A reply to my request (61 + 5 = 66) never triggers me: no cascades.
  CHECK(DecideReply(cfg, d.reply.data(), d.reply.size()).verdict == ResponderVerdict::kWrongLength);

  auto corrupt = req;
  corrupt[40] ^= 0x80;
  CHECK(DecideReply(cfg, corrupt.data(), corrupt.size()).verdict == ResponderVerdict::kBadFcs);

  // Foreign frame of my length with a different addr1 and a good FCS.
  auto foreign = req;
  foreign[4] = 0x02;
  foreign.resize(foreign.size() - 4);
  AppendFcs(&foreign);
  CHECK(DecideReply(cfg, foreign.data(), foreign.size()).verdict == ResponderVerdict::kNotMagic);
  // ... which the WSR kernel's length-only rule answers.
  const auto kernel = KernelResponderConfig(61, kResponder);
  CHECK(DecideReply(kernel, foreign.data(), foreign.size()).verdict == ResponderVerdict::kReply);
  CHECK(DecideReply(kernel, corrupt.data(), corrupt.size()).verdict == ResponderVerdict::kBadFcs);

  cfg.require_data_fc = true;
  auto mgmt = req;
  mgmt[0] = 0x80;  // beacon
  mgmt.resize(mgmt.size() - 4);
  AppendFcs(&mgmt);
  CHECK(DecideReply(cfg, mgmt.data(), mgmt.size()).verdict == ResponderVerdict::kWrongFrameControl);
}
