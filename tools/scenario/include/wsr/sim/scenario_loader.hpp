#pragma once
// YAML scenario files (config/scenarios/*.yaml) → wsr::sim::Scenario. Lives in its own target
// (wsr_sim_scenario, links yaml-cpp) so that the simulator core stays free of YAML.
// Every problem throws ScenarioError with a named code and a message "FILE:LINE: field: what".
// Keys not in the schema are errors (typos must not silently fall back to defaults).

#include <string>

#include "wsr/sim/scenario.hpp"

namespace wsr::sim {

Scenario LoadScenarioFile(const std::string& path);
// 'source_name' is used in messages in place of a file name.
Scenario ParseScenarioYaml(const std::string& text, const std::string& source_name);

}  // namespace wsr::sim
