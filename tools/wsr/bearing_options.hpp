#pragma once
// The bearing settings of 'wsr aoa' and 'wsr eval': defaults (the core's) -> `--config FILE` (the
// config/offline.yaml layout) -> flags. The flags are the keys of a bearing section with '_' -> '-'
// (--variance-threshold, --peaks-max-count, ...), read by the same loader as the YAML, so that they
// take the same values and ranges (docs/configuration.md).

#include <map>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include "wsr/pipeline/bearing_pipeline.hpp"

namespace wsr::cli {

struct BearingFlags {
  bool compat = false;
  std::string config_path;                    // YAML with a `bearing:` section
  std::map<std::string, std::string> values;  // bearing key ("peaks.max_count") -> the flag's text
};

// Adds --compat, --config and one flag per bearing key.
void AddBearingFlags(CLI::App* cmd, BearingFlags& flags);
// The flag of a bearing key: "peaks.max_count" -> "--peaks-max-count".
std::string FlagOf(const std::string& key);

struct OfflineSettings {
  pipeline::BearingConfig bearing;
  std::optional<Eigen::Vector3d> antenna_offset_m;  // overrides the dataset/default offset
  bool channel_given = false;                       // --channel (else the data's channel wins)
};

// Throws config::ConfigError (an InputError) naming the file, line and key, or the flag.
OfflineSettings MakeOfflineConfig(const BearingFlags& flags);

}  // namespace wsr::cli
