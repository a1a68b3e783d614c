#include "wsr/service/replay_clock.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wsr::service {

int64_t ReplayClock::DueWallNs(double t_s) const {
  if (!paced()) return start_wall_ns_;
  const double offset_s = std::max(0.0, (t_s - reference_time_s_) / speed_factor_);
  return start_wall_ns_ + static_cast<int64_t>(std::llround(offset_s * 1e9));
}

double ReplayClock::DataTimeAt(int64_t wall_ns) const {
  if (wall_ns < start_wall_ns_) return reference_time_s_;
  if (!paced()) return std::numeric_limits<double>::infinity();
  return reference_time_s_ + static_cast<double>(wall_ns - start_wall_ns_) * 1e-9 * speed_factor_;
}

}  // namespace wsr::service
