#include "wsr/csi/dat_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include "wsr/core/error.hpp"

namespace wsr::csi {
namespace {

bool IsBfeeLength(std::size_t l) {
  for (int streams : {1, 2, 3, 4, 6, 9}) {
    const std::size_t len = CsiPayloadBytes(streams);
    if (l == 1 + kStockHeaderBytes + len || l == 1 + kWsrHeaderBytes + len) return true;
  }
  return false;
}

std::size_t ReadBe16(const uint8_t* p) { return static_cast<std::size_t>((p[0] << 8) | p[1]); }

// True when a valid 0xBB record starts at p (with 'avail' bytes available).
bool PlausibleRecordAt(const uint8_t* p, std::size_t avail) {
  if (avail < 3) return false;
  const std::size_t l = ReadBe16(p);
  if (!IsBfeeLength(l) || p[2] != kBfeeCode || avail < 2 + l) return false;
  return DecodeRecordBody(p + 3, l - 1).record.has_value();
}

std::string Hex(std::size_t v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "0x%zx", v);
  return buf;
}

}  // namespace

const char* ToString(DatIssueKind kind) {
  switch (kind) {
    case DatIssueKind::kTornTail:
      return "torn tail";
    case DatIssueKind::kZeroPadding:
      return "zero padding";
    case DatIssueKind::kBadLength:
      return "bad length";
    case DatIssueKind::kUnknownCode:
      return "unknown code";
    case DatIssueKind::kBadRecord:
      return "bad record";
  }
  return "unknown";
}

void DatStreamParser::Feed(const uint8_t* data, std::size_t size) {
  buffer_.insert(buffer_.end(), data, data + size);
  Parse();
}

void DatStreamParser::Finish() {
  Parse();
  if (skip_.active) {
    // The scan stopped either at a plausible header whose body never came (it lands there: the rest
    // is a torn tail) or at the last 1-2 bytes, too few to hold a header (skipped with the rest).
    const bool candidate = buffer_.size() >= 3 && IsBfeeLength(ReadBe16(buffer_.data())) && buffer_[2] == kBfeeCode;
    if (!candidate) {
      consumed_offset_ += buffer_.size();
      buffer_.clear();
    }
    EndSkip(consumed_offset_);
  }
  if (padding_.active) EndPadding();
  bool all_zero = !buffer_.empty();
  for (uint8_t b : buffer_) all_zero = all_zero && b == 0;
  if (all_zero) {  // an odd trailing zero byte is padding, not a record
    stats_.zero_padding_bytes += buffer_.size();
    issues_.push_back({consumed_offset_, DatIssueKind::kZeroPadding,
                       "1 byte of zero padding at offset " + std::to_string(consumed_offset_)});
    consumed_offset_ += buffer_.size();
    buffer_.clear();
  }
  if (!buffer_.empty()) {
    ++stats_.torn_tail;
    std::string what = "record at offset " + std::to_string(consumed_offset_) + " is cut off: ";
    if (buffer_.size() >= 2) {
      what += std::to_string(buffer_.size() - 2) + " of " + std::to_string(ReadBe16(buffer_.data())) + " bytes present";
    } else {
      what += "only 1 byte of its length field present";
    }
    issues_.push_back({consumed_offset_, DatIssueKind::kTornTail, what});
    consumed_offset_ += buffer_.size();
    buffer_.clear();
  }
}

void DatStreamParser::EndSkip(std::size_t end_offset) {
  issues_.push_back({skip_.offset, skip_.kind,
                     skip_.what + "; skipped " + std::to_string(end_offset - skip_.offset) + " bytes" + skip_.tail});
  skip_ = PendingSkip{};
}

void DatStreamParser::EndPadding() {
  stats_.zero_padding_bytes += padding_.bytes;
  issues_.push_back(
      {padding_.offset, DatIssueKind::kZeroPadding,
       std::to_string(padding_.bytes) + " bytes of zero padding at offset " + std::to_string(padding_.offset)});
  padding_ = PendingPadding{};
}

std::size_t DatStreamParser::Resync(std::size_t from, bool& found) {
  const uint8_t* d = buffer_.data();
  const std::size_t n = buffer_.size();
  found = false;
  std::size_t p = from;
  for (; p + 3 <= n; ++p) {
    if (PlausibleRecordAt(d + p, n - p)) {
      found = true;
      return p;
    }
    // A plausible header whose body is not all here yet: wait for more bytes before deciding.
    if (IsBfeeLength(ReadBe16(d + p)) && d[p + 2] == kBfeeCode && n - p < 2 + ReadBe16(d + p)) return p;
  }
  return p;  // the first position not yet examined (fewer than 3 bytes from it): wait for more
}

std::vector<CsiRecord> DatStreamParser::TakeRecords() { return std::move(records_); }
std::vector<DatRecordRef> DatStreamParser::TakeSpans() { return std::move(spans_); }
std::vector<DatRecordRef> DatStreamParser::TakeFrames() { return std::move(frames_); }
std::vector<DatIssue> DatStreamParser::TakeIssues() { return std::move(issues_); }

