#pragma once
// Command-line and YAML options shared by 'wsr aoa' and 'wsr eval', turned into a BearingConfig.

#include <optional>
#include <string>

#include <CLI/CLI.hpp>
#include <Eigen/Core>

#include "wsr/pipeline/bearing_pipeline.hpp"

namespace wsr::cli {

struct BearingFlags {
  bool compat = false;
  std::string mode;         // "", "2d", "3d"
  std::string method;       // "", "planar-free-scale", "planar", "spatial"
  std::string subcarriers;  // "", "centre", "all"
  std::string config_path;  // YAML (config/offline.yaml layout)
  std::optional<double> threshold;
  std::optional<int> channel;
  std::string grid;  // "360x180"
  int threads = 1;
};

void AddBearingFlags(CLI::App* cmd, BearingFlags& flags);

struct OfflineConfig {
  BearingConfig bearing;
  std::optional<Eigen::Vector3d> antenna_offset_m;  // overrides the dataset/default offset
};

// Defaults → YAML file (validated, one named error per failure, throws InputError) → flags.
// compat uses the reference's published settings (dataset.json): θ 180 bins, 1500 packets cap,
// top-N 5 / 40 % / 4 bins, threshold 0.9.
OfflineConfig MakeOfflineConfig(const BearingFlags& flags);

// Parses "360x180".
bool ParseGrid(const std::string& text, int* n_azimuth, int* n_polar);

}  // namespace wsr::cli
