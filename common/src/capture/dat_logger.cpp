#include "wsr/capture/dat_logger.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <nlohmann/json.hpp>

#include "wsr/core/error.hpp"

namespace wsr::capture {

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
  if (sidecar) {
    const std::string path = directory_ + "/" + prefix_ + ".jsonl";
    sidecar_fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (sidecar_fd_ < 0) throw InputError(path + ": cannot create sidecar: " + std::strerror(errno));
  }
}

RotatingDatLogger::~RotatingDatLogger() { Close(); }

void RotatingDatLogger::Open(int64_t now_ns) {
  if (writer_) {
    writer_->Flush();
    ++part_;
  }
  const std::string name = DatPartName(prefix_, part_, policy_.rotates());
  writer_ = std::make_unique<csi::DatWriter>(directory_ + "/" + name);
  files_.push_back(name);
  opened_ns_ = now_ns;
  synced_ns_ = now_ns;
}

void RotatingDatLogger::Write(uint8_t code, const std::vector<uint8_t>& body, int64_t monotonic_ns, int64_t realtime_ns,
                              SidecarEntry* side) {
  const std::vector<uint8_t> framed = FrameDatRecord(code, body);
  if (!writer_ || ShouldRotate(policy_, writer_->bytes_written(), opened_ns_, monotonic_ns, framed.size())) {
    Open(monotonic_ns);
  }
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