void DatStreamParser::Parse() {
  std::size_t pos = 0;
  const uint8_t* d = buffer_.data();
  const std::size_t n = buffer_.size();
  while (true) {
    if (skip_.active) {
      bool found = false;
      pos = Resync(pos, found);
      if (!found) break;  // wait: the landing place depends on bytes not seen yet
      EndSkip(consumed_offset_ + pos);
    }
    if (pos + 2 > n) break;
    const std::size_t offset = consumed_offset_ + pos;
    const std::size_t l = ReadBe16(d + pos);
    if (l == 0) {
      // Zero padding: skip zero length fields two bytes at a time, as the CSI tool's readers do; the
      // run is reported once it ends (it may go on in the next Feed).
      if (!padding_.active) padding_ = {true, offset, 0};
      padding_.bytes += 2;
      pos += 2;
      continue;
    }
    if (padding_.active) EndPadding();
    if (l < 2 || l > kMaxRecordLength) {
      ++stats_.bad_length;
      skip_ = {true, offset, DatIssueKind::kBadLength,
               "length field " + std::to_string(l) + " (" + Hex(l) + ") at offset " + std::to_string(offset) +
                   " is impossible",
               " to the next record"};
      ++pos;
      continue;
    }
    if (pos + 2 + l > n) break;  // incomplete: wait for more (or Finish() reports a torn tail)
    const uint8_t code = d[pos + 2];
    if (code != kBfeeCode) {
      ++stats_.unknown_code;
      issues_.push_back(
          {offset, DatIssueKind::kUnknownCode,
           "record code " + Hex(code) + " at offset " + std::to_string(offset) + " is not CSI (0xbb); skipped"});
      frames_.push_back({offset, 2 + l});
      pos += 2 + l;
      continue;
    }
    DecodeResult decoded = DecodeRecordBody(d + pos + 3, l - 1);
    if (!decoded.record) {
      ++stats_.bad_record;
      skip_ = {true, offset, DatIssueKind::kBadRecord,
               "CSI record at offset " + std::to_string(offset) + ": " + ToString(*decoded.error) + " (" +
                   decoded.detail + ")",
               ""};
      ++pos;
      continue;
    }
    ++stats_.records_ok;
    if (decoded.record->format == RecordFormat::kStock) {
      ++stats_.stock_records;
    } else {
      ++stats_.wsr_records;
    }
    records_.push_back(std::move(*decoded.record));
    spans_.push_back({offset, 2 + l});
    frames_.push_back({offset, 2 + l});
    pos += 2 + l;
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(pos));
  consumed_offset_ += pos;
}

DatReadResult ParseDat(const uint8_t* data, std::size_t size) {
  DatStreamParser parser;
  parser.Feed(data, size);
  parser.Finish();
  DatReadResult out;
  out.stats = parser.stats();
  out.spans = parser.TakeSpans();
  out.frames = parser.TakeFrames();
  out.records = parser.TakeRecords();
  out.issues = parser.TakeIssues();
  return out;
}

DatReadResult ReadDatFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open CSI log: " + std::strerror(errno));
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": read error");
  return ParseDat(bytes.data(), bytes.size());
}

DatWriter::DatWriter(const std::string& path, bool append) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_TRUNC), 0644);
  if (fd_ < 0) throw InputError(path + ": cannot create CSI log: " + std::strerror(errno));
  if (append) {
    const off_t end = ::lseek(fd_, 0, SEEK_END);
    if (end < 0) throw InputError(path + ": cannot seek: " + std::strerror(errno));
    bytes_written_ = static_cast<std::size_t>(end);
  }
}

DatWriter::~DatWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void DatWriter::Write(const CsiRecord& record) {
  const std::vector<uint8_t> bytes = EncodeDatRecord(record);
  WriteRaw(bytes.data(), bytes.size());
}

void DatWriter::WriteRaw(const uint8_t* data, std::size_t size) {
  // One write() per record: a record is either wholly in the file or not at all (no stdio buffer
  // that a SIGTERM would leave half-written).
  std::size_t done = 0;
  while (done < size) {
    const ssize_t w = ::write(fd_, data + done, size - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_ + ": write failed: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(w);
  }
  bytes_written_ += size;
}

void DatWriter::Flush() {
  if (fd_ >= 0) ::fdatasync(fd_);
}

std::optional<std::string> DescribeIssues(const DatReadResult& result) {
  std::map<std::string, std::size_t> per_kind;
  const DatIssue* first = nullptr;
  std::size_t n = 0;
  for (const DatIssue& issue : result.issues) {
    if (issue.kind == DatIssueKind::kTornTail) continue;
    ++per_kind[ToString(issue.kind)];
    if (!first) first = &issue;
    ++n;
  }
  if (n == 0) return std::nullopt;
  std::string kinds;
  for (const auto& [kind, count] : per_kind) {
    kinds += (kinds.empty() ? "" : ", ") + std::to_string(count) + " " + kind;
  }
  return std::to_string(n) + (n == 1 ? " problem" : " problems") + " skipped (" + kinds + "); first at byte " +
         std::to_string(first->offset) + ": " + first->message;
}

}  // namespace wsr::csi
