#pragma once
// What `wsr eval` prints and draws once every run is evaluated: the |azimuth error| table per set and
// pooled LOS / NLOS, the published protocol's localization, the published toolbox's figures on the
// same samples, and the error CDF.

#include <array>
#include <string>
#include <vector>

#include "wsr/dataset/evaluation.hpp"

namespace wsr::cli {

struct EvalReport {
  const std::vector<dataset::RunResult>& runs;  // the runs evaluated
  const std::vector<const dataset::Sample*>& samples;
  const std::vector<dataset::RunLocalization>& protocol;  // dataset::ProtocolLocalizations
  std::size_t skipped_runs;
  std::string dataset;       // --dataset
  std::string displacement;  // --displacement as given
  trajectory::TrajectoryFormat displacement_format;
  const pipeline::BearingConfig& bearing;
};

void PrintEvalSummary(const EvalReport& report);

// The published toolbox's |azimuth error| on the same samples ([0] LOS, [1] NLOS), all and kept.
struct PublishedErrors {
  std::string ref_path;  // "" when there is none
  std::array<std::vector<double>, 2> all, kept;
};
// Reads 'reference' (default: DATASET/reference_results_dev.json when present) and prints its figures
// beside ours. Throws InputError naming the file when it cannot be read.
PublishedErrors PrintPublishedComparison(const EvalReport& report, const std::string& reference);

// Per class: ours kept and all valid, and the published toolbox's beside them.
void DrawEvalCdf(const EvalReport& report, const PublishedErrors& published, const std::string& png_path);

}  // namespace wsr::cli
