#pragma once
// The pairing-service's section of a robot's config (pairing_service:), DDS-free so that it is
// testable alone. When a motion window closes and a link is released: wsr/pairing/window_assembler.hpp.

#include "wsr/config/node.hpp"
#include "wsr/config/robot_config.hpp"
#include "wsr/pairing/window_assembler.hpp"
#include "wsr/trajectory/plausibility.hpp"

namespace wsr::pairing_service {

struct PairingConfig {
  // idle_close_s, settle_s, motion_threshold_m, part_interval_s, ... (same keys): the core's defaults.
  // Parts stay off by default: with the complete window still sent at the close they made the live
  // latency no better on the teams measured (docs/performance.md, "Streaming").
  pairing::AssemblerOptions assembler;
  // This robot's poses: max_pose_clock_ahead_s, max_speed_m_per_s, pose_jitter_m.
  trajectory::PoseGateLimits pose_gate;
  // A CSI record whose host time is further ahead of this host's clock is refused: neighbours' clocks
  // are other machines' (unsynchronised by up to a minute in the dataset), so wider than the poses'.
  double max_csi_clock_ahead_s = 60.0;
  double status_period_s = 1.0;
};

// Reads and closes the section.
PairingConfig LoadPairingConfig(const config::Node& section);

// The links the assembler pairs: this robot and its configured neighbours.
pairing::RobotLinks LinksOf(const config::RobotConfig& robot);

}  // namespace wsr::pairing_service
