#include "sources/static_pose_source.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "wsr/core/clock.hpp"

namespace wsr::pose_provider {

StaticPoseSource::StaticPoseSource(StaticPoseConfig config)
    : config_(config), period_ns_(static_cast<int64_t>(std::llround(1e9 / config.rate_hz))) {}

std::optional<trajectory::PoseSample> StaticPoseSource::Next(std::chrono::milliseconds timeout) {
  const int64_t now_ns = MonotonicNs();
  if (next_ns_ == 0) next_ns_ = now_ns;
  if (now_ns < next_ns_) {
    const int64_t wait_ns =
        std::min<int64_t>(next_ns_ - now_ns, std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count());
    std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns));
    return std::nullopt;
  }
  // After a stall, resume the rate from now instead of publishing the missed poses in a burst.
  next_ns_ = std::max(next_ns_ + period_ns_, now_ns);
  trajectory::PoseSample p;
  p.t_s = static_cast<double>(WallClockNs()) * 1e-9;
  p.position_m = config_.position_m;
  ++stats_.received;
  return p;
}

}  // namespace wsr::pose_provider
