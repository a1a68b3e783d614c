#pragma once
// What `wsr demo` reports: each bearing against the ground truth, each localization against the
// moving robot's true start, as one JSON object and as a table.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "demo_team.hpp"

namespace wsr::cli {

// One answer to the demo's bearing requests (the fields of a wsr_msgs::msg::Bearing the report uses).
struct DemoAnswer {
  bool ok = false;          // status OK
  std::string status_name;  // "OK", "NO_WINDOW", ...
  std::string status_message;
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
  double profile_variance = 0.0;
  bool accepted = false;
  uint32_t packets_used = 0;
  double latency_ms = 0.0;  // from the window's last packet to the answer's arrival
};

// The last localization a moving robot published.
struct DemoLocalization {
  bool ok = false;
  std::string status_message;
  int rays_used = 0;
  double x_m = 0.0, y_m = 0.0;
};

// --repeat: every round after the first (each moving robot's next motion again, until the run ends).
struct DemoRounds {
  int rounds = 0;                        // rounds requested after the first
  int requested = 0;                     // bearings those rounds asked for
  std::map<std::string, int> by_status;  // answers by status name (OK, NO_PAIRS, ...)
  int pending_at_end = 0;                // asked in the last round, still unanswered when the run ended
  std::vector<double> latency_ms;        // last packet → answer, every answered bearing
};

struct DemoOutcome {
  // (robot, neighbour) → its answer in the first round; nullopt: none arrived.
  std::map<std::pair<std::string, std::string>, std::optional<DemoAnswer>> answers;
  std::map<std::string, DemoLocalization> located;  // robot → its last localization
  DemoRounds repeats;
};

// {"bearings": [...], "localizations": [...]}: per answer of the first round the measurement with its truth
// and error (status "NO_ANSWER" when none came), per moving robot its localization and error; with --repeat
// also "repeats": the later rounds' counts by status and latency.
nlohmann::json DemoReportJson(const DemoTeam& team, const DemoOutcome& outcome);
// True when some request got no answer.
bool AnyUnanswered(const DemoOutcome& outcome);
// The report as a table on stdout.
void PrintDemoReport(const nlohmann::json& report);

}  // namespace wsr::cli
