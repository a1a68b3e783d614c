// DatStreamParser's promise: the result is a function of the bytes alone, however they are split into
// Feed() calls. The input is [n][n chunk sizes][.dat bytes]: the bytes are fed in chunks of those sizes
// (cyclically, 0 = an empty Feed), taking what is ready after every Feed, and everything must equal
// parsing the bytes whole (ParseDat): records, spans, frames, issues and counts. Aborts on a mismatch.
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "wsr/csi/csi_record.hpp"
#include "wsr/csi/dat_io.hpp"

namespace {

using wsr::csi::DatIssue;
using wsr::csi::DatRecordRef;

template <typename T>
void Append(std::vector<T>* to, std::vector<T> from) {
  for (T& v : from) to->push_back(std::move(v));
}

bool SameRefs(const std::vector<DatRecordRef>& a, const std::vector<DatRecordRef>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].offset != b[i].offset || a[i].size != b[i].size) return false;
  }
  return true;
}

bool SameIssues(const std::vector<DatIssue>& a, const std::vector<DatIssue>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].offset != b[i].offset || a[i].kind != b[i].kind || a[i].message != b[i].message) return false;
  }
  return true;
}

bool SameStats(const wsr::csi::DatStats& a, const wsr::csi::DatStats& b) {
  return a.records_ok == b.records_ok && a.torn_tail == b.torn_tail && a.zero_padding_bytes == b.zero_padding_bytes &&
         a.bad_length == b.bad_length && a.unknown_code == b.unknown_code && a.bad_record == b.bad_record &&
         a.stock_records == b.stock_records && a.wsr_records == b.wsr_records;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::size_t n_sizes = data[0] % 8 + 1;
  if (size < 1 + n_sizes) return 0;
  const uint8_t* sizes = data + 1;
  const uint8_t* bytes = data + 1 + n_sizes;
  const std::size_t n = size - 1 - n_sizes;

  const wsr::csi::DatReadResult whole = wsr::csi::ParseDat(bytes, n);

  wsr::csi::DatStreamParser parser;
  std::vector<wsr::csi::CsiRecord> records;
  std::vector<DatRecordRef> spans, frames;
  std::vector<DatIssue> issues;
  bool all_empty = true;
  for (std::size_t k = 0; k < n_sizes; ++k) all_empty = all_empty && sizes[k] == 0;
  std::size_t pos = 0;
  for (std::size_t k = 0; pos < n || k == 0; ++k) {
    const std::size_t chunk = std::min<std::size_t>(sizes[k % n_sizes], n - pos);
    parser.Feed(bytes + pos, chunk);
    pos += chunk;
    Append(&records, parser.TakeRecords());
    Append(&spans, parser.TakeSpans());
    Append(&frames, parser.TakeFrames());
    Append(&issues, parser.TakeIssues());
    if (all_empty && k + 1 >= n_sizes) break;  // only empty Feeds: the rest goes in whole below
  }
  if (pos < n) parser.Feed(bytes + pos, n - pos);
  parser.Finish();
  Append(&records, parser.TakeRecords());
  Append(&spans, parser.TakeSpans());
  Append(&frames, parser.TakeFrames());
  Append(&issues, parser.TakeIssues());

  if (records.size() != whole.records.size()) wsr::fuzz::Violated("chunked and whole give different record counts");
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (wsr::csi::EncodeDatRecord(records[i]) != wsr::csi::EncodeDatRecord(whole.records[i])) {
      wsr::fuzz::Violated("record " + std::to_string(i) + " differs between chunked and whole");
    }
  }
  if (!SameRefs(spans, whole.spans)) wsr::fuzz::Violated("spans differ between chunked and whole");
  if (!SameRefs(frames, whole.frames)) wsr::fuzz::Violated("frames differ between chunked and whole");
  if (!SameIssues(issues, whole.issues)) wsr::fuzz::Violated("issues differ between chunked and whole");
  if (!SameStats(parser.stats(), whole.stats)) wsr::fuzz::Violated("counts differ between chunked and whole");
  return 0;
}
