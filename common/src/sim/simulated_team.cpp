#include "wsr/sim/simulated_team.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "wsr/core/angles.hpp"

namespace wsr::sim {

namespace {

Eigen::Matrix3d Rz(double yaw_rad) { return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

bool EarlierRecord(const LoggedRecord& a, const LoggedRecord& b) { return a.sim_time_s < b.sim_time_s; }

}  // namespace

const char* ToString(PoseSensor sensor) {
  switch (sensor) {
    case PoseSensor::kMocap:
      return "mocap";
    case PoseSensor::kT265:
      return "t265";
    case PoseSensor::kOdom:
      return "odom";
  }
  return "?";
}

SimulatedTeam::SimulatedTeam(const Scenario& scenario)
    : scenario_(scenario),
      channel_(scenario.room, scenario.walls, scenario.radio.channel),
      synth_(scenario.radio),
      packet_rng_(scenario.seed, 1),
      noise_rng_(scenario.seed, 2) {
  ValidateScenario(scenario_);
  requesters_ = scenario_.RequesterIndices();
  neighbours_ = scenario_.NeighbourIndices();
  end_s_ = scenario_.EffectiveDurationS();
  for (const RobotSpec& r : scenario_.robots) paths_.emplace_back(r.trajectory);
  holder_ = scenario_.robots.size();

  Rng setup(scenario_.seed, 0);
  const std::size_t n = scenario_.robots.size();
  nic_offset_us_.resize(n);
  bfee_count_.resize(n);
  chain_phase_rad_.resize(n);
  stats_.records_logged.assign(n, 0);
  stats_.requests_sent.assign(n, 0);
  targets_.resize(n);
  next_target_.assign(n, 0);
  wants_s_.resize(n);
  for (std::size_t r : requesters_) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j != r) targets_[r].push_back(j);
    }
    if (scenario_.robots[r].request_when == RequestWhen::kMoving) {
      const double m = scenario_.radio.motion_margin_s;
      for (const auto& [a, b] : paths_[r].DriveIntervalsS()) wants_s_[r].emplace_back(a - m, b + m);
    } else {
      wants_s_[r].emplace_back(-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    nic_offset_us_[i] = static_cast<uint32_t>(setup.NextU64());
    bfee_count_[i] = static_cast<uint16_t>(setup.NextU64());
    chain_phase_rad_[i] = {0.0, setup.Uniform(0, 2 * kPi), setup.Uniform(0, 2 * kPi)};
  }

  // Each requester carries the suite; the q-th requester's sensors draw from streams of their own (the
  // first one's are the single-requester streams, so adding a requester changes nobody's poses).
  const PoseSensorSpec* specs[3] = {&scenario_.sensors.mocap, &scenario_.sensors.t265, &scenario_.sensors.odom};
  const PoseSensor kinds[3] = {PoseSensor::kMocap, PoseSensor::kT265, PoseSensor::kOdom};
  for (std::size_t q = 0; q < requesters_.size(); ++q) {
    for (int i = 0; i < 3; ++i) {
      if (!specs[i]->enabled) continue;
      SensorState s{requesters_[q], kinds[i], Rng(scenario_.seed, 10 + 3 * q + static_cast<uint64_t>(i))};
      s.next_t_s = specs[i]->start_delay_s;
      sensors_.push_back(s);
    }
  }
  next_slot_t_s_ = std::max(0.0, packet_rng_.Uniform(-1.0, 1.0) * scenario_.radio.request_jitter_ms * 1e-3);
}

const PoseSensorSpec& SimulatedTeam::SpecOf(PoseSensor kind) const {
  switch (kind) {
    case PoseSensor::kMocap:
      return scenario_.sensors.mocap;
    case PoseSensor::kT265:
      return scenario_.sensors.t265;
    case PoseSensor::kOdom:
      return scenario_.sensors.odom;
  }
  return scenario_.sensors.mocap;
}

double SimulatedTeam::HostTimeS(std::size_t robot, double sim_t_s) const {
  const RobotSpec& r = scenario_.robots[robot];
  return scenario_.start_epoch_s + r.clock_offset_s + sim_t_s * (1.0 + 1e-6 * r.clock_drift_ppm);
}

std::size_t SimulatedTeam::requester() const {
  if (requesters_.size() != 1) return scenario_.RequesterIndex();  // throws kMultipleRequesters
  return requesters_.front();
}

double SimulatedTeam::SimTimeOfRequesterHostS(double host_t_s) const {
  const RobotSpec& r = scenario_.robots[requester()];
  return (host_t_s - scenario_.start_epoch_s - r.clock_offset_s) / (1.0 + 1e-6 * r.clock_drift_ppm);
}

LoggedRecord SimulatedTeam::MakeRecord(std::size_t tx, std::size_t rx, FrameKind kind, double t_tx_s, double t_rx_s,
                                       double phase_rad, uint32_t id) {
  const RadioSpec& radio = scenario_.radio;
  const Eigen::Vector3d p_tx = paths_[tx].At(t_tx_s).position_m;
  const Eigen::Vector3d p_rx = paths_[rx].At(t_rx_s).position_m;
  FrameImpairments imp;
  imp.common_phase_rad = phase_rad;
  imp.detection_delay_s = noise_rng_.Normal(0.0, radio.phase_slope_std_ns * 1e-9);
  LoggedRecord out;
  out.robot = rx;
  out.transmitter = tx;
  out.kind = kind;
  out.sim_time_s = t_rx_s;
  out.record = synth_.Synthesize(channel_.Response(p_tx, p_rx), imp, chain_phase_rad_[rx].data(), noise_rng_);

  csi::CsiRecord& r = out.record;
  const double host = HostTimeS(rx, t_rx_s);
  double sec = std::floor(host);
  long usec = std::lround((host - sec) * 1e6);
  if (usec >= 1000000) {
    usec -= 1000000;
    sec += 1.0;
  }
  r.host_time_sec = static_cast<uint32_t>(sec);
  r.host_time_usec = static_cast<uint32_t>(usec);
  r.timestamp_low_us = nic_offset_us_[rx] + static_cast<uint32_t>(std::llround(t_rx_s * 1e6) & 0xffffffffLL);
  r.bfee_count = bfee_count_[rx]++;
  r.mac = scenario_.robots[tx].mac;
  r.packet_id = id;
  ++stats_.records_logged[rx];
  return out;
}

bool SimulatedTeam::Wants(std::size_t requester, double t_s) const {
  for (const auto& [from, to] : wants_s_[requester]) {
    if (t_s >= from && t_s <= to) return true;
  }
  return false;
}

std::size_t SimulatedTeam::HolderAt(double t_s) {
  const std::size_t none = scenario_.robots.size();
  if (holder_ != none && Wants(holder_, t_s)) {
    bool other_waits = false;
    for (std::size_t r : requesters_) other_waits = other_waits || (r != holder_ && Wants(r, t_s));
    if (!other_waits || t_s - hold_since_s_ < scenario_.radio.token_turn_s) return holder_;
  }
  // The next requester after the holder (in the file's order) that wants the air.
  const std::size_t count = requesters_.size();
  const std::size_t at =
      holder_ == none
          ? count - 1
          : static_cast<std::size_t>(std::find(requesters_.begin(), requesters_.end(), holder_) - requesters_.begin());
  for (std::size_t i = 1; i <= count; ++i) {
    const std::size_t candidate = requesters_[(at + i) % count];
    if (!Wants(candidate, t_s)) continue;
    if (holder_ != none && candidate != holder_) {
      ++stats_.token_handovers;
      air_free_at_s_ = t_s + scenario_.radio.token_handover_ms * 1e-3;
    }
    if (candidate != holder_) hold_since_s_ = t_s;
    holder_ = candidate;
    return holder_;
  }
  holder_ = none;
  return none;
}

void SimulatedTeam::ServeSlot(std::vector<LoggedRecord>* out) {
  const RadioSpec& radio = scenario_.radio;
  const double period_s = radio.request_period_ms * 1e-3;
  const double t = next_slot_t_s_;
  const std::size_t holder = HolderAt(t);
  ++slot_;
  if (holder == scenario_.robots.size() || t < air_free_at_s_) {
    // Nobody sends: the next slot keeps this one's jitter, and no random number is drawn.
    ++stats_.idle_slots;
    next_slot_t_s_ = t + period_s;
    return;
  }
  GenerateRequest(holder, t, out);
  next_slot_t_s_ =
      static_cast<double>(slot_) * period_s + packet_rng_.Uniform(-1.0, 1.0) * radio.request_jitter_ms * 1e-3;
}

void SimulatedTeam::GenerateRequest(std::size_t requester, double t_tx, std::vector<LoggedRecord>* out) {
  const RadioSpec& radio = scenario_.radio;
  const uint64_t k = next_request_;
  const std::vector<std::size_t>& targets = targets_[requester];
  const std::size_t target = targets[next_target_[requester]++ % targets.size()];
  const uint32_t id = radio.first_packet_id + static_cast<uint32_t>(k);
  const double airtime = radio.airtime_us * 1e-6;
  ++stats_.requests;
  ++stats_.requests_sent[requester];
  stats_.air_busy_s += airtime;

  // The same oscillator offset φ seen with opposite signs in the two directions.
  const double phi = packet_rng_.Uniform(0.0, 2.0 * kPi);
  const bool request_lost = packet_rng_.Bernoulli(radio.loss_probability);
  if (request_lost) {
    ++stats_.requests_lost;
  } else {
    out->push_back(MakeRecord(requester, target, FrameKind::kRequest, t_tx, t_tx + airtime, -phi, id));
    const double t_reply = t_tx + airtime + radio.turnaround_us * 1e-6 +
                           packet_rng_.Uniform(-1.0, 1.0) * radio.turnaround_jitter_us * 1e-6;
    stats_.air_busy_s += airtime;
    if (packet_rng_.Bernoulli(radio.loss_probability)) {
      ++stats_.replies_lost;
    } else {
      out->push_back(MakeRecord(target, requester, FrameKind::kReply, t_reply, t_reply + airtime, phi, id));
    }
    if (radio.log_overheard) {
      for (std::size_t other : targets) {
        if (other == target) continue;
        // Another radio pair: its own oscillator offset.
        if (!packet_rng_.Bernoulli(radio.loss_probability)) {
          out->push_back(MakeRecord(requester, other, FrameKind::kOverheardRequest, t_tx, t_tx + airtime,
                                    packet_rng_.Uniform(0.0, 2.0 * kPi), id));
        }
        if (!packet_rng_.Bernoulli(radio.loss_probability)) {
          out->push_back(MakeRecord(target, other, FrameKind::kOverheardReply, t_reply, t_reply + airtime,
                                    packet_rng_.Uniform(0.0, 2.0 * kPi), id));
        }
      }
    }
  }
  ++next_request_;
}

void SimulatedTeam::SamplePose(SensorState* s, double t_s, std::vector<PoseOutput>* out) {
  const PoseSensorSpec& spec = SpecOf(s->kind);
  const MotionState truth = paths_[s->robot].At(t_s);
  const double psi0 = paths_[s->robot].At(0.0).heading_rad;
  const double frame_yaw = 0.0;  // sensor frames share the world's axes (documented)
  // The sensor sits at antenna − R(heading change)·offset, so that the consumer's ApplyAntennaOffset
  // recovers the antenna.
  const Eigen::Vector3d body = truth.position_m - Rz(frame_yaw + truth.heading_rad - psi0) * spec.antenna_offset_m;
  const bool world_frame = s->kind == PoseSensor::kMocap;
  if (!s->started) {
    s->started = true;
    s->last_body_m = body;
    s->last_distance_m = truth.distance_m;
    s->estimate_m = world_frame ? body : spec.frame_origin_m;
    s->yaw_error_rad = 0.0;
  } else {
    const double ds = std::max(0.0, truth.distance_m - s->last_distance_m);
    s->yaw_error_rad += s->rng.Normal(0.0, DegToRad(spec.yaw_drift_std_deg_per_sqrt_m) * std::sqrt(ds));
    Eigen::Vector3d step = Rz(s->yaw_error_rad) * ((1.0 + spec.scale_error_ratio) * (body - s->last_body_m));
    const double drift = spec.drift_std_m_per_sqrt_m * std::sqrt(ds);
    step += Eigen::Vector3d(s->rng.Normal(0.0, drift), s->rng.Normal(0.0, drift),
                            s->kind == PoseSensor::kOdom ? 0.0 : s->rng.Normal(0.0, drift));
    s->estimate_m += Rz(-frame_yaw) * step;
    s->last_body_m = body;
    s->last_distance_m = truth.distance_m;
  }
  PoseOutput p;
  p.robot = s->robot;
  p.sensor = s->kind;
  p.sim_time_s = t_s;
  p.sample.t_s = HostTimeS(s->robot, t_s);
  p.sample.position_m =
      s->estimate_m + Eigen::Vector3d(s->rng.Normal(0.0, spec.noise_std_m), s->rng.Normal(0.0, spec.noise_std_m),
                                      s->rng.Normal(0.0, spec.noise_std_m));
  if (s->kind == PoseSensor::kOdom) p.sample.position_m.z() = 0.0;  // wheel odometry is planar
  p.sample.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(truth.heading_rad - frame_yaw + s->yaw_error_rad, Eigen::Vector3d::UnitZ()));
  out->push_back(p);
}

