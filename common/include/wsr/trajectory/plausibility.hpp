#pragma once
// Physical plausibility of what arrives from other processes: positions within a bound, stamps not too far
// ahead of the receiver's clock, and a stream of poses that does not move faster than a robot can. Pure
// (the receiver's clock comes in as an argument); the services count what is refused (docs/configuration.md,
// "Inputs and their bounds").

#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "wsr/trajectory/trajectory.hpp"

namespace wsr::trajectory {

// |x|, |y|, |z| of any position accepted from the wire, m. 10 km holds any arena, building or campus with
// odometry drift, and keeps every steering phase (κ·x ≈ 232 rad/m × 1e4 m ≈ 2.3e6 rad at 5.5 GHz) inside
// the range where sin/cos reduce their argument cheaply; a 1e154 m position made one bearing take 34 s.
inline constexpr double kMaxAbsPositionM = 1e4;
// True when every coordinate is finite and within ±max_abs_m.
bool PositionWithinBounds(const Eigen::Vector3d& position_m, double max_abs_m = kMaxAbsPositionM);

// True when 'stamp_s' is more than 'max_ahead_s' ahead of 'now_s' (both seconds on the same clock's scale).
bool AheadOfClock(double stamp_s, double now_s, double max_ahead_s);

struct PoseGateLimits {
  double max_clock_ahead_s = 5.0;   // a pose stamped further ahead of the receiver's clock is refused
  double max_speed_m_per_s = 10.0;  // faster than any ground robot or indoor drone we carry
  double position_jitter_m = 0.05;  // allowed on top of speed x time: tracking noise between two poses
};

enum class PoseVerdict {
  kAccepted,
  kAheadOfClock,  // stamped more than max_clock_ahead_s ahead of the receiver
  kTooFast,       // further from the last accepted pose than max_speed x |dt| + jitter
};
const char* ToString(PoseVerdict verdict);

// One pose stream (one robot's antenna poses). A pose is compared with the last pose this gate accepted,
// never with a refused one, so one wild pose does not poison the next plausible one. A real jump (a
// relocalisation) of D metres is accepted once D / max_speed seconds have passed since the last accepted
// pose: the allowed distance grows with the time between them.
class PoseGate {
 public:
  explicit PoseGate(const PoseGateLimits& limits = {}) : limits_(limits) {}
  // 'now_s': the receiver's clock on the poses' scale (wall clock for a live stream).
  PoseVerdict Check(const PoseSample& pose, double now_s);
  const std::optional<PoseSample>& last_accepted() const { return last_; }

 private:
  PoseGateLimits limits_;
  std::optional<PoseSample> last_;
};

}  // namespace wsr::trajectory
