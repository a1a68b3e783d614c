#pragma once
// Where outgoing frames go: mon0 (AF_PACKET), the loopback air, or nowhere.
// Frames are passed as the receiver will see them, FCS included; a hardware sink strips the FCS
// because the NIC appends its own.

#include <cstdint>
#include <string>
#include <vector>

namespace wsr::csi_capture {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Sends one frame (single shot, no retry). False when the frame could not be handed over.
  virtual bool Inject(const std::vector<uint8_t>& frame_with_fcs) = 0;
  virtual std::string Describe() const = 0;
};

class NullSink : public FrameSink {
 public:
  bool Inject(const std::vector<uint8_t>&) override {
    ++frames_;
    return true;
  }
  std::string Describe() const override { return "null sink"; }
  uint64_t frames() const { return frames_; }

 private:
  uint64_t frames_ = 0;
};

}  // namespace wsr::csi_capture
