#include "pairing_config.hpp"

#include "wsr/config/bearing_config.hpp"

namespace wsr::pairing_service {

PairingConfig LoadPairingConfig(const config::Node& s) {
  PairingConfig c;
  pairing::AssemblerOptions& a = c.assembler;
  a.idle_close_s = s.Double("idle_close_s", a.idle_close_s, 0.0, 3600.0);
  a.settle_s = s.Double("settle_s", a.settle_s, 0.0, 3600.0);
  // The same key and range as the bearing settings' (the window's motion is the aperture's).
  a.motion_threshold_m = s.Double("motion_threshold_m", a.motion_threshold_m, 0.0, config::kMaxMotionThresholdM);
  a.pre_motion_keep_s = s.Double("pre_motion_keep_s", a.pre_motion_keep_s, 0.0, 3600.0);
  a.reverse_wait_s = s.Double("reverse_wait_s", a.reverse_wait_s, 0.0, 3600.0);
  a.stale_neighbour_s = s.Double("stale_neighbour_s", a.stale_neighbour_s, 0.0, 3600.0);
  a.max_frames_per_stream = s.Int("max_frames_per_stream", a.max_frames_per_stream, 100, 10000000);
  a.max_poses = s.Int("max_poses", a.max_poses, 10, 10000000);
  a.part_interval_s = s.Double("part_interval_s", a.part_interval_s, 0.0, 60.0);
  trajectory::PoseGateLimits& g = c.pose_gate;
  g.max_clock_ahead_s = s.Double("max_pose_clock_ahead_s", g.max_clock_ahead_s, 0.0, 3600.0);
  g.max_speed_m_per_s = s.Double("max_speed_m_per_s", g.max_speed_m_per_s, 0.01, 1000.0);
  g.position_jitter_m = s.Double("pose_jitter_m", g.position_jitter_m, 0.0, 100.0);
  c.max_csi_clock_ahead_s = s.Double("max_csi_clock_ahead_s", c.max_csi_clock_ahead_s, 0.0, 3600.0);
  c.status_period_s = s.Double("status_period_s", c.status_period_s, 0.05, 60.0);
  if (a.idle_close_s == 0.0 && a.settle_s == 0.0) {
    s.Fail("idle_close_s", "idle_close_s and settle_s are both 0: windows would only close at a replay's end");
  }
  s.Close();
  return c;
}

pairing::RobotLinks LinksOf(const config::RobotConfig& robot) {
  pairing::RobotLinks links;
  links.name = robot.name;
  links.mac = robot.mac;
  for (const auto& nb : robot.neighbours) links.neighbours.push_back({nb.name, nb.mac});
  return links;
}

}  // namespace wsr::pairing_service
