#pragma once
// The localizer's section of a robot's config (localizer:), DDS-free so that it is testable alone.

#include <string>

#include "wsr/config/node.hpp"
#include "wsr/config/robot_config.hpp"
#include "wsr/localization/ray_intersection.hpp"

namespace wsr::localizer {

struct LocalizerConfig {
  bool positions_from_pose_topics = false;  // else robot.neighbours[].position_m
  double variance_threshold = 0.9;          // reject bearings with profile variance >= this
  double azimuth_offset_deg = 0.0;          // trajectory frame → world frame rotation
  localization::LocalizationOptions options;
  int windows_kept = 8;
  double status_period_s = 1.0;
  std::string frame_id = "map";  // the neighbours' positions' frame (REP-105)
};

// Reads and closes the section; 'robot' for the check that config positions exist.
LocalizerConfig LoadLocalizerConfig(const config::Node& section, const config::RobotConfig& robot);

}  // namespace wsr::localizer
