#include "localizer_config.hpp"

namespace wsr::localizer {

LocalizerConfig LoadLocalizerConfig(const config::Node& s, const config::RobotConfig& robot) {
  LocalizerConfig c;
  const std::string src = s.Choice("neighbour_positions", {"config", "pose_topics"}, "config");
  c.positions_from_pose_topics = src == "pose_topics";
  if (!c.positions_from_pose_topics) {
    bool any = false;
    for (const auto& nb : robot.neighbours) any = any || nb.position_m.has_value();
    // Neighbours without a known position (other moving robots) simply give no ray.
    if (!any && !robot.neighbours.empty()) {
      s.Fail("neighbour_positions", "'config' needs robot.neighbours[].position_m for at least one neighbour");
    }
  }
  c.variance_threshold = s.Double("variance_threshold", c.variance_threshold, 0.0, 10.0);
  c.azimuth_offset_deg = s.Double("azimuth_offset_deg", 0.0, -360.0, 360.0);
  c.options.min_rays = s.Int("min_rays", c.options.min_rays, 2, 1000);
  c.options.min_angle_spread_deg = s.Double("min_angle_spread_deg", c.options.min_angle_spread_deg, 0.0, 180.0);
  c.options.max_behind_m = s.Double("max_behind_m", c.options.max_behind_m, 0.0, 1000.0);
  c.windows_kept = s.Int("windows_kept", c.windows_kept, 1, 1000);
  c.status_period_s = s.Double("status_period_s", c.status_period_s, 0.05, 60.0);
  c.frame_id = s.String("frame_id", c.frame_id);
  s.Close();
  return c;
}

}  // namespace wsr::localizer
