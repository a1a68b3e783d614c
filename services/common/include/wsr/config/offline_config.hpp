#pragma once
// config/offline.yaml: the settings of `wsr aoa --config` and `wsr eval --config`. A top-level
// `bearing:` section (wsr/config/bearing_config.hpp) and the antenna offset of the offline runs.

#include <optional>
#include <string>

#include <Eigen/Core>

#include "wsr/pipeline/bearing_pipeline.hpp"

namespace wsr::config {

struct OfflineConfig {
  pipeline::BearingConfig bearing;
  // Antenna position relative to the trajectory's origin (robot frame at the start pose); overrides
  // the dataset's per-sensor offsets when given.
  std::optional<Eigen::Vector3d> antenna_offset_m;
};

// Reads 'path' over 'base' (keys absent keep base's values); throws ConfigError.
OfflineConfig LoadOfflineConfigFile(const std::string& path,
                                    const pipeline::BearingConfig& base = pipeline::BearingConfig{});

}  // namespace wsr::config
