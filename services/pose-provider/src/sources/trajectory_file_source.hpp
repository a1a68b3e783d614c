#pragma once
// A recorded trajectory replayed at its recorded pace (wsr::service::ReplayClock), antenna offset
// applied to the whole file when it is read.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "sources/pose_source.hpp"
#include "wsr/service/replay_clock.hpp"

namespace wsr::pose_provider {

class TrajectoryFileSource : public PoseSource {
 public:
  // Reads the file; throws InputError naming it when it cannot be read or holds no pose.
  TrajectoryFileSource(TrajectoryFileConfig config, const Eigen::Vector3d& antenna_offset_m);

  PoseSourceKind kind() const override { return PoseSourceKind::kTrajectoryFile; }
  std::optional<trajectory::PoseSample> Next(std::chrono::milliseconds timeout) override;
  bool Waiting() const override { return waiting_; }
  bool AtEnd() const override { return next_ >= poses_.size(); }
  PoseSourceStats stats() const override { return stats_; }
  std::string Describe() const override { return "replay " + config_.path; }

  const std::vector<trajectory::PoseSample>& poses() const { return poses_; }

 private:
  TrajectoryFileConfig config_;
  std::vector<trajectory::PoseSample> poses_;
  std::size_t next_ = 0;
  std::optional<service::ReplayClock> clock_;  // anchored at the first Next()
  bool waiting_ = false;
  PoseSourceStats stats_;
};

}  // namespace wsr::pose_provider
