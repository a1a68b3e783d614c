#include "pairing_config.hpp"

#include "wsr/config/bearing_config.hpp"

namespace wsr::pairing_service {

PairingConfig LoadPairingConfig(const config::Node& s) {
  PairingConfig c;
  c.idle_close_s = s.Double("idle_close_s", c.idle_close_s, 0.0, 3600.0);
  c.settle_s = s.Double("settle_s", c.settle_s, 0.0, 3600.0);
  // The same key and range as the bearing settings' (the window's motion is the aperture's).
  c.motion_threshold_m = s.Double("motion_threshold_m", c.motion_threshold_m, 0.0, config::kMaxMotionThresholdM);
  c.pre_motion_keep_s = s.Double("pre_motion_keep_s", c.pre_motion_keep_s, 0.0, 3600.0);
  c.reverse_wait_s = s.Double("reverse_wait_s", c.reverse_wait_s, 0.0, 3600.0);
  c.stale_neighbour_s = s.Double("stale_neighbour_s", c.stale_neighbour_s, 0.0, 3600.0);
  c.max_frames_per_stream = s.Int("max_frames_per_stream", c.max_frames_per_stream, 100, 10000000);
  c.max_poses = s.Int("max_poses", c.max_poses, 10, 10000000);
  c.status_period_s = s.Double("status_period_s", c.status_period_s, 0.05, 60.0);
  if (c.idle_close_s == 0.0 && c.settle_s == 0.0) {
    s.Fail("idle_close_s", "idle_close_s and settle_s are both 0: windows would only close at a replay's end");
  }
  s.Close();
  return c;
}

}  // namespace wsr::pairing_service
