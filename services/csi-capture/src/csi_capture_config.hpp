#pragma once
// csi-capture's section of a robot's config (csi_capture:), DDS-free so that it is testable alone:
// the plain service keys, the CSI source (`source:` picks one; each kind has its own sub-section, and
// every sub-section present is validated), and the radio side (docs/capture.md "Configuration"): the
// kernel mode, the round-robin requester with its channel token, the user-space responder (stock
// kernels), the .dat logger, and the loopback air (source: loopback_radio). Keys carry their units.
// The structs it fills live with what they configure: each source's in src/sources/, the radio's in
// src/radio/radio_session.hpp.

#include <string>
#include <utility>
#include <vector>

#include "radio/radio_session.hpp"
#include "sources/source_factory.hpp"
#include "wsr/config/node.hpp"
#include "wsr/config/robot_config.hpp"

namespace wsr::csi_capture {

// "dat_replay", "netlink", "simulated", "loopback_radio".
const std::vector<std::pair<std::string, CsiSourceKind>>& CsiSourceChoices();

struct CsiCaptureConfig {
  int wait_for_readers = 0;  // start only once this many readers matched (0 = at once)
  double wait_for_readers_timeout_s = 10.0;
  bool exit_at_end = false;  // exit when a finite source is done (else stay up, FINISHED)
  double status_period_s = 1.0;
  std::string frame_id = "base_link";  // header.frame_id of the CSI frames: the capturing robot's body (REP-105)
  SourceConfig source;                 // source.kind: the one that runs (csi_capture.source)
  RadioSettings radio;                 // used with netlink and loopback_radio
  // The radio loop runs for the loopback air always, for netlink when the radio is configured.
  bool RunsRadio() const {
    return source.kind == CsiSourceKind::kLoopbackRadio || (source.kind == CsiSourceKind::kNetlink && radio.Active());
  }
};

// Reads and closes the section (and, for source: simulated, loads the scenario). With source
// loopback_radio, 'robot' must be on the air and the air supplies radio defaults: own ack_len and the
// requester's neighbours (every other robot on the air).
CsiCaptureConfig LoadCsiCaptureConfig(const config::Node& section, const config::RobotConfig& robot);

}  // namespace wsr::csi_capture
