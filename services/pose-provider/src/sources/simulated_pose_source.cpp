#include "sources/simulated_pose_source.hpp"

#include <algorithm>
#include <thread>

#include "wsr/core/clock.hpp"

namespace wsr::pose_provider {

SimulatedPoseSource::SimulatedPoseSource(const SimulatedPoseConfig& config, const Eigen::Vector3d& antenna_offset_m)
    : config_(config), antenna_offset_m_(antenna_offset_m), team_(*config.scenario) {
  for (std::size_t i = 0; i < team_.scenario().robots.size(); ++i) {
    if (team_.scenario().robots[i].name == config_.robot) self_ = i;
  }
  requester_ = team_.scenario().robots.at(self_).role == sim::Role::kRequester;
}

std::string SimulatedPoseSource::Describe() const {
  return "simulated " + team_.scenario().name + " as " + config_.robot +
         (requester_ ? std::string(" (") + sim::ToString(config_.sensor) + ")" : " (truth)");
}

void SimulatedPoseSource::Advance(double until_s) {
  if (requester_) {
    // The pose sensors' noise and drift come from the team's random streams: step it.
    const sim::StepOutput out = team_.Step(until_s);
    for (const sim::PoseOutput& p : out.poses) {
      if (p.robot != self_ || p.sensor != config_.sensor) continue;
      ++stats_.received;
      if (!first_) first_ = p.sample;
      ready_.push_back(trajectory::ApplyAntennaOffset({*first_, p.sample}, antenna_offset_m_).back());
    }
  } else {
    // The truth is geometry alone: no need to step the team (and synthesize everyone's CSI).
    const double period_s = 1.0 / config_.truth_rate_hz;
    while (next_truth_s_ <= until_s) {
      trajectory::PoseSample p;
      p.t_s = team_.HostTimeS(self_, next_truth_s_);
      p.position_m = team_.TrueState(self_, next_truth_s_).position_m;
      ++stats_.received;
      ready_.push_back(p);
      next_truth_s_ += period_s;
    }
  }
  done_s_ = until_s;
}

std::optional<trajectory::PoseSample> SimulatedPoseSource::Next(std::chrono::milliseconds timeout) {
  if (ready_.empty() && done_s_ < team_.EndTimeS()) {
    if (!clock_) {
      const int64_t start_ns = config_.start_at_unix_ms > 0 ? config_.start_at_unix_ms * 1000000 : WallClockNs();
      clock_.emplace(0.0, config_.speed_factor, start_ns);
    }
    const int64_t now_ns = WallClockNs();
    waiting_ = now_ns < clock_->start_wall_ns();
    if (waiting_) {
      const auto until_start =
          std::chrono::nanoseconds(clock_->start_wall_ns() - now_ns) + std::chrono::milliseconds(1);
      std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(timeout, until_start));
      return std::nullopt;
    }
    const double sim_now_s = std::min(team_.EndTimeS(), clock_->DataTimeAt(now_ns));
    Advance(std::min(sim_now_s, done_s_ + kStepS));
    if (ready_.empty() && done_s_ >= sim_now_s) {
      std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(5)));
    }
  }
  if (ready_.empty()) {
    if (AtEnd()) std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(20)));
    return std::nullopt;
  }
  const trajectory::PoseSample p = ready_.front();
  ready_.pop_front();
  return p;
}

}  // namespace wsr::pose_provider
