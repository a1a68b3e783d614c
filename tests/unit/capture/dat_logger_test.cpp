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
      CHECK(j["event"] == "record");
      CHECK(j["role"] == "reply");
      CHECK(j["frame_len"] == 62);
      CHECK(j["id"] == n);
      CHECK(j["mono_ns"] == 1000 + n);
      CHECK(j["file"] == DatPartName("csi_t", n / 3, true));
      CHECK(j["offset"] == (n % 3) * rec);
    } else {
      CHECK(j["event"] == "overrun");
      CHECK(j["overruns"] == 3);
    }
    ++n;
  }
  CHECK(n == 11);
}
