// Record codec: golden values from the CSI tool's own sample (docs/capture.md, "Golden vectors")
// and round trips on every shipped log.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <iterator>

#include "test_data.hpp"
#include "wsr/csi/csi_record.hpp"
#include "wsr/csi/dat_io.hpp"

namespace {

std::vector<uint8_t> ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("Payload size follows ceil(30*(16*streams+3)/8)") {
  // The table in docs/capture.md, "The .dat framing".
  CHECK(wsr::csi::CsiPayloadBytes(1) == 72);
  CHECK(wsr::csi::CsiPayloadBytes(2) == 132);
  CHECK(wsr::csi::CsiPayloadBytes(3) == 192);
  CHECK(wsr::csi::CsiPayloadBytes(4) == 252);
  CHECK(wsr::csi::CsiPayloadBytes(6) == 372);
  CHECK(wsr::csi::CsiPayloadBytes(9) == 552);
}

TEST_CASE("MAC addresses format padded and parse the reference's unpadded form") {
  const wsr::csi::MacAddress mac{0x00, 0x21, 0x6A, 0x05, 0x89, 0xD2};
  CHECK(wsr::csi::FormatMac(mac) == "00:21:6A:05:89:D2");
  CHECK(wsr::csi::ParseMac("00:21:6a:05:89:d2") == mac);
  CHECK(wsr::csi::ParseMac("0:21:6A:5:89:D2") == mac);  // reference's MacToString of the same bytes
  CHECK_FALSE(wsr::csi::ParseMac("00:21:6A:05:89").has_value());
  CHECK_FALSE(wsr::csi::ParseMac("00:21:6A:05:89:D2:11").has_value());
  CHECK_FALSE(wsr::csi::ParseMac("00:21:6A:05:89:XZ").has_value());
  CHECK_FALSE(wsr::csi::ParseMac("100:21:6A:05:89:D2").has_value());
}

TEST_CASE("Stock sample record 0 decodes to the CSI tool's golden values") {
  const std::string dir = wsr::test::RequireCsitool();
  const auto bytes = ReadAll(dir + "/log.all_csi.6.7.6");
  const wsr::csi::DatReadResult log = wsr::csi::ParseDat(bytes.data(), bytes.size());
  REQUIRE(log.records.size() > 20);
  const wsr::csi::CsiRecord& r = log.records[0];
  CHECK(r.format == wsr::csi::RecordFormat::kStock);
  CHECK(r.timestamp_low_us == 4);
  CHECK(r.bfee_count == 72);
  CHECK(r.nrx == 3);
  CHECK(r.ntx == 1);
  CHECK(r.rssi_a_db == 33);
  CHECK(r.rssi_b_db == 37);
  CHECK(r.rssi_c_db == 41);
  CHECK(r.noise_dbm == -127);
  CHECK(r.agc_db == 38);
  CHECK(r.antenna_sel == 6);
  CHECK(r.Permutation() == std::array<int, 3>{3, 2, 1});
  CHECK(r.rate_flags == 0x0100);
  CHECK(r.Raw(0, 0, 0) == std::complex<double>(-5, 14));
  CHECK(r.Raw(0, 1, 0) == std::complex<double>(10, 6));
  CHECK(r.Raw(0, 2, 0) == std::complex<double>(11, -3));
  CHECK(r.Raw(29, 0, 0) == std::complex<double>(10, 26));
  CHECK(r.Raw(29, 1, 0) == std::complex<double>(15, -12));
  CHECK(r.Raw(29, 2, 0) == std::complex<double>(7, -8));
  // Permutation [3,2,1]: reported chain 0 is physical antenna 3 (index 2).
  CHECK(r.AtAntenna(0, 2, 0) == std::complex<double>(-5, 14));
  CHECK(r.AtAntenna(0, 0, 0) == std::complex<double>(11, -3));

  const wsr::csi::ScaledCsi scaled = wsr::csi::ScaleCsi(r);
  CHECK(scaled.total_rss_dbm == Approx(-39.078).margin(1e-3));
  CHECK(scaled.scale == Approx(7.6233e-08).epsilon(1e-4));
  CHECK(scaled.factor == Approx(0.57656).epsilon(1e-4));
  CHECK(scaled.values[0].real() == Approx(-2.8828).epsilon(1e-4));
  CHECK(scaled.values[0].imag() == Approx(8.0718).epsilon(1e-4));
  CHECK(scaled.values[1].real() == Approx(5.7656).epsilon(1e-4));
  CHECK(scaled.values[2].imag() == Approx(-1.7297).epsilon(1e-4));

  // Records 10 (3×2) and 20 (3×3) parse with len 372 and 552.
  CHECK(log.records[10].Streams() == 6);
  CHECK(log.records[20].Streams() == 9);
  CHECK(log.records[10].rate_flags == 0x108);
  CHECK(log.records[20].rate_flags == 0x110);
}

TEST_CASE("WSR-format record 0 of the LOS sample decodes to the documented header") {
  const std::string dir = wsr::test::RealRunsDir();
  const wsr::csi::DatReadResult log = wsr::csi::ReadDatFile(
      dir + "/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1/csi_rx_2021-06-27_202550.dat");
  REQUIRE(!log.records.empty());
  const wsr::csi::CsiRecord& r = log.records[0];
  CHECK(r.format == wsr::csi::RecordFormat::kWsr);
  CHECK(r.timestamp_low_us == 2673955569u);
  CHECK(r.bfee_count == 42958);
  CHECK(r.rssi_a_db == 39);
  CHECK(r.rssi_b_db == 11);
  CHECK(r.rssi_c_db == 12);
  CHECK(r.agc_db == 49);
  CHECK(r.antenna_sel == 36);
  CHECK(r.Permutation() == std::array<int, 3>{1, 2, 3});
  CHECK(r.rate_flags == 0x0101);
  CHECK(r.host_time_sec == 1624839918u);
  CHECK(r.host_time_usec == 625254u);
  CHECK(wsr::csi::FormatMac(r.mac) == "00:21:6A:30:D2:3C");
  CHECK(r.packet_id == 1);
  CHECK(r.Raw(0, 0, 0) == std::complex<double>(12, 12));
  CHECK(r.Raw(0, 1, 0) == std::complex<double>(0, -1));
  CHECK(r.Raw(0, 2, 0) == std::complex<double>(-1, 0));
  CHECK(wsr::csi::TotalRssDbm(r) == Approx(-53.984).margin(1e-3));
  // Every dataset file ends with exactly one torn record.
  CHECK(log.stats.torn_tail == 1);
  CHECK(log.stats.bad_record == 0);
}

TEST_CASE("The unused payload bits are ignored by decoding and written as 0 by encoding") {
  // Found by fuzz/dat_reader_fuzzer.cpp: a body with those bits set decodes, but does not re-encode to
  // itself. Payload layout (docs/capture.md): per subcarrier 3 unused bits, then 16 bits per stream.
  wsr::csi::CsiRecord r;
  r.format = wsr::csi::RecordFormat::kStock;
  r.nrx = 3;
  r.ntx = 1;
  for (int i = 0; i < 2 * 30 * 3; ++i) r.iq.push_back(static_cast<int8_t>(i * 7 - 90));
  const std::vector<uint8_t> clean = wsr::csi::EncodeRecordBody(r);
  std::vector<uint8_t> dirty = clean;
  const std::size_t payload = wsr::csi::kStockHeaderBytes;
  dirty[payload] |= 0x07;  // subcarrier 0's 3 unused bits (LSB first)
  const std::size_t padding_bits = 8 * wsr::csi::CsiPayloadBytes(3) - 30 * (16 * 3 + 3);
  REQUIRE(padding_bits == 6);
  dirty.back() |= 0xC0;  // the last byte's 6 padding bits are its high bits: 0xFC; set two of them
  const wsr::csi::DecodeResult decoded = wsr::csi::DecodeRecordBody(dirty.data(), dirty.size());
  REQUIRE(decoded.record);
  CHECK(decoded.record->iq == r.iq);
  CHECK(wsr::csi::EncodeRecordBody(*decoded.record) == clean);
}

TEST_CASE("Encode(Decode(record)) reproduces the bytes of every shipped log") {
  std::vector<std::string> files;
  const std::string csitool = wsr::test::CsitoolDir();
  if (wsr::test::PathExists(csitool + "/log.all_csi.6.7.6")) {
    files.push_back(csitool + "/log.all_csi.6.7.6");
    files.push_back(csitool + "/test_count.dat");
  }
  const std::string dataset = wsr::test::RealRunsDir();
  if (wsr::test::PathExists(dataset + "/reference_results_dev.json")) {
    // Every .dat under the dataset (listed via the reference results' runs is not enough: use find).
    FILE* p = popen(("find '" + dataset + "' -name '*.dat' | sort").c_str(), "r");
    char line[4096];
    while (p && fgets(line, sizeof(line), p)) {
      std::string s(line);
      if (!s.empty() && s.back() == '\n') s.pop_back();
      files.push_back(s);
    }
    if (p) pclose(p);
  }
  if (files.empty()) wsr::test::Skip("no CSI logs available (neither dataset nor csitool samples)");
  std::size_t total = 0;
  for (const std::string& f : files) {
    INFO(f);
    const auto bytes = ReadAll(f);
    const wsr::csi::DatReadResult log = wsr::csi::ParseDat(bytes.data(), bytes.size());
    REQUIRE(log.records.size() == log.spans.size());
    REQUIRE(!log.records.empty());
    for (std::size_t i = 0; i < log.records.size(); ++i) {
      const std::vector<uint8_t> enc = wsr::csi::EncodeDatRecord(log.records[i]);
      const wsr::csi::DatRecordRef span = log.spans[i];
      REQUIRE(enc.size() == span.size);
      REQUIRE(std::equal(enc.begin(), enc.end(), bytes.begin() + static_cast<std::ptrdiff_t>(span.offset)));
    }
    total += log.records.size();
  }
  CHECK(total > 1000);
}
