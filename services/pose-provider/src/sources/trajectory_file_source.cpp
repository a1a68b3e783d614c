#include "sources/trajectory_file_source.hpp"

#include <algorithm>
#include <thread>

#include "wsr/core/clock.hpp"
#include "wsr/core/error.hpp"

namespace wsr::pose_provider {

TrajectoryFileSource::TrajectoryFileSource(TrajectoryFileConfig config, const Eigen::Vector3d& antenna_offset_m)
    : config_(std::move(config)),
      poses_(trajectory::ApplyAntennaOffset(trajectory::ReadTrajectoryFile(config_.path, config_.format),
                                            antenna_offset_m)) {
  if (poses_.empty()) throw InputError(config_.path + ": no poses");
  if (config_.reference_time_s <= 0.0) config_.reference_time_s = poses_.front().t_s;
}

std::optional<trajectory::PoseSample> TrajectoryFileSource::Next(std::chrono::milliseconds timeout) {
  if (AtEnd()) {
    std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(20)));
    return std::nullopt;
  }
  if (!clock_) {
    const int64_t start_ns = config_.start_at_unix_ms > 0 ? config_.start_at_unix_ms * 1000000 : WallClockNs();
    clock_.emplace(config_.reference_time_s, config_.speed_factor, start_ns);
  }
  const int64_t due_ns = clock_->DueWallNs(poses_[next_].t_s);
  const int64_t now_ns = WallClockNs();
  waiting_ = now_ns < clock_->start_wall_ns();
  if (due_ns > now_ns + std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count()) {
    std::this_thread::sleep_for(timeout);
    return std::nullopt;
  }
  if (due_ns > now_ns) std::this_thread::sleep_for(std::chrono::nanoseconds(due_ns - now_ns));
  waiting_ = false;
  ++stats_.received;
  return poses_[next_++];
}

}  // namespace wsr::pose_provider
