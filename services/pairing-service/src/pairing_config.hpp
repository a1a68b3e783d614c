#pragma once
// The pairing-service's section of a robot's config (pairing_service:), DDS-free so that it is
// testable alone. When a motion window closes and a link is released: wsr/pairing/window_assembler.hpp.

#include "wsr/config/node.hpp"
#include "wsr/config/robot_config.hpp"
#include "wsr/pairing/window_assembler.hpp"

namespace wsr::pairing_service {

struct PairingConfig {
  pairing::AssemblerOptions assembler;  // idle_close_s, settle_s, motion_threshold_m, ... (same keys)
  double status_period_s = 1.0;
};

// Reads and closes the section.
PairingConfig LoadPairingConfig(const config::Node& section);

// The links the assembler pairs: this robot and its configured neighbours.
pairing::RobotLinks LinksOf(const config::RobotConfig& robot);

}  // namespace wsr::pairing_service
