#pragma once
// Simulator scenario files (config/scenarios/*.yaml) -> wsr::sim::Scenario, on the one reader
// (wsr/config/node.hpp). Keys not in the schema are errors; so is NaN or infinity anywhere. Every
// problem throws ScenarioConfigError: a ConfigError that also carries the scenario's error code
// (wsr::sim::ScenarioErrorCode), its message "FILE:LINE:COL: field: what (code)".

#include <string>

#include "wsr/config/node.hpp"
#include "wsr/sim/scenario.hpp"

namespace wsr::config {

class ScenarioConfigError : public ConfigError {
 public:
  ScenarioConfigError(sim::ScenarioErrorCode code, const std::string& message);
  sim::ScenarioErrorCode code() const { return code_; }

 private:
  sim::ScenarioErrorCode code_;
};

sim::Scenario LoadScenarioFile(const std::string& path);
// 'source_name' stands for the file name in messages.
sim::Scenario ParseScenarioYaml(const std::string& text, const std::string& source_name);

}  // namespace wsr::config
