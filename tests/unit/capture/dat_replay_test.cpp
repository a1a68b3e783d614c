#include <catch2/catch.hpp>

#include <unistd.h>

#include <fstream>
#include <iterator>
#include <vector>

#include "sources/dat_replay_source.hpp"
#include "test_data.hpp"
#include "wsr/csi/dat_io.hpp"

using namespace wsr::csi_capture;

namespace {
std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
std::vector<wsr::capture::ConnectorMessage> Drain(DatReplaySource& source) {
  std::vector<wsr::capture::ConnectorMessage> out;
  while (!source.AtEnd()) {
    if (auto m = source.Next(std::chrono::milliseconds(100))) out.push_back(std::move(*m));
  }
  return out;
}
}  // namespace

TEST_CASE("dat replay resyncs past a bad length field like the offline reader: only the damaged record is lost") {
  // A real log from the in-repo fixture (every clone runs this). Like every log of the dataset it ends in
  // a record torn at a 4 KiB boundary: cut that off first, so that the clean file has no issue at all.
  std::vector<uint8_t> bytes = ReadBytes(wsr::test::FixtureDir() +
                                         "/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1/"
                                         "csi_tx2_2021-06-27_202550.dat");
  const auto whole = wsr::csi::ParseDat(bytes.data(), bytes.size());
  REQUIRE_FALSE(whole.spans.empty());
  bytes.resize(whole.spans.back().offset + whole.spans.back().size);
  const auto clean = wsr::csi::ParseDat(bytes.data(), bytes.size());
  REQUIRE(clean.issues.empty());
  REQUIRE(clean.records.size() > 200);
  // Damage the length field of record 100: 0xffff, a length no record can have.
  const std::size_t at = clean.spans[100].offset;
  bytes[at] = 0xff;
  bytes[at + 1] = 0xff;
  char tmpl[] = "/tmp/wsr_replay_XXXXXX";
  const std::string path = std::string(::mkdtemp(tmpl)) + "/damaged.dat";
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  const auto offline = wsr::csi::ParseDat(bytes.data(), bytes.size());
  REQUIRE(offline.records.size() == clean.records.size() - 1);
  REQUIRE(offline.stats.bad_length == 1);

  DatReplayConfig config;
  config.path = path;
  config.speed_factor = 0.0;  // as fast as possible
  DatReplaySource source(config);
  const auto messages = Drain(source);
  REQUIRE(messages.size() == offline.spans.size());
  for (std::size_t i = 0; i < messages.size(); ++i) {
    const auto& span = offline.spans[i];
    INFO("record " << i << " at offset " << span.offset);
    CHECK(messages[i].code == wsr::csi::kBfeeCode);
    CHECK(messages[i].body == std::vector<uint8_t>(bytes.begin() + static_cast<long>(span.offset + 3),
                                                   bytes.begin() + static_cast<long>(span.offset + span.size)));
  }
  CHECK(source.stats().messages == messages.size());
  CHECK(source.stats().invalid == 1);  // the damaged record, counted
  // The bytes skipped: the damaged record (its span in the clean file), nothing else.
  CHECK(source.stats().skipped_bytes == clean.spans[100].size);
}
