#pragma once
// The simulator as a live CSI source (source: simulated): every csi-capture process of a simulated team runs its own
// copy of the team (wsr::sim::SimulatedTeam, deterministic from the scenario's seed) against a shared start instant and
// delivers, at their simulated reception time, the records its robot logs. The processes never talk, yet their streams
// are exactly the logs `wsr simulate` writes for the same scenario (same ids, same CSI, same host clocks), so a live
// run and an offline run can be compared sample for sample.

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "wsr/capture/csi_source.hpp"
#include "wsr/service/replay_clock.hpp"
#include "wsr/sim/scenario.hpp"
#include "wsr/sim/simulated_team.hpp"

namespace wsr::csi_capture {

struct SimulatedSourceConfig {
  std::string robot;             // whose log this source delivers (a scenario robot name)
  double speed_factor = 1.0;     // simulated seconds per wall-clock second; 0 = as fast as possible
  int64_t start_at_unix_ms = 0;  // wall-clock instant of simulation time 0; 0 = the first Next()
  double step_s = 0.005;         // simulated time advanced per step (bounds the burst size)
};

// csi_capture.simulated: the scenario file and, once loaded, the scenario.
struct SimulatedSettings {
  std::string scenario_path;
  std::optional<sim::Scenario> scenario;  // loaded when the source is simulated
  SimulatedSourceConfig source;           // source.robot: default robot.name
};

class SimulatedCsiSource : public capture::CsiSource {
 public:
  // Throws ScenarioError for an invalid scenario, InputError when 'robot' is not in it.
  SimulatedCsiSource(const sim::Scenario& scenario, SimulatedSourceConfig config);

  std::optional<capture::ConnectorMessage> Next(std::chrono::milliseconds timeout) override;
  bool AtEnd() const override { return team_.Done() && ready_.empty(); }
  capture::SourceStats stats() const override { return stats_; }
  std::string Describe() const override;

  double end_time_s() const { return team_.EndTimeS(); }

 private:
  // Simulation time that the wall clock has reached (the end time when running flat out).
  double SimNowS() const;
  void Advance(double until_s);

  std::string scenario_name_;
  SimulatedSourceConfig config_;
  sim::SimulatedTeam team_;
  std::size_t self_ = 0;
  std::deque<capture::ConnectorMessage> ready_;
  std::optional<service::ReplayClock> clock_;  // simulation time 0 on the wall clock; set by the first Next()
  capture::SourceStats stats_;
};

}  // namespace wsr::csi_capture
