#include "radio/packet_id_state_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "sources/capture_error.hpp"
#include "wsr/capture/scheduler.hpp"

namespace wsr::csi_capture {

uint32_t PacketIdStateFile::Load() const {
  std::ifstream in(path_);
  if (!in) {
    if (errno == ENOENT) return capture::kFirstPacketId;
    throw CaptureSetupError(path_ + ": cannot read packet-id state: " + std::strerror(errno));
  }
  std::string key;
  long long value = -1;
  std::string rest;
  in >> key >> value;
  in >> rest;
  if (key != "next_packet_id" || !rest.empty() || value < capture::kFirstPacketId || value > capture::kMaxPacketId) {
    throw CaptureSetupError(path_ +
                            ": malformed packet-id state (expected 'next_packet_id N' with 2 <= N < 2^31); "
                            "fix or remove it only if no log of this requester will be paired with new ones");
  }
  return static_cast<uint32_t>(value);
}

void PacketIdStateFile::Store(uint32_t next_id) const {
  const std::string tmp = path_ + ".tmp";
  const std::string text = "next_packet_id " + std::to_string(next_id) + "\n";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw CaptureSetupError(tmp + ": cannot write packet-id state: " + std::strerror(errno));
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) && ::fsync(fd) == 0;
  ::close(fd);
  if (!ok || ::rename(tmp.c_str(), path_.c_str()) != 0) {
    throw CaptureSetupError(path_ + ": cannot store packet-id state: " + std::strerror(errno));
  }
  const std::size_t slash = path_.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path_.substr(0, slash);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace wsr::csi_capture