StepOutput SimulatedTeam::Step(double t_s) {
  StepOutput out;
  if (!(t_s > now_s_)) return out;
  const double until = std::min(t_s, end_s_);
  while (next_slot_t_s_ <= until) ServeSlot(&pending_);
  std::stable_sort(pending_.begin(), pending_.end(), EarlierRecord);
  // Records of frames sent before the end but received just after it still belong to the run.
  const double release = t_s >= end_s_ ? 1e300 : t_s;
  auto split = std::partition_point(pending_.begin(), pending_.end(),
                                    [release](const LoggedRecord& r) { return r.sim_time_s <= release; });
  out.records.assign(std::make_move_iterator(pending_.begin()), std::make_move_iterator(split));
  pending_.erase(pending_.begin(), split);

  for (SensorState& s : sensors_) {
    while (s.next_t_s <= until) {
      SamplePose(&s, s.next_t_s, &out.poses);
      const PoseSensorSpec& spec = SpecOf(s.kind);
      s.next_t_s += (1.0 / spec.rate_hz) * (1.0 + s.rng.Uniform(-1.0, 1.0) * spec.period_jitter_ratio);
    }
  }
  std::stable_sort(out.poses.begin(), out.poses.end(),
                   [](const PoseOutput& a, const PoseOutput& b) { return a.sim_time_s < b.sim_time_s; });
  now_s_ = t_s;
  return out;
}

}  // namespace wsr::sim
