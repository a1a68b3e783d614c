// .dat framing: every kind of damage is reported with its offset and counted; reading goes on.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <tuple>
#include <vector>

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

namespace {

// Everything a parse yields, in a comparable form.
struct ParseOutcome {
  std::vector<std::vector<uint8_t>> records;  // re-encoded
  std::vector<std::pair<std::size_t, std::size_t>> spans, frames;
  std::vector<std::tuple<std::size_t, int, std::string>> issues;
  std::vector<std::size_t> stats;
  bool operator==(const ParseOutcome& o) const {
    return records == o.records && spans == o.spans && frames == o.frames && issues == o.issues && stats == o.stats;
  }
};

// Feeds 'bytes' in the given chunk sizes (cycled), taking results after every Feed.
ParseOutcome ParseChunked(const std::vector<uint8_t>& bytes, const std::vector<std::size_t>& chunks) {
  wsr::csi::DatStreamParser parser;
  ParseOutcome out;
  const auto take = [&] {
    for (const auto& r : parser.TakeRecords()) out.records.push_back(wsr::csi::EncodeDatRecord(r));
    for (const auto& s : parser.TakeSpans()) out.spans.emplace_back(s.offset, s.size);
    for (const auto& s : parser.TakeFrames()) out.frames.emplace_back(s.offset, s.size);
    for (const auto& i : parser.TakeIssues()) out.issues.emplace_back(i.offset, static_cast<int>(i.kind), i.message);
  };
  std::size_t off = 0;
  for (std::size_t k = 0; off < bytes.size(); ++k) {
    const std::size_t n = std::min(chunks[k % chunks.size()], bytes.size() - off);
    parser.Feed(bytes.data() + off, n);
    take();
    off += n;
  }
  parser.Finish();
  take();
  const auto& s = parser.stats();
  out.stats = {s.records_ok,   s.torn_tail,  s.zero_padding_bytes, s.bad_length,
               s.unknown_code, s.bad_record, s.stock_records,      s.wsr_records};
  return out;
}

std::vector<uint8_t> RandomLog(std::mt19937& rng) {
  std::vector<uint8_t> out;
  const int n = std::uniform_int_distribution<int>(0, 10)(rng);
  for (int i = 0; i < n; ++i) {
    const int what = std::uniform_int_distribution<int>(0, 9)(rng);
    if (what == 0) {  // zero padding, odd or even
      out.insert(out.end(), std::uniform_int_distribution<std::size_t>(1, 9)(rng), 0);
    } else if (what == 1) {  // a record of another code
      std::vector<uint8_t> body(std::uniform_int_distribution<std::size_t>(0, 60)(rng));
      for (auto& b : body) b = static_cast<uint8_t>(rng());
      out.push_back(static_cast<uint8_t>((body.size() + 1) >> 8));
      out.push_back(static_cast<uint8_t>(body.size() + 1));
      out.push_back(0xC1);
      out.insert(out.end(), body.begin(), body.end());
    } else {
      static const std::pair<int, int> kShapes[] = {{1, 1}, {2, 1}, {3, 1}, {2, 2}, {3, 2}, {3, 3}};
      const auto [nrx, ntx] = kShapes[std::uniform_int_distribution<int>(0, 5)(rng)];
      wsr::csi::CsiRecord r = MakeRecord(static_cast<uint32_t>(rng() % 100000), nrx, ntx);
      if (rng() % 3 == 0) {
        r.format = wsr::csi::RecordFormat::kStock;
        r.host_time_sec = r.host_time_usec = r.packet_id = 0;
        r.mac = {};
      }
      const auto bytes = wsr::csi::EncodeDatRecord(r);
      out.insert(out.end(), bytes.begin(), bytes.end());
    }
  }
  return out;
}

}  // namespace

TEST_CASE("Property: the stream parser's records, issues and counts do not depend on the chunking") {
  std::mt19937 rng(20261217);
  int differing = 0;
  for (int c = 0; c < 3000; ++c) {
    std::vector<uint8_t> bytes;
    const int kind = c % 3;
    if (kind == 0) {  // a valid log (zero padding and other codes included)
      bytes = RandomLog(rng);
    } else if (kind == 1) {  // a valid log, damaged: bit flips, garbage inserted, a length field hit, cut
      bytes = RandomLog(rng);
      const int damages = std::uniform_int_distribution<int>(1, 4)(rng);
      for (int d = 0; d < damages && !bytes.empty(); ++d) {
        const std::size_t at = rng() % bytes.size();
        switch (rng() % 4) {
          case 0:
            bytes[at] ^= static_cast<uint8_t>(1u << (rng() % 8));
            break;
          case 1: {
            std::vector<uint8_t> junk(std::uniform_int_distribution<std::size_t>(1, 40)(rng));
            for (auto& b : junk) b = static_cast<uint8_t>(rng());
            bytes.insert(bytes.begin() + static_cast<long>(at), junk.begin(), junk.end());
            break;
          }
          case 2:
            bytes[at] = static_cast<uint8_t>(rng());
            break;
          default:
            bytes.resize(at);
        }
      }
    } else {  // garbage, with a valid record's header or whole record dropped in now and then
      bytes.resize(std::uniform_int_distribution<std::size_t>(0, 1500)(rng));
      for (auto& b : bytes) b = static_cast<uint8_t>(rng() % 4 == 0 ? 0 : rng());
      const auto rec = wsr::csi::EncodeDatRecord(MakeRecord(static_cast<uint32_t>(c)));
      for (int k = 0; k < 3 && !bytes.empty(); ++k) {
        const std::size_t at = rng() % bytes.size();
        const std::size_t len = rng() % 2 ? 3 : rec.size();
        bytes.insert(bytes.begin() + static_cast<long>(at), rec.begin(), rec.begin() + static_cast<long>(len));
      }
    }
    const ParseOutcome whole = ParseChunked(bytes, {std::max<std::size_t>(bytes.size(), 1)});
    std::vector<std::size_t> random_chunks(16);
    for (auto& s : random_chunks) s = std::uniform_int_distribution<std::size_t>(1, 300)(rng);
    for (const auto& chunks : {std::vector<std::size_t>{1}, random_chunks}) {
      const ParseOutcome part = ParseChunked(bytes, chunks);
      if (!(part == whole) && ++differing <= 3) {
        INFO("case " << c << " (kind " << kind << ", " << bytes.size() << " bytes), chunks from " << chunks[0]
                     << ": records " << part.records.size() << " vs " << whole.records.size() << ", issues "
                     << part.issues.size() << " vs " << whole.issues.size());
        CHECK(part.records == whole.records);
        CHECK(part.spans == whole.spans);
        CHECK(part.frames == whole.frames);
        CHECK(part.stats == whole.stats);
        CHECK(part.issues == whole.issues);
      }
    }
  }
  CHECK(differing == 0);  // of 6000 chunked parses (3000 inputs, 1-byte and random chunks)
}
