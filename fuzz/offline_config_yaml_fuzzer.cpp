// config/offline.yaml's loader (`wsr aoa --config`, `wsr eval --config`) on arbitrary text written as
// the file, over the core's defaults and over the published settings. Bad text is a ConfigError (an
// InputError); anything else escaping is a finding.
#include <string>

#include "fuzz_support.hpp"
#include "wsr/config/offline_config.hpp"
#include "wsr/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = wsr::fuzz::Scratch().Write("offline.yaml", data, size);
  for (const wsr::pipeline::BearingConfig& base :
       {wsr::pipeline::BearingConfig{}, wsr::pipeline::CompatBearingConfig()}) {
    try {
      (void)wsr::config::LoadOfflineConfigFile(path, base);
    } catch (const wsr::InputError&) {
    }
  }
  return 0;
}
