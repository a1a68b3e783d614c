#pragma once
// Chooses the CsiSource from the `csi_capture.source:` key. Each kind has its own sub-section:
//   dat_replay      (this service)          csi_capture.dat_replay.{file, speed_factor, ...}
//   netlink         (src/sources/, when built in)  csi_capture.netlink.{group, receive_buffer_bytes, ...}
//   simulated       (src/simulated_source)  csi_capture.simulated.{scenario_file, robot, speed_factor,
//   start_at_unix_ms} loopback_radio  (src/radio/)            csi_capture.loopback_radio.{t0_unix_ms, robots, ...}
//   (radio_config.hpp)

#include <memory>
#include <string>
#include <vector>

#include "wsr/capture/csi_source.hpp"
#include "wsr/dds/codes.hpp"
#include "wsr/service/config.hpp"

namespace wsr::capture {

const std::vector<std::string>& KnownSourceKinds();
// Throws ConfigError for an unknown or unavailable kind or a bad sub-section, InputError for a file
// that cannot be read.
std::unique_ptr<CsiSource> MakeCsiSource(const service::ConfigNode& csi_capture_section,
                                         const service::RobotConfig& robot, dds::SourceKind* kind);

}  // namespace wsr::capture
