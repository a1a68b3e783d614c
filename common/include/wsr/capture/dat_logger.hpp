#pragma once
// The capture logger: connector messages in .dat framing ([BE16 L][code][body], exactly what
// log_to_file writes), one write + flush per record so that a SIGTERM never leaves a torn record,
// rotation by size or time, and a JSON-lines sidecar holding what .dat cannot: role, frame length,
// monotonic time, overrun counters. Times are passed in; nothing here reads a clock.
// "Flushed per record" means written to the kernel per record (one write(), no user-space buffer);
// the data survives SIGTERM/SIGKILL of the process. fdatasync is rate-limited (sync_interval_ns).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wsr/csi/csi_record.hpp"
#include "wsr/csi/dat_io.hpp"

namespace wsr::capture {

struct RotationPolicy {
  uint64_t max_bytes = 0;       // 0 = no size limit
  int64_t max_duration_ns = 0;  // 0 = no time limit
  // Every record is handed to the kernel with one write() at once (a killed process loses nothing);
  // fdatasync (power loss) runs at most this often, and on rotation and close. Syncing every
  // record costs milliseconds each on a disk and stalls a 1 kHz capture loop.
  int64_t sync_interval_ns = 50'000'000;
  bool rotates() const { return max_bytes > 0 || max_duration_ns > 0; }
};

// True when the next record must go into a new file: the file has content and writing
// 'next_record_bytes' would exceed max_bytes, or it has been open for max_duration_ns.
bool ShouldRotate(const RotationPolicy& policy, uint64_t bytes_in_file, int64_t opened_ns, int64_t now_ns,
                  std::size_t next_record_bytes);

// File name of part 'index': "<prefix>.dat" without rotation, else "<prefix>-0000.dat", "-0001", ...
std::string DatPartName(const std::string& prefix, int index, bool rotating);

// .dat framing of one connector message.
std::vector<uint8_t> FrameDatRecord(uint8_t code, const std::vector<uint8_t>& body);

// One sidecar line per logged record (or per event such as a sent request).
struct SidecarEntry {
  std::string event = "record";  // "record", "request_sent", "reply_sent", "overrun", ...
  std::string role;              // "reply" (forward), "request" (reverse), "overheard_request",
                                 // "overheard_reply", "foreign", "" = unknown
  int64_t monotonic_ns = 0;
  int64_t realtime_ns = 0;
  std::optional<uint32_t> frame_length;
  std::optional<csi::MacAddress> mac;
  std::optional<uint32_t> packet_id;
  std::optional<std::string> neighbour;
  std::optional<double> latency_us;
  uint64_t overruns = 0;
  uint64_t bfee_gaps = 0;
  std::string file;     // .dat part the record went to ("" for events)
  uint64_t offset = 0;  // byte offset of the record in that part
};
std::string FormatSidecarLine(const SidecarEntry& entry);  // one JSON object, no newline

// Where a logger restarted over an existing .dat part resumes (docs/capture.md "Restart"). The part is
// walked by its framing alone ([BE16 L][code][L-1 bytes], any code, 1 <= L <= kMaxRecordLength):
// complete records are kept; a last record cut short, or a tail of zero bytes (a power loss), is torn
// and cut off; any other length field means the file is not a log this logger can continue (valid =
// false, 'problem' says what and where) and it is set aside, never written into.
struct DatResumePoint {
  bool valid = true;
  std::size_t keep_bytes = 0;               // the complete records' bytes, from offset 0
  std::vector<std::size_t> record_offsets;  // offset of each complete record, increasing
  std::size_t torn_bytes = 0;               // bytes after keep_bytes (cut off when valid)
  std::string problem;                      // when !valid: "length field L at offset O ..."
};
DatResumePoint ScanDatForResume(const uint8_t* data, std::size_t size);

// What the constructor found and did, for the service to report.
struct LoggerResume {
  std::string part;                       // the part appended to ("" = none existed: a new log)
  std::size_t kept_records = 0;           // its complete records, kept
  std::size_t torn_bytes_cut = 0;         // a torn last record cut off
  std::size_t sidecar_lines_dropped = 0;  // sidecar lines for records beyond the kept ones (or torn)
  std::vector<std::string> set_aside;     // "<old> -> <new>" for each file renamed aside, with why
};

class RotatingDatLogger {
 public:
  // Creates 'directory' files named from 'prefix'; a sidecar "<prefix>.jsonl" when 'sidecar'.
  // An existing log is continued, never truncated: its last part (see DatResumePoint) is appended to,
  // and the sidecar's lines for that part beyond its kept records are dropped, so every offset in the
  // sidecar is a record of the .dat. A part or sidecar that is not a log is renamed to "<name>.<n>"
  // (the first free n >= 1) and a new one started. Throws InputError naming the file on an I/O error.
  RotatingDatLogger(std::string directory, std::string prefix, RotationPolicy policy, bool sidecar);
  ~RotatingDatLogger();

  // Logs one record (rotating first when due) and flushes it. 'side' (optional) is completed with
  // file/offset/times and written to the sidecar.
  void Write(uint8_t code, const std::vector<uint8_t>& body, int64_t monotonic_ns, int64_t realtime_ns,
             SidecarEntry* side = nullptr);
  // Writes a sidecar-only event line.
  void WriteEvent(const SidecarEntry& entry);
  void Close();

  const std::vector<std::string>& files() const { return files_; }
  uint64_t records() const { return records_; }
  const LoggerResume& resume() const { return resume_; }
  // Paths (directory included) of the files renamed aside at start.
  const std::vector<std::string>& set_aside() const { return set_aside_paths_; }

 private:
  void Open(int64_t now_ns);
  void Resume(bool sidecar);
  std::string directory_;
  std::string prefix_;
  RotationPolicy policy_;
  std::unique_ptr<csi::DatWriter> writer_;
  int sidecar_fd_ = -1;
  int64_t opened_ns_ = 0;
  int64_t synced_ns_ = 0;
  int part_ = 0;
  uint64_t records_ = 0;
  std::vector<std::string> files_;
  bool resume_open_ = false;  // the first Open() appends to part_ (an existing part)
  LoggerResume resume_;
  std::vector<std::string> set_aside_paths_;
};

}  // namespace wsr::capture
