#include "aoa_engine_config.hpp"

#include "wsr/config/bearing_config.hpp"

namespace wsr::aoa_engine {

AoaEngineConfig LoadAoaEngineConfig(const config::Node& s) {
  AoaEngineConfig c;
  if (const auto b = s.OptionalChild("bearing")) c.bearing = config::LoadBearingConfig(*b);
  c.auto_publish = s.Bool("auto_publish", c.auto_publish);
  c.default_timeout_s = s.Double("default_timeout_s", c.default_timeout_s, 0.1, 3600.0);
  c.max_pending_requests = s.Int("max_pending_requests", c.max_pending_requests, 1, 100000);
  c.max_pending_per_participant =
      s.Int("max_pending_per_participant", c.max_pending_per_participant, 1, c.max_pending_requests);
  c.windows_per_neighbour = s.Int("windows_per_neighbour", c.windows_per_neighbour, 1, 1000);
  c.max_streaming_links = s.Int("max_streaming_links", c.max_streaming_links, 0, 1000);
  c.max_open_window_pairs = s.Int("max_open_window_pairs", c.max_open_window_pairs, 1, 1000000);
  c.max_open_window_poses = s.Int("max_open_window_poses", c.max_open_window_poses, 1, 10000000);
  c.max_clock_ahead_s = s.Double("max_clock_ahead_s", c.max_clock_ahead_s, 0.0, 3600.0);
  c.status_period_s = s.Double("status_period_s", c.status_period_s, 0.05, 60.0);
  c.frame_id = s.String("frame_id", c.frame_id);
  s.Close();
  return c;
}

}  // namespace wsr::aoa_engine
