#include "sources/simulated_source.hpp"

#include <algorithm>
#include <thread>

#include "wsr/core/clock.hpp"
#include "wsr/core/error.hpp"
#include "wsr/csi/csi_record.hpp"

namespace wsr::csi_capture {

SimulatedCsiSource::SimulatedCsiSource(const sim::Scenario& scenario, SimulatedSourceConfig config)
    : scenario_name_(scenario.name), config_(std::move(config)), team_(scenario) {
  bool found = false;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    if (scenario.robots[i].name == config_.robot) {
      self_ = i;
      found = true;
    }
  }
  if (!found) {
    std::string names;
    for (const auto& r : scenario.robots) names += (names.empty() ? "" : ", ") + r.name;
    throw InputError("scenario '" + scenario.name + "' has no robot '" + config_.robot + "' (it has: " + names + ")");
  }
  if (config_.step_s <= 0.0) config_.step_s = 0.005;
}

std::string SimulatedCsiSource::Describe() const {
  return "simulated " + scenario_name_ + " as " + config_.robot + " (" + std::to_string(team_.EndTimeS()) +
         " s, speed " + (config_.speed_factor > 0 ? std::to_string(config_.speed_factor) : std::string("max")) + ")";
}

double SimulatedCsiSource::SimNowS() const {
  // Unpaced, the data time reached is infinite once started: the whole run is due.
  return std::min(team_.EndTimeS(), clock_->DataTimeAt(WallClockNs()));
}

void SimulatedCsiSource::Advance(double until_s) {
  // In slices, so that running flat out does not synthesize the whole run before the first message.
  while (ready_.empty() && team_.now_s() < until_s) {
    const double t_s = std::min(until_s, std::max(team_.now_s(), 0.0) + config_.step_s);
    const sim::StepOutput out = team_.Step(t_s);
    for (const sim::LoggedRecord& r : out.records) {
      if (r.robot != self_) continue;
      capture::ConnectorMessage m;
      m.code = csi::kBfeeCode;
      m.body = csi::EncodeRecordBody(r.record);
      ready_.push_back(std::move(m));
    }
  }
}

std::optional<capture::ConnectorMessage> SimulatedCsiSource::Next(std::chrono::milliseconds timeout) {
  if (!clock_) {
    const int64_t start_ns = config_.start_at_unix_ms > 0 ? config_.start_at_unix_ms * 1'000'000 : WallClockNs();
    clock_.emplace(0.0, config_.speed_factor, start_ns);
  }
  const int64_t deadline_ns = MonotonicNs() + std::chrono::nanoseconds(timeout).count();
  while (ready_.empty()) {
    if (team_.Done()) {
      std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(20)));
      return std::nullopt;
    }
    Advance(SimNowS());
    if (!ready_.empty()) break;
    const int64_t left_ns = deadline_ns - MonotonicNs();
    if (left_ns <= 0) return std::nullopt;
    // The exchange runs every few ms of simulated time: poll at 1 ms (0.5 ms at speed > 2).
    const int64_t poll_ns = config_.speed_factor > 2 ? 500'000 : 1'000'000;
    std::this_thread::sleep_for(std::chrono::nanoseconds(std::min(left_ns, poll_ns)));
  }
  capture::ConnectorMessage out = std::move(ready_.front());
  ready_.pop_front();
  out.host_realtime_ns = WallClockNs();
  out.host_monotonic_ns = MonotonicNs();
  ++stats_.messages;
  return out;
}

}  // namespace wsr::csi_capture
