#pragma once
// Makes the CsiSource that csi_capture.source chose, from the loaded config (csi_capture_config.hpp):
//   dat_replay      (this service)                 csi_capture.dat_replay.{file, speed_factor, ...}
//   netlink         (src/sources/, when built in)  csi_capture.netlink.{group, receive_buffer_bytes, ...}
//   simulated       (src/simulated_source)         csi_capture.simulated.{scenario_file, robot, ...}
//   loopback_radio  (src/radio/)                   csi_capture.loopback_radio.{t0_unix_ms, robots, ...}

#include <memory>

#include "csi_capture_config.hpp"
#include "wsr/capture/csi_source.hpp"
#include "wsr/dds/codes.hpp"

namespace wsr::capture {

// Throws InputError for a file that cannot be read, CaptureSetupError for an OS resource.
std::unique_ptr<CsiSource> MakeCsiSource(const csi_capture::CsiCaptureConfig& config, dds::SourceKind* kind);

}  // namespace wsr::capture
