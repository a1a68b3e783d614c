#pragma once
// Persists the requester's next packet id across restarts: one line "next_packet_id N" in a small
// state file, replaced atomically (write temp, fsync, rename, fsync directory) so that a crash
// leaves either the old or the new value, never a torn one. The scheduler reserves ids in blocks,
// so this is written once per block, not per packet.

#include <cstdint>
#include <string>

namespace wsr::csi_capture {

class PacketIdStateFile {
 public:
  explicit PacketIdStateFile(std::string path) : path_(std::move(path)) {}
  // kFirstPacketId when the file does not exist; throws CaptureSetupError naming the file when it
  // exists but is unreadable or malformed (reusing ids would silently break pairing).
  uint32_t Load() const;
  // Throws CaptureSetupError naming the file on any failure.
  void Store(uint32_t next_id) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace wsr::csi_capture
