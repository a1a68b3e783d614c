#include "simulated_source.hpp"

#include <algorithm>
#include <thread>

#include "wsr/core/error.hpp"
#include "wsr/csi/csi_record.hpp"

namespace wsr::capture {

namespace {

using WallClock = std::chrono::system_clock;

int64_t NowNs(WallClock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

}  // namespace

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
  if (config_.speed_factor <= 0.0) return WallClock::now() >= start_wall_ ? team_.EndTimeS() : 0.0;
  const double elapsed_s = std::chrono::duration<double>(WallClock::now() - start_wall_).count();
  return std::min(team_.EndTimeS(), std::max(0.0, elapsed_s * config_.speed_factor));
}

void SimulatedCsiSource::Advance(double until_s) {
  // In slices, so that running flat out does not synthesize the whole run before the first message.
  while (ready_.empty() && team_.now_s() < until_s) {
    const double t_s = std::min(until_s, std::max(team_.now_s(), 0.0) + config_.step_s);
    const sim::StepOutput out = team_.Step(t_s);
    for (const sim::LoggedRecord& r : out.records) {
      if (r.robot != self_) continue;
      ConnectorMessage m;
      m.code = kBfeeCode;
      m.body = EncodeRecordBody(r.record);
      ready_.push_back(std::move(m));
    }
  }
}

std::optional<ConnectorMessage> SimulatedCsiSource::Next(std::chrono::milliseconds timeout) {
  if (!started_) {
    start_wall_ = config_.start_at_unix_ms > 0
                      ? WallClock::time_point(std::chrono::milliseconds(config_.start_at_unix_ms))
                      : WallClock::now();
    started_ = true;
  }
  const auto deadline = WallClock::now() + timeout;
  while (ready_.empty()) {
    if (team_.Done()) {
      std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(20)));
      return std::nullopt;
    }
    Advance(SimNowS());
    if (!ready_.empty()) break;
    const auto now = WallClock::now();
    if (now >= deadline) return std::nullopt;
    // The exchange runs every few ms of simulated time: poll at 1 ms (0.5 ms at speed > 2).
    std::this_thread::sleep_for(std::min<WallClock::duration>(
        deadline - now, std::chrono::microseconds(config_.speed_factor > 2 ? 500 : 1000)));
  }
  ConnectorMessage out = std::move(ready_.front());
  ready_.pop_front();
  const auto now = WallClock::now();
  out.host_realtime_ns = NowNs(now);
  out.host_monotonic_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  ++stats_.messages;
  return out;
}

}  // namespace wsr::capture
