// Truncated, bit-flipped and random inputs: every reader returns errors or data, never crashes or
// hangs (run under ASan + UBSan in CI). Deterministic seeds, bounded work.
#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>
#include <random>

#include "test_data.hpp"
#include "wsr/core/error.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace {

std::vector<uint8_t> SampleLog() {
  // A real log when available, else a synthetic one of the same shape.
  const std::string d = wsr::test::CsitoolDir() + "/test_count.dat";
  std::ifstream in(d, std::ios::binary);
  if (in) {
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    bytes.resize(std::min<std::size_t>(bytes.size(), 40 * 233));
    return bytes;
  }
  std::vector<uint8_t> out;
  for (uint32_t id = 1; id <= 40; ++id) {
    wsr::csi::CsiRecord r;
    r.nrx = 3;
    r.ntx = 1;
    r.packet_id = id;
    r.iq.assign(180, static_cast<int8_t>(id));
    const auto b = wsr::csi::EncodeDatRecord(r);
    out.insert(out.end(), b.begin(), b.end());
  }
  return out;
}

}  // namespace

TEST_CASE("A log cut at every byte offset parses without crashing and loses at most the cut record") {
  const auto bytes = SampleLog();
  const std::size_t full = wsr::csi::ParseDat(bytes.data(), bytes.size()).records.size();
  REQUIRE(full > 10);
  std::size_t prev = 0;
  for (std::size_t cut = 0; cut <= bytes.size(); ++cut) {
    const auto r = wsr::csi::ParseDat(bytes.data(), cut);
    CHECK(r.records.size() >= prev);  // more bytes never give fewer records
    CHECK(r.stats.torn_tail <= 1);
    prev = r.records.size();
  }
  CHECK(prev == full);
}

TEST_CASE("Bit flips are reported as damage, and the records around them survive") {
  const auto clean = SampleLog();
  const std::size_t full = wsr::csi::ParseDat(clean.data(), clean.size()).records.size();
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 400; ++trial) {
    auto bytes = clean;
    const int flips = 1 + trial % 8;
    for (int f = 0; f < flips; ++f) {
      bytes[rng() % bytes.size()] ^= static_cast<uint8_t>(1u << (rng() % 8));
    }
    const auto r = wsr::csi::ParseDat(bytes.data(), bytes.size());
    // Each flip damages at most the record it hits and, through a bad length, the one after it.
    CHECK(r.records.size() + 2 * flips + 1 >= full);
    for (const auto& rec : r.records) {
      CHECK(rec.iq.size() == static_cast<std::size_t>(60 * rec.Streams()));
    }
  }
}

TEST_CASE("Random bytes never crash the .dat reader or the stream parser") {
  std::mt19937 rng(99);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> bytes(rng() % 5000);
    for (auto& b : bytes) b = static_cast<uint8_t>(rng());
    if (trial % 3 == 0 && bytes.size() > 3) {
      bytes[0] = 0x00;
      bytes[1] = 0xE7;
      bytes[2] = 0xBB;  // a plausible header in front of garbage
    }
    const auto r = wsr::csi::ParseDat(bytes.data(), bytes.size());
    CHECK(r.records.size() <= bytes.size() / 93 + 1);
    wsr::csi::DatStreamParser p;
    for (std::size_t off = 0; off < bytes.size(); off += 97)
      p.Feed(bytes.data() + off, std::min<std::size_t>(97, bytes.size() - off));
    p.Finish();
    CHECK(p.TakeRecords().size() == r.records.size());
  }
}

TEST_CASE("Garbage trajectories give an InputError or poses, never a crash") {
  std::mt19937 rng(5);
  const std::string alphabet = "0123456789.,-e+ \nnaNinf#x";
  for (int trial = 0; trial < 500; ++trial) {
    std::string text(rng() % 400, ' ');
    for (auto& c : text) c = alphabet[rng() % alphabet.size()];
    for (auto f : {wsr::trajectory::TrajectoryFormat::kMocap, wsr::trajectory::TrajectoryFormat::kT265,
                   wsr::trajectory::TrajectoryFormat::kGeneric}) {
      try {
        const auto poses = wsr::trajectory::ParseTrajectoryCsv(text, f, "fuzz.csv");
        for (const auto& p : poses) CHECK(p.position_m.allFinite());
      } catch (const wsr::InputError& e) {
        CHECK(std::string(e.what()).find("fuzz.csv") != std::string::npos);
      }
    }
  }
}

TEST_CASE("The pipeline survives random CSI and degenerate trajectories with a status, not a crash") {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<wsr::csi::CsiRecord> f, r;
    const int n = static_cast<int>(rng() % 200);
    for (int i = 0; i < n; ++i) {
      wsr::csi::CsiRecord a;
      a.nrx = 1 + rng() % 3;
      a.ntx = 1;
      a.packet_id = rng() % 300;
      a.host_time_sec = 100 + i / 100;
      a.host_time_usec = (i % 100) * 10000;
      a.iq.resize(static_cast<std::size_t>(60 * a.nrx));
      for (auto& v : a.iq) v = static_cast<int8_t>(rng());
      (rng() % 2 ? f : r).push_back(a);
    }
    std::vector<wsr::trajectory::PoseSample> poses;
    const int m = static_cast<int>(rng() % 50);
    for (int i = 0; i < m; ++i) {
      wsr::trajectory::PoseSample p;
      p.t_s = 100 + i * 0.05 * (rng() % 3);  // repeated times included
      p.position_m = Eigen::Vector3d::Random() * (trial % 4 == 0 ? 0.0 : 0.5);
      poses.push_back(p);
    }
    wsr::pipeline::BearingConfig config;
    config.grid = wsr::aoa::FullSphereGrid(72, 36);
    config.min_packets = 3;
    const auto est = wsr::pipeline::EstimateBearing(wsr::pipeline::BuildLinkAperture(f, r, poses, config), config);
    if (est.status == wsr::pipeline::BearingStatus::kOk) {
      CHECK(std::isfinite(est.azimuth_deg));
      CHECK(std::isfinite(est.profile_variance));
    } else {
      CHECK_FALSE(est.detail.empty());
    }
  }
}
