#pragma once
// Injection without lorcon: an AF_PACKET raw socket bound to the monitor interface (mon0); each
// frame is prefixed with a minimal radiotap header (wsr/capture/mpdu.hpp) and written with send().
// Needs CAP_NET_RAW. The dvm driver sends magic-MAC frames at monitor_tx_rate whatever radiotap says.

#include <string>

#include "radio/frame_sink.hpp"

namespace wsr::csi_capture {

class Mon0PacketSocketInjector : public FrameSink {
 public:
  // Throws CaptureSetupError naming the interface / missing CAP_NET_RAW.
  explicit Mon0PacketSocketInjector(const std::string& interface_name);
  ~Mon0PacketSocketInjector() override;
  Mon0PacketSocketInjector(const Mon0PacketSocketInjector&) = delete;
  Mon0PacketSocketInjector& operator=(const Mon0PacketSocketInjector&) = delete;

  bool Inject(const std::vector<uint8_t>& frame_with_fcs) override;
  std::string Describe() const override { return "AF_PACKET on " + interface_; }
  uint64_t failures() const { return failures_; }

 private:
  std::string interface_;
  int fd_ = -1;
  std::vector<uint8_t> buffer_;
  uint64_t failures_ = 0;
};

}  // namespace wsr::csi_capture
