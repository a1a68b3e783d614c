#include <catch2/catch.hpp>

#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "wsr/capture/dat_logger.hpp"

using namespace wsr::capture;

namespace {
std::string TempDir() {
  char tmpl[] = "/tmp/wsr_cap_logger_XXXXXX";
  return std::string(::mkdtemp(tmpl));
}
std::vector<uint8_t> Body(uint16_t bfee) {
  wsr::csi::CsiRecord r;
  r.format = wsr::csi::RecordFormat::kWsr;
  r.bfee_count = bfee;
  r.nrx = 1;
  r.ntx = 1;
  r.packet_id = bfee;
  r.iq.assign(60, static_cast<int8_t>(bfee));
  return wsr::csi::EncodeRecordBody(r);
}
}  // namespace

TEST_CASE("rotation policy: size and time, never an empty part") {
  RotationPolicy size{1000, 0};
  CHECK_FALSE(ShouldRotate(size, 0, 0, 0, 5000));
  CHECK_FALSE(ShouldRotate(size, 900, 0, 0, 100));
  CHECK(ShouldRotate(size, 901, 0, 0, 100));
  RotationPolicy time{0, 60'000'000'000};
  CHECK_FALSE(ShouldRotate(time, 10, 0, 59'999'999'999, 100));
  CHECK(ShouldRotate(time, 10, 0, 60'000'000'000, 100));
  CHECK_FALSE(ShouldRotate(RotationPolicy{}, 1u << 30, 0, INT64_MAX / 2, 100));
  CHECK(DatPartName("csi_a", 3, true) == "csi_a-0003.dat");
  CHECK(DatPartName("csi_a", 0, false) == "csi_a.dat");
}

TEST_CASE("rotating logger: parts hold whole records that read back exactly, sidecar is JSON lines") {
  const std::string dir = TempDir();
  const std::size_t rec = 2 + 1 + Body(0).size();  // 111 + 2 for a 1x1 WSR record
  REQUIRE(rec == 113);
  std::vector<std::vector<uint8_t>> bodies;
  {
    RotatingDatLogger log(dir, "csi_t", RotationPolicy{3 * rec, 0}, true);
    for (uint16_t i = 0; i < 10; ++i) {
      bodies.push_back(Body(i));
      SidecarEntry side;
      side.role = "reply";
      side.frame_length = 62;
      side.packet_id = i;
      log.Write(0xBB, bodies.back(), 1000 + i, 2000 + i, &side);
    }
    SidecarEntry ev;
    ev.event = "overrun";
    ev.overruns = 3;
    log.WriteEvent(ev);
    CHECK(log.files().size() == 4);  // 3 + 3 + 3 + 1
  }
  std::vector<uint8_t> all;
  for (int part = 0; part < 4; ++part) {
    const auto r = wsr::csi::ReadDatFile(dir + "/" + DatPartName("csi_t", part, true));
    CHECK(r.issues.empty());
    CHECK(r.records.size() == (part < 3 ? 3u : 1u));
    for (const auto& record : r.records) {
      CHECK(wsr::csi::EncodeRecordBody(record) == bodies[record.bfee_count]);
    }
  }
  std::ifstream side(dir + "/csi_t.jsonl");
  std::string line;
  int n = 0;
  while (std::getline(side, line)) {
    const auto j = nlohmann::json::parse(line);
    if (n < 10) {
      CHECK(j.at("event") == "record");
      CHECK(j.at("role") == "reply");
      CHECK(j.at("frame_len") == 62);
      CHECK(j.at("id") == n);
      CHECK(j.at("mono_ns") == 1000 + n);
      CHECK(j.at("file") == DatPartName("csi_t", n / 3, true));
      CHECK(j.at("offset") == (n % 3) * rec);
    } else {
      CHECK(j.at("event") == "overrun");
      CHECK(j.at("overruns") == 3);
    }
    ++n;
  }
  CHECK(n == 11);
}

namespace {
std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void AppendBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::app);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}
void WriteRecords(RotatingDatLogger& log, uint16_t from, uint16_t to) {
  for (uint16_t i = from; i < to; ++i) {
    SidecarEntry side;
    side.packet_id = i;
    log.Write(0xBB, Body(i), 1000 + i, 2000 + i, &side);
  }
}
// Every record of every part reads back, in order, as bfee 0..n-1, and the sidecar has one record line
// per record whose file/offset is that record's span. Returns the number of records.
std::size_t CheckLogAndSidecar(const std::string& dir, const std::string& prefix,
                               const std::vector<std::string>& parts) {
  std::vector<std::pair<std::string, std::size_t>> spans;
  std::size_t n = 0;
  for (const auto& part : parts) {
    const auto r = wsr::csi::ReadDatFile(dir + "/" + part);
    INFO(part);
    CHECK(r.issues.empty());
    for (std::size_t i = 0; i < r.records.size(); ++i) {
      CHECK(r.records[i].bfee_count == n);
      CHECK(wsr::csi::EncodeRecordBody(r.records[i]) == Body(static_cast<uint16_t>(n)));
      spans.emplace_back(part, r.spans[i].offset);
      ++n;
    }
  }
  std::ifstream side(dir + "/" + prefix + ".jsonl");
  std::string line;
  std::size_t k = 0;
  while (std::getline(side, line)) {
    INFO("sidecar line " << k << ": " << line);
    // .value()/.at(): operator[] of a const json on a missing key is undefined (a line may have no event).
    const auto j = nlohmann::json::parse(line);
    if (j.value("event", "") != "record") continue;
    REQUIRE(k < spans.size());
    CHECK(j.at("id") == k);
    CHECK(j.at("file") == spans[k].first);
    CHECK(j.at("offset") == spans[k].second);
    ++k;
  }
  CHECK(k == n);
  return n;
}
}  // namespace

TEST_CASE("logger restart appends: complete records kept, a torn last record cut, sidecar offsets continue") {
  const std::string dir = TempDir();
  const std::string dat = dir + "/csi_r.dat";
  const std::size_t rec = 2 + 1 + Body(0).size();
  {
    RotatingDatLogger log(dir, "csi_r", RotationPolicy{}, true);
    WriteRecords(log, 0, 5);
  }  // the records are in the kernel after each write(): a SIGKILL leaves the same bytes
  REQUIRE(ReadBytes(dat).size() == 5 * rec);
  // The kill tore record 5 (half of it on disk); its sidecar line was written, and a later one torn.
  const std::vector<uint8_t> torn = FrameDatRecord(0xBB, Body(5));
  AppendBytes(dat, std::vector<uint8_t>(torn.begin(), torn.begin() + 50));
  {
    SidecarEntry s;
    s.packet_id = 5;
    s.file = "csi_r.dat";
    s.offset = 5 * rec;
    const std::string line = FormatSidecarLine(s) + "\n" + "{\"event\":\"rec";
    AppendBytes(dir + "/csi_r.jsonl", std::vector<uint8_t>(line.begin(), line.end()));
  }
  {
    RotatingDatLogger log(dir, "csi_r", RotationPolicy{}, true);
    WriteRecords(log, 5, 9);
    SidecarEntry ev;
    ev.event = "overrun";
    log.WriteEvent(ev);
  }
  CHECK(ReadBytes(dat).size() == 9 * rec);
  CHECK(CheckLogAndSidecar(dir, "csi_r", {"csi_r.dat"}) == 9);
  // A third run after a clean stop appends again.
  {
    RotatingDatLogger log(dir, "csi_r", RotationPolicy{}, true);
    WriteRecords(log, 9, 11);
  }
  CHECK(CheckLogAndSidecar(dir, "csi_r", {"csi_r.dat"}) == 11);
}

TEST_CASE("logger restart with rotation continues in the last part and keeps every earlier one") {
  const std::string dir = TempDir();
  const std::size_t rec = 2 + 1 + Body(0).size();
  {
    RotatingDatLogger log(dir, "csi_p", RotationPolicy{3 * rec, 0}, true);
    WriteRecords(log, 0, 4);  // parts 0 (3 records) and 1 (1 record)
  }
  AppendBytes(dir + "/" + DatPartName("csi_p", 1, true), {0x00});  // torn: one byte of a length field
  {
    RotatingDatLogger log(dir, "csi_p", RotationPolicy{3 * rec, 0}, true);
    WriteRecords(log, 4, 8);  // part 1 filled to 3, part 2 gets 2
  }
  CHECK(CheckLogAndSidecar(
            dir, "csi_p",
            {DatPartName("csi_p", 0, true), DatPartName("csi_p", 1, true), DatPartName("csi_p", 2, true)}) == 8);
}

TEST_CASE("logger restart with rotation never writes over a later part when an earlier one was moved away") {
  const std::string dir = TempDir();
  const std::size_t rec = 2 + 1 + Body(0).size();
  {
    RotatingDatLogger log(dir, "csi_m", RotationPolicy{3 * rec, 0}, false);
    WriteRecords(log, 0, 6);  // parts 0 and 1
  }
  const std::vector<uint8_t> part1 = ReadBytes(dir + "/" + DatPartName("csi_m", 1, true));
  REQUIRE(::unlink((dir + "/" + DatPartName("csi_m", 0, true)).c_str()) == 0);  // uploaded and removed
  {
    RotatingDatLogger log(dir, "csi_m", RotationPolicy{3 * rec, 0}, false);
    WriteRecords(log, 6, 12);
  }
  CHECK(ReadBytes(dir + "/" + DatPartName("csi_m", 1, true)) == part1);
  CHECK(wsr::csi::ReadDatFile(dir + "/" + DatPartName("csi_m", 0, true)).records.size() == 3);
  CHECK(wsr::csi::ReadDatFile(dir + "/" + DatPartName("csi_m", 2, true)).records.size() == 3);
}

TEST_CASE("logger restart over a file that is not a .dat log sets it aside, never overwrites it") {
  const std::string dir = TempDir();
  const std::vector<uint8_t> garbage = {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd', '\n'};
  AppendBytes(dir + "/csi_g.dat", garbage);
  AppendBytes(dir + "/csi_g.jsonl", {'{', '}', '\n'});
  {
    RotatingDatLogger log(dir, "csi_g", RotationPolicy{}, true);
    WriteRecords(log, 0, 2);
    REQUIRE(log.set_aside().size() == 1);
    CHECK(log.set_aside()[0] == dir + "/csi_g.dat.1");
    CHECK(log.resume().set_aside[0].find("length field 26725 at offset 0") != std::string::npos);
  }
  CHECK(ReadBytes(dir + "/csi_g.dat.1") == garbage);
  CHECK(CheckLogAndSidecar(dir, "csi_g", {"csi_g.dat"}) == 2);
  // Again: the next free number, nothing overwritten; the sidecar's lines follow their part aside.
  AppendBytes(dir + "/csi_g.dat", garbage);
  {
    RotatingDatLogger log(dir, "csi_g", RotationPolicy{}, true);
    CHECK(log.set_aside() == std::vector<std::string>{dir + "/csi_g.dat.2"});
  }
  CHECK(ReadBytes(dir + "/csi_g.dat.2").size() == 2 * (2 + 1 + Body(0).size()) + garbage.size());
  CHECK(ReadBytes(dir + "/csi_g.dat.1") == garbage);
  std::ifstream side(dir + "/csi_g.jsonl");
  std::string line;
  int moved = 0;
  while (std::getline(side, line)) moved += nlohmann::json::parse(line).value("file", "") == "csi_g.dat.2";
  CHECK(moved == 2);
  // A sidecar that is not JSON lines is set aside as a whole.
  AppendBytes(dir + "/csi_g.jsonl", {'x', '\n'});
  {
    RotatingDatLogger log(dir, "csi_g", RotationPolicy{}, true);
    CHECK(log.set_aside() == std::vector<std::string>{dir + "/csi_g.jsonl.1"});
  }
}
