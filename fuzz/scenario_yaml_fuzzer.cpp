// The simulator's scenario loader (config/scenarios/*.yaml) on arbitrary text. Bad text is a
// ScenarioConfigError (an InputError); anything else escaping is a finding.
#include <string>

#include "fuzz_support.hpp"
#include "wsr/config/scenario_loader.hpp"
#include "wsr/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)wsr::config::ParseScenarioYaml(text, "scenario.yaml");
  } catch (const wsr::InputError&) {
  }
  return 0;
}
