// The offline .dat reader on arbitrary bytes, from a file and from memory: both give the same records,
// every record lies inside the input, re-encodes to its bytes up to the payload's unused bits (which
// decoding ignores: wsr/csi/csi_record.hpp) and decodes again to the same record, and what the tools
// compute from a record (scaling, antenna order) stays in bounds.
#include <cstring>
#include <string>

#include "fuzz_support.hpp"
#include "wsr/csi/csi_record.hpp"
#include "wsr/csi/dat_io.hpp"

using wsr::csi::DatReadResult;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = wsr::fuzz::Scratch().Write("log.dat", data, size);
  const DatReadResult from_file = wsr::csi::ReadDatFile(path);
  const DatReadResult parsed = wsr::csi::ParseDat(data, size);
  if (from_file.records.size() != parsed.records.size() || from_file.issues.size() != parsed.issues.size()) {
    wsr::fuzz::Violated("ReadDatFile and ParseDat disagree");
  }
  if (parsed.spans.size() != parsed.records.size() || parsed.stats.records_ok != parsed.records.size()) {
    wsr::fuzz::Violated("one span and one count per record");
  }
  std::size_t end = 0;
  for (std::size_t i = 0; i < parsed.records.size(); ++i) {
    const wsr::csi::CsiRecord& record = parsed.records[i];
    const wsr::csi::DatRecordRef& span = parsed.spans[i];
    if (span.offset < end || span.size > size || span.offset > size - span.size) {
      wsr::fuzz::Violated("record " + std::to_string(i) + " is out of order or outside the input");
    }
    end = span.offset + span.size;
    const std::vector<uint8_t> encoded = wsr::csi::EncodeDatRecord(record);
    const std::size_t header =
        3 + (record.format == wsr::csi::RecordFormat::kStock ? wsr::csi::kStockHeaderBytes : wsr::csi::kWsrHeaderBytes);
    if (encoded.size() != span.size || std::memcmp(encoded.data(), data + span.offset, header) != 0) {
      wsr::fuzz::Violated("record " + std::to_string(i) + " does not re-encode to its length and header");
    }
    const wsr::csi::DatReadResult again = wsr::csi::ParseDat(encoded.data(), encoded.size());
    if (again.records.size() != 1 || wsr::csi::EncodeDatRecord(again.records[0]) != encoded) {
      wsr::fuzz::Violated("record " + std::to_string(i) + " does not decode again to itself");
    }
    if (record.iq.size() != static_cast<std::size_t>(2 * 30 * record.Streams())) {
      wsr::fuzz::Violated("record " + std::to_string(i) + " has the wrong number of I/Q values");
    }
    const wsr::csi::ScaledCsi scaled = wsr::csi::ScaleCsi(record);
    if (scaled.values.size() != record.iq.size() / 2) wsr::fuzz::Violated("scaled CSI size");
    for (int s = 0; s < 30; ++s) {
      for (int rx = 0; rx < record.nrx; ++rx) {
        for (int tx = 0; tx < record.ntx; ++tx) {
          (void)record.Raw(s, rx, tx);
          (void)record.AtAntenna(s, rx, tx);
        }
      }
    }
  }
  (void)wsr::csi::DescribeIssues(parsed);
  return 0;
}
