#pragma once
// One fixed position at a fixed rate, stamped with the wall clock (a robot that does not move, or a
// stand-in for a pose source in tests). No antenna offset: the position is the antenna's.

#include <cstdint>

#include "sources/pose_source.hpp"

namespace wsr::pose_provider {

class StaticPoseSource : public PoseSource {
 public:
  explicit StaticPoseSource(StaticPoseConfig config);

  PoseSourceKind kind() const override { return PoseSourceKind::kStatic; }
  std::optional<trajectory::PoseSample> Next(std::chrono::milliseconds timeout) override;
  PoseSourceStats stats() const override { return stats_; }
  std::string Describe() const override { return "static position"; }

 private:
  StaticPoseConfig config_;
  int64_t period_ns_;
  int64_t next_ns_ = 0;  // MonotonicNs at which the next pose is due (0 = at once)
  PoseSourceStats stats_;
};

}  // namespace wsr::pose_provider
