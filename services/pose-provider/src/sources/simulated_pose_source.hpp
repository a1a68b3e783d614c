#pragma once
// The simulator as a live pose source: steps its own copy of the scenario's team (deterministic from
// the scenario's seed, as every csi-capture of the team does) against a shared start instant
// (wsr::service::ReplayClock). The requester publishes its chosen sensor's samples as that sensor
// logs them (its noise, drift and clock); other robots publish their true position on their own host
// clock at truth_rate_hz, as a localization system of their own would.

#include <deque>
#include <optional>

#include <Eigen/Core>

#include "sources/pose_source.hpp"
#include "wsr/service/replay_clock.hpp"
#include "wsr/sim/simulated_team.hpp"

namespace wsr::pose_provider {

class SimulatedPoseSource : public PoseSource {
 public:
  // 'config.scenario' loaded and 'config.robot' in it (LoadPoseProviderConfig checks both).
  SimulatedPoseSource(const SimulatedPoseConfig& config, const Eigen::Vector3d& antenna_offset_m);

  PoseSourceKind kind() const override { return PoseSourceKind::kSimulated; }
  std::optional<trajectory::PoseSample> Next(std::chrono::milliseconds timeout) override;
  bool Waiting() const override { return waiting_; }
  bool AtEnd() const override { return done_s_ >= team_.EndTimeS() && ready_.empty(); }
  PoseSourceStats stats() const override { return stats_; }
  std::string Describe() const override;

 private:
  // Simulated time advanced per step: small, so that a flat-out run interleaves with heartbeats.
  static constexpr double kStepS = 0.05;
  void Advance(double until_s);

  SimulatedPoseConfig config_;
  Eigen::Vector3d antenna_offset_m_;
  sim::SimulatedTeam team_;
  std::size_t self_ = 0;
  bool requester_ = false;
  std::optional<service::ReplayClock> clock_;  // simulation time 0 at the start instant
  bool waiting_ = false;
  double done_s_ = 0.0;  // simulation time delivered up to
  double next_truth_s_ = 0.0;
  std::optional<trajectory::PoseSample> first_;  // the frame in which the antenna offset is measured
  std::deque<trajectory::PoseSample> ready_;
  PoseSourceStats stats_;
};

}  // namespace wsr::pose_provider
