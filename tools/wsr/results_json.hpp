#pragma once
// JSON forms of evaluation results: wsr's own schema and the published toolbox's (wsr-json).

#include <nlohmann/json.hpp>

#include "wsr/dataset/evaluation.hpp"

namespace wsr::cli {

nlohmann::json SampleToJson(const dataset::Sample& s);
nlohmann::json LocalizationToJson(const dataset::RunLocalization& l);
// The published toolbox's per-neighbour object (a_INFO_Transmitting_robot, ...), keyed "1".."N".
nlohmann::json RunToWsrJson(const dataset::RunResult& run, const BearingConfig& config,
                            const std::string& displacement);
// A profile as written by --profile-out: {"azimuth_deg":[...],"polar_deg":[...],"values":[[...]...]} (rows = polar).
nlohmann::json ProfileToJson(const AoaProfile& p);

}  // namespace wsr::cli
