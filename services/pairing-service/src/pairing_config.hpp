#pragma once
// The pairing-service's section of a robot's config (pairing_service:), DDS-free so that it is
// testable alone. When a motion window closes and a link is released: window_assembler.hpp.

#include "wsr/config/node.hpp"

namespace wsr::pairing_service {

struct PairingConfig {
  double idle_close_s = 0.5;  // close when own CSI and poses have both been silent this long
  double settle_s = 0.0;      // close after moving, once still for this long (0 = off: replays)
  double motion_threshold_m = 0.006;
  double pre_motion_keep_s = 1.0;  // settle mode: still data kept before the motion starts
  double reverse_wait_s = 2.0;     // after closing, wait at most this long for neighbours' frames
  double stale_neighbour_s = 1.0;  // a neighbour silent this long at close "stopped"
  int max_frames_per_stream = 50000;
  int max_poses = 100000;
  double status_period_s = 1.0;
};

// Reads and closes the section.
PairingConfig LoadPairingConfig(const config::Node& section);

}  // namespace wsr::pairing_service
