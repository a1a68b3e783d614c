#pragma once
// The simulated team in simulated time: the requesters' round-robin exchanges with every other robot,
// the CSI each robot logs, and the requesters' pose sensors. The same class drives the offline
// dataset writer (run to the end) and live sources (csi-capture, pose-provider), which call Step()
// with their own notion of "now" — the output does not depend on how time is sliced.
//
// Protocol (as the WSR driver): request slot s (s = 0, 1, ...) is at t_s ≈ s·period. The requester
// holding the channel sends its next request in it, to the other robots in turn, with packet id
// first_packet_id + k for the team's k-th request (ids never repeat, whoever sends); the addressed
// robot logs it (reverse channel, MAC = the requester's) and replies after a turnaround; the requester
// logs the reply (forward channel, MAC = the replier's). A common phase φ is applied as +φ to the reply
// and −φ to the request, so forward × reverse cancels it and keeps exp(−j4πf·d/c) of the geometry.
//
// Several requesters share the channel as csi-capture's requester token has them do: the holder keeps
// it while it wants it, at most radio.token_turn_s while another requester wants it too; the token then
// goes to the next requester (in the file's order) that wants it, and the air stays idle for
// radio.token_handover_ms. A requester wants the channel the whole run (request_when: always) or around
// each drive (moving). With one requester that wants it always, every slot is its own, as before.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "wsr/csi/csi_record.hpp"
#include "wsr/sim/channel_model.hpp"
#include "wsr/sim/csi_synth.hpp"
#include "wsr/sim/motion.hpp"
#include "wsr/sim/rng.hpp"
#include "wsr/sim/scenario.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::sim {

enum class FrameKind {
  kRequest,           // requester → addressed neighbour (reverse channel, in the neighbour's log)
  kReply,             // neighbour → requester (forward channel, in the requester's log)
  kOverheardRequest,  // a request for another neighbour (only with log_overheard)
  kOverheardReply,    // another neighbour's reply (only with log_overheard)
};

struct LoggedRecord {
  std::size_t robot = 0;        // whose log (index into Scenario::robots)
  std::size_t transmitter = 0;  // who sent the frame
  FrameKind kind = FrameKind::kRequest;
  double sim_time_s = 0.0;  // reception time in simulation time
  csi::CsiRecord record;    // host time on the logging robot's clock
};

enum class PoseSensor { kMocap, kT265, kOdom };
const char* ToString(PoseSensor sensor);

struct PoseOutput {
  std::size_t robot = 0;  // whose sensor (a requester; index into Scenario::robots)
  PoseSensor sensor = PoseSensor::kMocap;
  double sim_time_s = 0.0;
  trajectory::PoseSample sample;  // as logged: that robot's host clock, the sensor's own frame
};

struct StepOutput {
  std::vector<LoggedRecord> records;  // in time order
  std::vector<PoseOutput> poses;      // in time order
};

struct TeamStats {
  uint64_t requests = 0;
  uint64_t requests_lost = 0;
  uint64_t replies_lost = 0;
  uint64_t token_handovers = 0;          // the token passed from one requester to another
  uint64_t idle_slots = 0;               // request slots nobody sent in (no one wanted the air, or a handover)
  double air_busy_s = 0.0;               // request and reply frames on the air (airtime each)
  std::vector<uint64_t> records_logged;  // per robot
  std::vector<uint64_t> requests_sent;   // per robot (non-zero for requesters)
};

class SimulatedTeam {
 public:
  // Validates the scenario (throws ScenarioError). Randomness comes from scenario.seed only.
  explicit SimulatedTeam(const Scenario& scenario);

  // Advances to simulation time 't_s' and returns everything that happened in (previous, t_s].
  // Calls with t_s not after the previous one return nothing.
  StepOutput Step(double t_s);
  // Everything up to EndTimeS().
  StepOutput RunToEnd() { return Step(EndTimeS()); }

  double now_s() const { return now_s_; }
  double EndTimeS() const { return end_s_; }
  bool Done() const { return now_s_ >= end_s_; }

  // Ground truth.
  const Scenario& scenario() const { return scenario_; }
  const ChannelModel& channel() const { return channel_; }
  const std::vector<std::size_t>& requesters() const { return requesters_; }
  // The only requester; throws ScenarioError (kMultipleRequesters) when there are several.
  std::size_t requester() const;
  const std::vector<std::size_t>& neighbours() const { return neighbours_; }
  MotionState TrueState(std::size_t robot, double sim_t_s) const { return paths_[robot].At(sim_t_s); }
  // Host clock of 'robot' at simulation time 't'.
  double HostTimeS(std::size_t robot, double sim_t_s) const;
  // Simulation time at which the only requester's host clock reads 'host_t_s' (inverse of HostTimeS).
  double SimTimeOfRequesterHostS(double host_t_s) const;
  const TeamStats& stats() const { return stats_; }

 private:
  struct SensorState {
    std::size_t robot;
    PoseSensor kind;
    Rng rng;
    double next_t_s = 0.0;
    bool started = false;
    double last_distance_m = 0.0;
    Eigen::Vector3d last_body_m{0, 0, 0};
    Eigen::Vector3d estimate_m{0, 0, 0};
    double yaw_error_rad = 0.0;
    double start_heading_rad = 0.0;
  };
  bool Wants(std::size_t requester, double t_s) const;
  // The requester that sends in the slot at t_s (after any token handover), or none (npos).
  std::size_t HolderAt(double t_s);
  void ServeSlot(std::vector<LoggedRecord>* out);
  void GenerateRequest(std::size_t requester, double t_tx, std::vector<LoggedRecord>* out);
  LoggedRecord MakeRecord(std::size_t tx, std::size_t rx, FrameKind kind, double t_tx_s, double t_rx_s,
                          double phase_rad, uint32_t id);
  void SamplePose(SensorState* s, double t_s, std::vector<PoseOutput>* out);
  // By kind, not by pointer, so that a moved or copied team stays valid.
  const PoseSensorSpec& SpecOf(PoseSensor kind) const;

  Scenario scenario_;
  ChannelModel channel_;
  CsiSynthesizer synth_;
  std::vector<MotionPath> paths_;
  std::vector<std::size_t> requesters_;
  std::vector<std::size_t> neighbours_;
  std::vector<std::vector<std::size_t>> targets_;                // per robot: whom it asks, in turn (requesters only)
  std::vector<std::size_t> next_target_;                         // per robot: round-robin position
  std::vector<std::vector<std::pair<double, double>>> wants_s_;  // per robot: [from, to] it wants the air
  std::size_t holder_;                                           // index into Scenario::robots, npos = nobody
  double hold_since_s_ = 0.0;
  double air_free_at_s_ = -1.0;  // after a handover, nobody sends before this
  double end_s_ = 0.0;
  double now_s_ = -1e-9;

  Rng packet_rng_;
  Rng noise_rng_;
  uint64_t next_request_ = 0;  // the team's requests so far (packet ids)
  uint64_t slot_ = 0;          // the next request slot
  double next_slot_t_s_ = 0.0;
  std::vector<LoggedRecord> pending_;  // generated, not yet due

  std::vector<uint32_t> nic_offset_us_;
  std::vector<uint16_t> bfee_count_;
  std::vector<std::array<double, 3>> chain_phase_rad_;
  std::vector<SensorState> sensors_;
  TeamStats stats_;
};

}  // namespace wsr::sim
