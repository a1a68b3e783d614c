#pragma once
// The aoa-engine's section of a robot's config (aoa_engine:), DDS-free so that it is testable alone.
// Its bearing settings are the `bearing:` sub-section (wsr/config/bearing_config.hpp).

#include <string>

#include "wsr/config/node.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

namespace wsr::aoa_engine {

struct AoaEngineConfig {
  pipeline::BearingConfig bearing;  // aoa_engine.bearing (the core's defaults, as `wsr aoa`)
  bool auto_publish = true;         // a bearing (request_id 0) per link after every motion window
  double default_timeout_s = 30.0;  // for requests with timeout_s = 0
  int max_pending_requests = 256;
  // Of those, what one requesting participant (DDS GUID prefix) may hold: one flooder cannot take them all.
  int max_pending_per_participant = 32;
  int windows_per_neighbour = 4;
  // Links whose profile is summed while their window's parts arrive (pipeline::StreamingBearing), so that
  // only the last block is left at the close. Each costs ≈ 4 floats per grid cell and channel (≈ 4.5 MB
  // on the default grid) while its window is open; further links are computed at the close. 0 = off.
  int max_streaming_links = 4;
  // An open window's parts are held until its close: at most this many pairs (≈ 0.5 kB each) and poses.
  int max_open_window_pairs = 50000;
  int max_open_window_poses = 100000;
  // A request stamped further ahead of this robot's clock is refused (BAD_REQUEST): its deadline would
  // hold a pending slot that long. Requesters' clocks are other machines' (NTP-close, not equal).
  // The same bound holds for a link window's last_packet_received (pairing-service host's clock).
  double max_clock_ahead_s = 60.0;
  double status_period_s = 1.0;
  std::string frame_id = "odom";  // the trajectory frame the azimuths are in, when the poses name none
};

// Reads and closes the section.
AoaEngineConfig LoadAoaEngineConfig(const config::Node& section);

}  // namespace wsr::aoa_engine
