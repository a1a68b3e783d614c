#pragma once
// Shared by the simulator tests and the accuracy-table program: run a scenario and compute every
// link's bearing with the production pipeline (pairing → aperture → Bartlett → peaks), against the
// simulator's geometry.

#include <cmath>
#include <string>
#include <vector>

#include "wsr/channel/pairing.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"
#include "wsr/sim/dataset_writer.hpp"
#include "wsr/sim/simulated_team.hpp"

namespace wsr::simtest {

struct LinkResult {
  std::string name;
  pipeline::BearingStatus status = pipeline::BearingStatus::kOk;
  std::string detail;
  double true_azimuth_deg = 0.0;  // from the requester's antenna at the start of its motion
  double true_polar_deg = 90.0;
  double est_azimuth_deg = 0.0;
  double est_polar_deg = 90.0;
  double azimuth_error_deg = 0.0;  // wrap(true − estimate)
  double polar_error_deg = 0.0;
  std::size_t pairs = 0;
  std::size_t packets_used = 0;
  double profile_variance = 1.0;
  double true_range_m = 0.0;  // from the requester's antenna at the start of its motion
  // The near-field estimate (origin start_pose / end_pose), NaN otherwise.
  double est_range_m = NAN;
  double range_sigma_m = NAN;
  bool range_resolved = false;
};

struct RunOutput {
  sim::StepOutput out;
  sim::RunTruth truth;
};

inline RunOutput RunScenario(const sim::Scenario& scenario) {
  sim::SimulatedTeam team(scenario);
  RunOutput r;
  r.out = team.RunToEnd();
  r.truth = sim::ComputeRunTruth(team, r.out.records);
  return r;
}

inline std::vector<csi::CsiRecord> RecordsOf(const sim::StepOutput& out, std::size_t robot) {
  std::vector<csi::CsiRecord> v;
  for (const sim::LoggedRecord& r : out.records) {
    if (r.robot == robot) v.push_back(r.record);
  }
  return v;
}

inline std::vector<trajectory::PoseSample> PosesOf(const sim::StepOutput& out, sim::PoseSensor sensor) {
  std::vector<trajectory::PoseSample> v;
  for (const sim::PoseOutput& p : out.poses) {
    if (p.sensor == sensor) v.push_back(p.sample);
  }
  return v;
}

inline pipeline::BearingConfig ConfigFor(const sim::Scenario& s, bool spatial) {
  pipeline::BearingConfig c;
  c.channel = s.radio.channel;
  c.method = spatial ? pipeline::SteeringMethod::kSpatial : pipeline::SteeringMethod::kPlanarFreeScale;
  return c;
}

// Bearings of every link of a finished run, with displacement from 'sensor'.
inline std::vector<LinkResult> EvaluateRun(const sim::Scenario& s, const RunOutput& run, sim::PoseSensor sensor,
                                           const pipeline::BearingConfig& config) {
  const sim::PoseSensorSpec& spec = sensor == sim::PoseSensor::kMocap  ? s.sensors.mocap
                                    : sensor == sim::PoseSensor::kT265 ? s.sensors.t265
                                                                       : s.sensors.odom;
  const std::vector<trajectory::PoseSample> traj =
      trajectory::ApplyAntennaOffset(PosesOf(run.out, sensor), spec.antenna_offset_m);
  const std::size_t rq = s.RequesterIndex();
  const std::vector<csi::CsiRecord> rx_log = RecordsOf(run.out, rq);
  std::vector<LinkResult> results;
  const auto nbs = s.NeighbourIndices();
  for (std::size_t k = 0; k < nbs.size(); ++k) {
    const std::size_t nb = nbs[k];
    const sim::LinkTruth& truth = run.truth.links[k];
    LinkResult lr;
    lr.name = s.robots[nb].name;
    lr.true_azimuth_deg = truth.azimuth_from_start_deg;
    lr.true_polar_deg = truth.polar_from_start_deg;
    lr.true_range_m = truth.range_from_start_m;
    const auto forward = channel::FilterByMac(rx_log, s.robots[nb].mac);
    const auto reverse = channel::FilterByMac(RecordsOf(run.out, nb), s.robots[rq].mac);
    const pipeline::LinkAperture ap = pipeline::BuildLinkAperture(forward, reverse, traj, config);
    lr.pairs = ap.pairs;
    lr.packets_used = ap.packets_used;
    lr.status = ap.status;
    lr.detail = ap.detail;
    if (ap.status == pipeline::BearingStatus::kOk) {
      const pipeline::BearingEstimate est = pipeline::EstimateBearing(ap, config);
      lr.status = est.status;
      lr.detail = est.detail;
      lr.est_azimuth_deg = est.azimuth_deg;
      lr.est_polar_deg = est.polar_deg;
      lr.profile_variance = est.profile_variance;
      lr.est_range_m = est.estimated_range_m;
      lr.range_sigma_m = est.range_sigma_m;
      lr.range_resolved = est.range_resolved;
      lr.azimuth_error_deg = WrapDeg180(lr.true_azimuth_deg - est.azimuth_deg);
      lr.polar_error_deg = lr.true_polar_deg - est.polar_deg;
    }
    results.push_back(lr);
  }
  return results;
}

}  // namespace wsr::simtest
