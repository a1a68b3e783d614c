#include "wsr/capture/dat_logger.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "wsr/core/error.hpp"

namespace wsr::capture {
namespace {

bool Exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::vector<uint8_t> ReadAllBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the existing log: " + std::strerror(errno));
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": read error");
  return bytes;
}

// Renames 'path' to "<path>.<n>", the first n >= 1 not taken; RENAME_NOREPLACE: never over a file.
std::string SetAside(const std::string& path) {
  for (int n = 1;; ++n) {
    const std::string to = path + "." + std::to_string(n);
    if (::renameat2(AT_FDCWD, path.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return to;
    if (errno != EEXIST) throw InputError(path + ": cannot rename it aside to " + to + ": " + std::strerror(errno));
  }
}

std::string BaseName(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// Replaces 'path' by 'text' atomically (a temporary file, fsync, rename).
void ReplaceFile(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(tmp + ": cannot create: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw InputError(tmp + ": write failed: " + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    throw InputError(path + ": cannot replace it with " + tmp + ": " + std::strerror(errno));
  }
}

}  // namespace

DatResumePoint ScanDatForResume(const uint8_t* data, std::size_t size) {
  DatResumePoint out;
  std::size_t pos = 0;
  while (pos < size) {
    if (size - pos < 2) break;  // a length field cut in half: torn
    const std::size_t l = (static_cast<std::size_t>(data[pos]) << 8) | data[pos + 1];
    if (l == 0) {
      if (std::all_of(data + pos, data + size, [](uint8_t b) { return b == 0; })) break;  // zero tail: torn
    }
    if (l == 0 || l > csi::kMaxRecordLength) {
      out.valid = false;
      out.keep_bytes = pos;
      out.problem = "length field " + std::to_string(l) + " at offset " + std::to_string(pos) + " is no record's (1.." +
                    std::to_string(csi::kMaxRecordLength) + "): not a .dat log";
      return out;
    }
    if (pos + 2 + l > size) break;  // the last record cut short: torn
    out.record_offsets.push_back(pos);
    pos += 2 + l;
  }
  out.keep_bytes = pos;
  out.torn_bytes = size - pos;
  return out;
}

bool ShouldRotate(const RotationPolicy& policy, uint64_t bytes_in_file, int64_t opened_ns, int64_t now_ns,
                  std::size_t next_record_bytes) {
  if (bytes_in_file == 0) return false;  // never leave an empty part behind
  if (policy.max_bytes > 0 && bytes_in_file + next_record_bytes > policy.max_bytes) return true;
  if (policy.max_duration_ns > 0 && now_ns - opened_ns >= policy.max_duration_ns) return true;
  return false;
}

std::string DatPartName(const std::string& prefix, int index, bool rotating) {
  if (!rotating) return prefix + ".dat";
  char buf[16];
  std::snprintf(buf, sizeof(buf), "-%04d.dat", index);
  return prefix + buf;
}

std::vector<uint8_t> FrameDatRecord(uint8_t code, const std::vector<uint8_t>& body) {
  const std::size_t len = body.size() + 1;
  std::vector<uint8_t> out;
  out.reserve(2 + len);
  out.push_back(static_cast<uint8_t>(len >> 8));
  out.push_back(static_cast<uint8_t>(len));
  out.push_back(code);
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

std::string FormatSidecarLine(const SidecarEntry& e) {
  nlohmann::json j;
  j["event"] = e.event;
  if (!e.role.empty()) j["role"] = e.role;
  j["mono_ns"] = e.monotonic_ns;
  j["real_ns"] = e.realtime_ns;
  if (e.frame_length) j["frame_len"] = *e.frame_length;
  if (e.mac) j["mac"] = csi::FormatMac(*e.mac);
  if (e.packet_id) j["id"] = *e.packet_id;
  if (e.neighbour) j["neighbour"] = *e.neighbour;
  if (e.latency_us) j["latency_us"] = *e.latency_us;
  j["overruns"] = e.overruns;
  j["bfee_gaps"] = e.bfee_gaps;
  if (!e.file.empty()) {
    j["file"] = e.file;
    j["offset"] = e.offset;
  }
  return j.dump();
}

RotatingDatLogger::RotatingDatLogger(std::string directory, std::string prefix, RotationPolicy policy, bool sidecar)
    : directory_(std::move(directory)), prefix_(std::move(prefix)), policy_(policy) {
  Resume(sidecar);
  if (sidecar) {
    const std::string path = directory_ + "/" + prefix_ + ".jsonl";
    sidecar_fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (sidecar_fd_ < 0) throw InputError(path + ": cannot create sidecar: " + std::strerror(errno));
  }
}

RotatingDatLogger::~RotatingDatLogger() { Close(); }

void RotatingDatLogger::Resume(bool sidecar) {
  // The part to continue: the last one present (a restart after a crash or a stop).
  int last = -1;
  if (policy_.rotates()) {
    for (int k = 0; Exists(directory_ + "/" + DatPartName(prefix_, k, true)); ++k) last = k;
  } else if (Exists(directory_ + "/" + DatPartName(prefix_, 0, false))) {
    last = 0;
  }
  std::string part_name;
  std::string aside_name;  // the part's new name when it was set aside
  DatResumePoint point;
  if (last >= 0) {
    part_ = last;
    part_name = DatPartName(prefix_, last, policy_.rotates());
    const std::string path = directory_ + "/" + part_name;
    const std::vector<uint8_t> bytes = ReadAllBytes(path);
    point = ScanDatForResume(bytes.data(), bytes.size());
    if (!point.valid) {
      const std::string to = SetAside(path);
      set_aside_paths_.push_back(to);
      resume_.set_aside.push_back(path + " -> " + to + ": " + point.problem);
      aside_name = BaseName(to);
    } else {
      if (point.torn_bytes > 0 && ::truncate(path.c_str(), static_cast<off_t>(point.keep_bytes)) != 0) {
        throw InputError(path + ": cannot cut its torn last record: " + std::strerror(errno));
      }
      resume_open_ = true;
      resume_.part = part_name;
      resume_.kept_records = point.record_offsets.size();
      resume_.torn_bytes_cut = point.torn_bytes;
    }
  }
  const std::string side_path = directory_ + "/" + prefix_ + ".jsonl";
  if (!sidecar || !Exists(side_path)) return;
  const std::vector<uint8_t> raw = ReadAllBytes(side_path);
  const std::string text(raw.begin(), raw.end());
  std::string kept;
  bool changed = false;
  std::size_t start = 0;
  std::size_t line_no = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {  // a line cut off by the kill: never complete
      ++resume_.sidecar_lines_dropped;
      changed = true;
      break;
    }
    ++line_no;
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      const std::string to = SetAside(side_path);
      set_aside_paths_.push_back(to);
      resume_.set_aside.push_back(side_path + " -> " + to + ": line " + std::to_string(line_no) +
                                  " is not a JSON object: not a sidecar");
      resume_.sidecar_lines_dropped = 0;
      return;
    }
    const auto file = j.find("file");
    if (part_name.empty() || file == j.end() || !file->is_string() || file->get<std::string>() != part_name) {
      kept += line + "\n";
      continue;
    }
    if (!aside_name.empty()) {  // its part was set aside: the line follows it
      j["file"] = aside_name;
      kept += j.dump() + "\n";
      changed = true;
      continue;
    }
    const auto offset = j.find("offset");
    const bool is_record =
        offset != j.end() && offset->is_number_unsigned() &&
        std::binary_search(point.record_offsets.begin(), point.record_offsets.end(), offset->get<std::size_t>());
    if (is_record) {
      kept += line + "\n";
    } else {
      ++resume_.sidecar_lines_dropped;
      changed = true;
    }
  }
  if (changed) ReplaceFile(side_path, kept);
}

void RotatingDatLogger::Open(int64_t now_ns) {
  const bool append = resume_open_;
  resume_open_ = false;
  if (writer_) {
    writer_->Flush();
    ++part_;
  }
  // A new part never replaces a file: with rotation, skip part numbers already taken (e.g. a later
  // part kept after an earlier one was moved away).
  while (!append && policy_.rotates() && Exists(directory_ + "/" + DatPartName(prefix_, part_, true))) ++part_;
  const std::string name = DatPartName(prefix_, part_, policy_.rotates());
  writer_ = std::make_unique<csi::DatWriter>(directory_ + "/" + name, append);
  files_.push_back(name);
  opened_ns_ = now_ns;
  synced_ns_ = now_ns;
}

void RotatingDatLogger::Write(uint8_t code, const std::vector<uint8_t>& body, int64_t monotonic_ns, int64_t realtime_ns,
                              SidecarEntry* side) {
  const std::vector<uint8_t> framed = FrameDatRecord(code, body);
  if (!writer_) Open(monotonic_ns);
  // A resumed part may already be full.
  if (ShouldRotate(policy_, writer_->bytes_written(), opened_ns_, monotonic_ns, framed.size())) Open(monotonic_ns);
  const uint64_t offset = writer_->bytes_written();
  writer_->WriteRaw(framed.data(), framed.size());
  if (monotonic_ns - synced_ns_ >= policy_.sync_interval_ns) {
    writer_->Flush();
    synced_ns_ = monotonic_ns;
  }
  ++records_;
  if (side) {
    side->file = files_.back();
    side->offset = offset;
    side->monotonic_ns = monotonic_ns;
    side->realtime_ns = realtime_ns;
    WriteEvent(*side);
  }
}

void RotatingDatLogger::WriteEvent(const SidecarEntry& entry) {
  if (sidecar_fd_ < 0) return;
  const std::string line = FormatSidecarLine(entry) + "\n";
  // One write() per line: a line is never interleaved or torn by a signal between lines.
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(sidecar_fd_, line.data() + done, line.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // the sidecar is best effort; the .dat is what matters
    }
    done += static_cast<std::size_t>(n);
  }
}

void RotatingDatLogger::Close() {
  if (writer_) {
    writer_->Flush();
    writer_.reset();
  }
  if (sidecar_fd_ >= 0) {
    ::close(sidecar_fd_);
    sidecar_fd_ = -1;
  }
}

}  // namespace wsr::capture
