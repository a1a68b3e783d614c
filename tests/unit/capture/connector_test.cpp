#include <catch2/catch.hpp>

#include <cstring>

#include "wsr/capture/connector.hpp"

using namespace wsr::capture;

namespace {
std::vector<uint8_t> Body(std::size_t n, uint8_t seed) {
  std::vector<uint8_t> b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<uint8_t>(seed + 7 * i);
  return b;
}
}  // namespace

TEST_CASE("connector datagram: layout is nlmsghdr + cn_msg + code + body") {
  const auto body = Body(230, 3);
  const auto d = BuildConnectorDatagram(kCodeCsi, body.data(), body.size());
  // The largest CSI message (3x3 WSR) is 16 + 20 + 1 + 38 + 552 = 627 bytes (docs/capture.md, "The netlink
  // connector"); here 16+20+1+230.
  REQUIRE(d.size() == 16 + 20 + 1 + 230);
  uint32_t nl_len, idx, val;
  uint16_t type, cn_len;
  std::memcpy(&nl_len, d.data(), 4);
  std::memcpy(&type, d.data() + 4, 2);
  std::memcpy(&idx, d.data() + 16, 4);
  std::memcpy(&val, d.data() + 20, 4);
  std::memcpy(&cn_len, d.data() + 32, 2);
  CHECK(nl_len == d.size());
  CHECK(type == 3);  // NLMSG_DONE
  CHECK(idx == 26);
  CHECK(val == 1);
  CHECK(cn_len == 231);
  CHECK(d[36] == 0xBB);

  const auto r = ParseConnectorDatagram(d.data(), d.size());
  REQUIRE(r.problems.empty());
  REQUIRE(r.messages.size() == 1);
  CHECK(r.messages[0].code == 0xBB);
  CHECK(r.messages[0].body == body);
}

TEST_CASE("connector datagram: several nlmsgs in one datagram, 4-byte aligned") {
  const auto b1 = Body(5, 1), b2 = Body(64, 2);  // 16+20+6 = 42 -> padded to 44
  auto d = BuildConnectorDatagram(kCodeRxMpdu, b1.data(), b1.size());
  d.resize((d.size() + 3) & ~std::size_t{3}, 0);
  const auto d2 = BuildConnectorDatagram(kCodeCsi, b2.data(), b2.size());
  d.insert(d.end(), d2.begin(), d2.end());
  const auto r = ParseConnectorDatagram(d.data(), d.size());
  REQUIRE(r.problems.empty());
  REQUIRE(r.messages.size() == 2);
  CHECK(r.messages[0].code == 0xC1);
  CHECK(r.messages[0].body == b1);
  CHECK(r.messages[1].body == b2);
}

TEST_CASE("connector datagram: every malformation is named and nothing is emitted") {
  const auto body = Body(40, 9);
  const auto good = BuildConnectorDatagram(kCodeCsi, body.data(), body.size());
  auto expect = [](const std::vector<uint8_t>& d, DatagramError e, const ConnectorId& id = {}) {
    const auto r = ParseConnectorDatagram(d.data(), d.size(), id);
    CHECK(r.messages.empty());
    REQUIRE(r.problems.size() == 1);
    CHECK(r.problems[0].error == e);
    CHECK(!r.problems[0].detail.empty());
  };
  expect(std::vector<uint8_t>(good.begin(), good.begin() + 10), DatagramError::kTruncatedHeader);
  {  // nlmsg_len says more than was received (a truncated datagram)
    auto d = std::vector<uint8_t>(good.begin(), good.end() - 3);
    expect(d, DatagramError::kBadNlmsgLen);
  }
  {  // nlmsg_len smaller than the header
    auto d = good;
    const uint32_t bad = 8;
    std::memcpy(d.data(), &bad, 4);
    expect(d, DatagramError::kBadNlmsgLen);
  }
  {
    auto d = good;
    d[4] = 2;  // NLMSG_ERROR
    expect(d, DatagramError::kNetlinkError);
  }
  {
    auto d = good;
    d[4] = 0x10;
    expect(d, DatagramError::kUnexpectedType);
  }
  {  // message holding only 10 bytes after the nlmsghdr
    std::vector<uint8_t> d(good.begin(), good.begin() + 26);
    const uint32_t len = 26;
    std::memcpy(d.data(), &len, 4);
    expect(d, DatagramError::kTruncatedCnMsg);
  }
  expect(good, DatagramError::kWrongConnectorId, ConnectorId{11, 1});
  {
    auto d = good;
    d[32] = static_cast<uint8_t>(d[32] + 1);  // cn_msg.len one more than carried
    expect(d, DatagramError::kBadCnLen);
  }
  {
    const auto d = BuildConnectorDatagram(kCodeCsi, nullptr, 0);
    auto e = d;
    e.pop_back();  // drop the code byte: nlmsg_len and cn_len both become "no data"
    const uint32_t len = 36;
    std::memcpy(e.data(), &len, 4);
    e[32] = 0;
    e[33] = 0;
    expect(e, DatagramError::kEmptyPayload);
  }
}

TEST_CASE("bfee gap counter: u16 wrap, repeats and resets") {
  BfeeGapCounter c;
  CHECK(c.Observe(65530) == 0);
  CHECK(c.Observe(65531) == 0);
  CHECK(c.Observe(65534) == 2);  // 65532, 65533 missing
  CHECK(c.Observe(1) == 2);      // 65535, 0 missing across the wrap
  CHECK(c.Observe(1) == 0);
  CHECK(c.repeats() == 1);
  CHECK(c.Observe(30000) == 29998);  // forward step < 2^15: counted as loss
  CHECK(c.Observe(100) == 0);        // backward (step 35636 > 2^15): a driver reload, not 35 k lost
  CHECK(c.resets() == 1);
  CHECK(c.gaps() == 2 + 2 + 29998);
}

TEST_CASE("connector datagram: random and bit-flipped datagrams never crash or over-read") {
  // Deterministic LCG so that a failure reproduces.
  uint64_t x = 12345;
  auto next = [&x] { return x = x * 6364136223846793005ULL + 1442695040888963407ULL; };
  const auto body = Body(230, 5);
  const auto good = BuildConnectorDatagram(kCodeCsi, body.data(), body.size());
  std::size_t parsed_ok = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<uint8_t> d;
    if (i % 2 == 0) {
      d.resize(next() % 700);
      for (auto& b : d) b = static_cast<uint8_t>(next() >> 32);
    } else {
      d = good;
      const int flips = 1 + static_cast<int>(next() % 4);
      for (int k = 0; k < flips; ++k) d[next() % d.size()] ^= static_cast<uint8_t>(1u << (next() % 8));
      if (next() % 3 == 0) d.resize(next() % d.size());
    }
    const auto r = ParseConnectorDatagram(d.data(), d.size());
    for (const auto& m : r.messages) {
      CHECK(m.body.size() + 1 + kNlMsgHdrBytes + kCnMsgBytes <= d.size());
      ++parsed_ok;
    }
    for (const auto& p : r.problems) CHECK(p.offset < d.size());
  }
  // Flips in the body or in fields that are not checked (seq, pid, flags) still parse.
  CHECK(parsed_ok > 0);
}
