// .dat framing: every kind of damage is reported with its offset and counted; reading goes on.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cstdio>

#include "wsr/core/error.hpp"
#include "wsr/csi/dat_io.hpp"

namespace {

wsr::csi::CsiRecord MakeRecord(uint32_t id, int nrx = 3, int ntx = 1) {
  wsr::csi::CsiRecord r;
  r.format = wsr::csi::RecordFormat::kWsr;
  r.nrx = static_cast<uint8_t>(nrx);
  r.ntx = static_cast<uint8_t>(ntx);
  r.packet_id = id;
  r.host_time_sec = 1624839918;
  r.host_time_usec = id * 100;
  r.mac = {0x00, 0x21, 0x6A, 0x30, 0xD2, 0x3C};
  r.iq.resize(static_cast<std::size_t>(2 * 30 * nrx * ntx));
  for (std::size_t m = 0; m < r.iq.size(); ++m) r.iq[m] = static_cast<int8_t>((m * 37 + id) % 256 - 128);
  return r;
}

std::vector<uint8_t> Concat(const std::vector<std::vector<uint8_t>>& parts) {
  std::vector<uint8_t> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

}  // namespace

TEST_CASE("Records of every size up to 3x3 round trip, stock and WSR") {
  for (auto fmt : {wsr::csi::RecordFormat::kStock, wsr::csi::RecordFormat::kWsr}) {
    for (auto [nrx, ntx] : {std::pair{1, 1}, {2, 1}, {3, 1}, {2, 2}, {3, 2}, {3, 3}}) {
      wsr::csi::CsiRecord r = MakeRecord(7, nrx, ntx);
      r.format = fmt;
      if (fmt == wsr::csi::RecordFormat::kStock) {
        r.host_time_sec = r.host_time_usec = r.packet_id = 0;
        r.mac = {};
      }
      const auto bytes = wsr::csi::EncodeDatRecord(r);
      // Length field = 1 + header + payload (table in docs/capture.md, "The .dat framing").
      const std::size_t header = fmt == wsr::csi::RecordFormat::kWsr ? 38 : 20;
      CHECK(((bytes[0] << 8) | bytes[1]) == static_cast<int>(1 + header + wsr::csi::CsiPayloadBytes(nrx * ntx)));
      const auto back = wsr::csi::ParseDat(bytes.data(), bytes.size());
      REQUIRE(back.records.size() == 1);
      CHECK(back.records[0].iq == r.iq);
      CHECK(back.records[0].format == fmt);
      CHECK(wsr::csi::EncodeDatRecord(back.records[0]) == bytes);
    }
  }
}

TEST_CASE("A torn last record is reported with its offset and the rest is kept") {
  auto a = wsr::csi::EncodeDatRecord(MakeRecord(1));
  auto b = wsr::csi::EncodeDatRecord(MakeRecord(2));
  auto bytes = Concat({a, b});
  bytes.resize(a.size() + 150);  // 150 of b's 233 bytes survive
  const auto log = wsr::csi::ParseDat(bytes.data(), bytes.size());
  REQUIRE(log.records.size() == 1);
  CHECK(log.records[0].packet_id == 1);
  CHECK(log.stats.torn_tail == 1);
  REQUIRE(log.issues.size() == 1);
  CHECK(log.issues[0].kind == wsr::csi::DatIssueKind::kTornTail);
  CHECK(log.issues[0].offset == a.size());
}

TEST_CASE("Zero padding is skipped and counted, including between records") {
  auto a = wsr::csi::EncodeDatRecord(MakeRecord(1));
  auto b = wsr::csi::EncodeDatRecord(MakeRecord(2));
  std::vector<uint8_t> zeros(64, 0);
  auto bytes = Concat({a, zeros, b, zeros});
  const auto log = wsr::csi::ParseDat(bytes.data(), bytes.size());
  REQUIRE(log.records.size() == 2);
  CHECK(log.records[1].packet_id == 2);
  CHECK(log.stats.zero_padding_bytes == 128);
  CHECK(log.stats.torn_tail == 0);
}

TEST_CASE("Unknown codes are skipped and a bad len is reported, then reading resyncs") {
  auto a = wsr::csi::EncodeDatRecord(MakeRecord(1));
  std::vector<uint8_t> mpdu = {0x00, 0x05, 0xC1, 1, 2, 3, 4};  // an 0xC1 connector message
  auto bad = wsr::csi::EncodeDatRecord(MakeRecord(2));
  bad[2 + 1 + 16] = 0x10;  // len field says 16, disagrees with 3x1
  auto c = wsr::csi::EncodeDatRecord(MakeRecord(3));
  auto bytes = Concat({a, mpdu, bad, c});
  const auto log = wsr::csi::ParseDat(bytes.data(), bytes.size());
  REQUIRE(log.records.size() == 2);
  CHECK(log.records[0].packet_id == 1);
  CHECK(log.records[1].packet_id == 3);
  CHECK(log.stats.unknown_code == 1);
  CHECK(log.stats.bad_record == 1);
  bool found = false;
  for (const auto& issue : log.issues) {
    if (issue.kind == wsr::csi::DatIssueKind::kBadRecord) {
      found = true;
      CHECK(issue.offset == a.size() + mpdu.size());
      CHECK(issue.message.find("len") != std::string::npos);
    }
  }
  CHECK(found);
}

TEST_CASE("An impossible length field is reported and the next record is found") {
  auto a = wsr::csi::EncodeDatRecord(MakeRecord(1));
  std::vector<uint8_t> garbage = {0xFF, 0xF0, 0x12, 0x34, 0x56};
  auto c = wsr::csi::EncodeDatRecord(MakeRecord(3));
  auto bytes = Concat({a, garbage, c});
  const auto log = wsr::csi::ParseDat(bytes.data(), bytes.size());
  REQUIRE(log.records.size() == 2);
  CHECK(log.records[1].packet_id == 3);
  CHECK(log.stats.bad_length == 1);
}

TEST_CASE("The stream parser gives the same records whatever the chunking") {
  std::vector<std::vector<uint8_t>> parts;
  for (uint32_t id = 1; id <= 20; ++id) parts.push_back(wsr::csi::EncodeDatRecord(MakeRecord(id)));
  const auto bytes = Concat(parts);
  for (std::size_t chunk : {1u, 7u, 233u, 1000u}) {
    wsr::csi::DatStreamParser parser;
    std::vector<wsr::csi::CsiRecord> got;
    for (std::size_t off = 0; off < bytes.size(); off += chunk) {
      parser.Feed(bytes.data() + off, std::min(chunk, bytes.size() - off));
      auto r = parser.TakeRecords();
      got.insert(got.end(), r.begin(), r.end());
    }
    parser.Finish();
    REQUIRE(got.size() == 20);
    CHECK(got.back().packet_id == 20);
    CHECK(parser.TakeIssues().empty());
  }
}

TEST_CASE("DatWriter writes records that read back, and a missing file is a named error") {
  char path[] = "/tmp/wsr_dat_writer_XXXXXX";
  const int fd = mkstemp(path);
  REQUIRE(fd >= 0);
  close(fd);
  {
    wsr::csi::DatWriter w(path);
    for (uint32_t id = 1; id <= 5; ++id) w.Write(MakeRecord(id));
    w.Flush();
    CHECK(w.bytes_written() == 5 * 233);
  }
  const auto log = wsr::csi::ReadDatFile(path);
  CHECK(log.records.size() == 5);
  std::remove(path);
  CHECK_THROWS_AS(wsr::csi::ReadDatFile("/nonexistent/x.dat"), wsr::InputError);
  CHECK_THROWS_WITH(wsr::csi::ReadDatFile("/nonexistent/x.dat"), Catch::Contains("/nonexistent/x.dat"));
}
