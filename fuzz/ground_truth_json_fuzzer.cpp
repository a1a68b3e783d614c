// The dataset's JSON readers on arbitrary bytes: groundtruth_positions.json (ReadGroundTruth) and
// config_files/dataset.json (ReadDatasetConfig), the input written as each file. Bad input is an
// InputError naming the file; anything else escaping (a JSON library exception, a crash) is a finding.
#include <cmath>
#include <string>

#include "fuzz_support.hpp"
#include "wsr/core/constants.hpp"
#include "wsr/core/error.hpp"
#include "wsr/dataset/dataset_layout.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const wsr::fuzz::ScratchDir& scratch = wsr::fuzz::Scratch();
  const std::string truth_path = scratch.Write("groundtruth_positions.json", data, size);
  try {
    const wsr::dataset::GroundTruth truth = wsr::dataset::ReadGroundTruth(truth_path);
    if (truth.channel < wsr::kMinChannel || truth.channel > wsr::kMaxChannel) wsr::fuzz::Violated("channel range");
    for (const auto& [name, position] : truth.neighbour_positions_m) {
      if (!position.allFinite()) wsr::fuzz::Violated("non-finite position of " + name);
    }
  } catch (const wsr::InputError&) {
  }
  scratch.Write("root/config_files/dataset.json", data, size);
  try {
    (void)wsr::dataset::ReadDatasetConfig(scratch.path() + "/root");
  } catch (const wsr::InputError&) {
  }
  return 0;
}
