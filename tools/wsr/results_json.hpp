#pragma once
// JSON forms of evaluation results: wsr's own schema and the published toolbox's (wsr-json).

#include <nlohmann/json.hpp>

#include "plot.hpp"
#include "wsr/dataset/evaluation.hpp"

namespace wsr::cli {

nlohmann::json SampleToJson(const dataset::Sample& s);
nlohmann::json LocalizationToJson(const dataset::RunLocalization& l);
// The published toolbox's per-neighbour object (a_INFO_Transmitting_robot, ...), keyed "1".."N".
nlohmann::json RunToWsrJson(const dataset::RunResult& run, const pipeline::BearingConfig& config,
                            const std::string& displacement);
// The profile file of 'wsr aoa --profile-out', read by 'wsr profile-png' (format in kProfileFileFormat).
nlohmann::json ProfileFigureToJson(const ProfileFigure& figure);
// Throws InputError naming 'path' and the field when the JSON is not a profile file.
ProfileFigure ProfileFigureFromJson(const nlohmann::json& j, const std::string& path);

// What the profile file holds, for the commands' help and docs/.
inline constexpr const char* kProfileFileFormat =
    "{\"run\", \"neighbour\", \"displacement\", \"method\", \"grid\": {n_azimuth, n_polar, azimuth_min_deg,\n"
    " azimuth_max_deg, polar_min_deg, polar_max_deg, inclusive_endpoints}, \"azimuth_deg\": [...],\n"
    " \"polar_deg\": [...], \"values\": [[...] one row per polar angle], \"peaks\": [{azimuth_deg,\n"
    " elevation_deg, map_polar_deg, magnitude} the reported top-N, first = estimate], \"profile_variance\",\n"
    " \"rejected\", \"groundtruth\": {azimuth_deg, elevation_deg} or null}";

}  // namespace wsr::cli
