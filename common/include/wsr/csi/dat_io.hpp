#pragma once
// Reading and writing CSI-tool .dat logs: a concatenation of [BE16 L][code][L−1 bytes] records.
// Reading never stops at the first problem: every bad record is reported with its byte offset,
// counted, and skipped; parsing resumes at the next record boundary.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wsr/csi/csi_record.hpp"

namespace wsr::csi {

enum class DatIssueKind {
  kTornTail,     // last record shorter than its length field says
  kZeroPadding,  // zero length field(s): padding until the end or the next non-zero length
  kBadLength,    // a length that no record can have (L < 2 or L > kMaxRecordLength)
  kUnknownCode,  // a record with a code other than 0xBB (skipped, not an error in itself)
  kBadRecord,    // a 0xBB record whose body does not decode (len vs Nrx/Ntx, sizes)
};
const char* ToString(DatIssueKind kind);

struct DatIssue {
  std::size_t offset = 0;  // byte offset of the record's length field
  DatIssueKind kind = DatIssueKind::kBadRecord;
  std::string message;
};

struct DatStats {
  std::size_t records_ok = 0;
  std::size_t torn_tail = 0;
  std::size_t zero_padding_bytes = 0;
  std::size_t bad_length = 0;
  std::size_t unknown_code = 0;
  std::size_t bad_record = 0;
  std::size_t stock_records = 0;
  std::size_t wsr_records = 0;
};

struct DatRecordRef {
  std::size_t offset = 0;  // offset of the length field
  std::size_t size = 0;    // 2 + L bytes, the exact on-disk span
};

struct DatReadResult {
  std::vector<CsiRecord> records;
  std::vector<DatRecordRef> spans;   // one per record, for byte-exact round trips
  std::vector<DatRecordRef> frames;  // every message the walk kept, any code (records + unknown codes)
  std::vector<DatIssue> issues;
  DatStats stats;
};

// Largest legal L: a 3×3 WSR record (591) with headroom for unknown codes of a connector message.
inline constexpr std::size_t kMaxRecordLength = 4096;

DatReadResult ParseDat(const uint8_t* data, std::size_t size);
// Throws InputError naming the file when it cannot be opened or read.
DatReadResult ReadDatFile(const std::string& path);
// One line on what reading a log skipped, for the user: "3 problems skipped (1 bad length, 2 bad record);
// first at byte 23300: ...". Torn tails are left out (a capture stopped mid-write leaves one; the record
// is simply incomplete). nullopt when there is nothing to say.
std::optional<std::string> DescribeIssues(const DatReadResult& result);

// Incremental reader for replay/streaming: feed bytes as they arrive, pull complete records.
// The result is a function of the bytes alone, however they are split into Feed() calls: a decision
// that needs bytes not yet seen (the end of a zero-padding run, where a resync lands) waits for them.
class DatStreamParser {
 public:
  // Appends bytes; parses every complete record now available.
  void Feed(const uint8_t* data, std::size_t size);
  // Declares end of input: a pending partial record becomes a torn-tail issue.
  void Finish();
  // Moves out the records and issues parsed so far.
  std::vector<CsiRecord> TakeRecords();
  std::vector<DatRecordRef> TakeSpans();  // on-disk span of each record taken, same order
  // On-disk span of every message kept by the framing walk, in order: the CSI records and the
  // records of other codes (skipped as kUnknownCode); what a replay of the file delivers.
  std::vector<DatRecordRef> TakeFrames();
  std::vector<DatIssue> TakeIssues();
  const DatStats& stats() const { return stats_; }

 private:
  void Parse();
  // A resync in progress: scanning from buffer_[0] for the next plausible record after the damage.
  // Returns the buffer position where scanning stopped; 'found' when a plausible record starts there.
  std::size_t Resync(std::size_t from, bool& found);
  void EndSkip(std::size_t end_offset);  // the resync landed at 'end_offset': report the skip
  void EndPadding();                     // a zero-padding run ended: report it
  struct PendingSkip {
    bool active = false;
    std::size_t offset = 0;  // the damaged record's offset (where the skip starts)
    DatIssueKind kind = DatIssueKind::kBadLength;
    std::string what;  // the issue's message up to "; skipped N bytes"
    std::string tail;  // what follows the byte count
  } skip_;
  struct PendingPadding {
    bool active = false;
    std::size_t offset = 0;
    std::size_t bytes = 0;
  } padding_;
  std::vector<uint8_t> buffer_;
  std::size_t consumed_offset_ = 0;  // absolute offset of buffer_[0]
  std::vector<CsiRecord> records_;
  std::vector<DatRecordRef> spans_;
  std::vector<DatRecordRef> frames_;
  std::vector<DatIssue> issues_;
  DatStats stats_;
};

// Writes records in .dat framing; Flush() after each record keeps a killed logger from tearing one.
class DatWriter {
 public:
  // Throws InputError naming the file when it cannot be created. With 'append' the file's existing
  // bytes are kept and bytes_written() starts at its size (the offset of the next record).
  explicit DatWriter(const std::string& path, bool append = false);
  ~DatWriter();
  DatWriter(const DatWriter&) = delete;
  DatWriter& operator=(const DatWriter&) = delete;
  void Write(const CsiRecord& record);
  // Writes an already framed record ([BE16 L][code][body]) unchanged.
  void WriteRaw(const uint8_t* data, std::size_t size);
  // Forces the data to disk (fdatasync); every Write() already hands whole records to the kernel.
  void Flush();
  std::size_t bytes_written() const { return bytes_written_; }

 private:
  int fd_ = -1;
  std::string path_;
  std::size_t bytes_written_ = 0;
};

}  // namespace wsr::csi
