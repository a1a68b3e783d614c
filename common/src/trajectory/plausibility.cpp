#include "wsr/trajectory/plausibility.hpp"

#include <cmath>

namespace wsr::trajectory {

bool PositionWithinBounds(const Eigen::Vector3d& p, double max_abs_m) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(p[i]) || std::abs(p[i]) > max_abs_m) return false;
  }
  return true;
}

bool AheadOfClock(double stamp_s, double now_s, double max_ahead_s) { return stamp_s - now_s > max_ahead_s; }

const char* ToString(PoseVerdict verdict) {
  switch (verdict) {
    case PoseVerdict::kAccepted:
      return "accepted";
    case PoseVerdict::kAheadOfClock:
      return "ahead of the receiver's clock";
    case PoseVerdict::kTooFast:
      return "faster than the maximum speed";
  }
  return "?";
}

PoseVerdict PoseGate::Check(const PoseSample& pose, double now_s) {
  if (AheadOfClock(pose.t_s, now_s, limits_.max_clock_ahead_s)) return PoseVerdict::kAheadOfClock;
  if (last_) {
    const double dt_s = std::abs(pose.t_s - last_->t_s);
    const double allowed_m = limits_.max_speed_m_per_s * dt_s + limits_.position_jitter_m;
    if ((pose.position_m - last_->position_m).norm() > allowed_m) return PoseVerdict::kTooFast;
  }
  // An older pose (out of order) is plausible but not the new reference: the trajectory's consumer
  // decides what to do with it.
  if (!last_ || pose.t_s >= last_->t_s) last_ = pose;
  return PoseVerdict::kAccepted;
}

}  // namespace wsr::trajectory
