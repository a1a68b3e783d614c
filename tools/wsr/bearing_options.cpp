#include "bearing_options.hpp"

#include <utility>
#include <vector>

#include "wsr/config/bearing_config.hpp"
#include "wsr/config/node.hpp"
#include "wsr/config/offline_config.hpp"

namespace wsr::cli {

namespace {

// Help text of each flag; the keys are config::BearingKeys() without compat.
const std::vector<std::pair<std::string, std::string>>& FlagHelp() {
  static const std::vector<std::pair<std::string, std::string>> help{
      {"channel", "5 GHz channel number (default: from the data, else 108)"},
      {"method", "steering: planar_free_scale (default), planar or spatial (3D motion)"},
      {"subcarriers", "all_slope_removed (default), centre or all_true_frequency"},
      {"azimuth_bins", "azimuth bins over 360 deg (default 360)"},
      {"polar_bins", "polar bins over 0..180 deg (default 180)"},
      {"planar_polar_min_deg", "planar_free_scale polar window, lower edge (default 65)"},
      {"planar_polar_max_deg", "planar_free_scale polar window, upper edge (default 115)"},
      {"variance_threshold", "profile-variance rejection threshold (default 0.9)"},
      {"profile_tolerance",
       "largest error of the normalized profile the eigen-channel compression may add (default 0.01; 0 = exact)"},
      {"variance_domain", "where the variance is measured: azimuth (default), full or sphere"},
      {"min_packets", "fewer paired packets in the motion window: too_few_packets (default 50)"},
      {"max_packets", "at most this many packets, evenly spread (default 0 = all)"},
      {"motion_threshold_m", "moving once this far (per axis) from the start, m (default 0.006)"},
      {"peaks.max_count", "top-N peaks reported (default 5)"},
      {"peaks.min_relative_magnitude", "a peak must reach this fraction of the maximum (default 0.4)"},
      {"peaks.min_separation_deg", "peaks closer than this are one, deg (default 4)"},
      {"threads", "worker threads for each profile (default 1)"},
      {"origin",
       "bearing from: aperture_centroid (default, plane wave), start_pose or end_pose (near field, with range)"},
      {"near_field.range_min_m", "near-field range grid, nearest range, m (default 1)"},
      {"near_field.range_max_m", "near-field range grid, farthest finite range, m (default 30)"},
      {"near_field.range_bins", "near-field range grid, log-spaced ranges besides infinity (default 24)"}};
  return help;
}

}  // namespace

std::string FlagOf(const std::string& key) {
  std::string flag = "--" + key;
  for (char& c : flag) {
    if (c == '.' || c == '_') c = '-';
  }
  return flag;
}

void AddBearingFlags(CLI::App* cmd, BearingFlags& f) {
  cmd->add_flag("--compat", f.compat,
                "reproduce the published toolbox: its rules, and its settings as defaults (docs/configuration.md)");
  cmd->add_option("--config", f.config_path, "YAML with a 'bearing' section (config/offline.yaml); flags win over it");
  for (const auto& [key, help] : FlagHelp()) {
    const std::string k = key;
    cmd->add_option_function<std::string>(
        FlagOf(key), [&f, k](const std::string& value) { f.values[k] = value; }, help);
  }
}

OfflineSettings MakeOfflineConfig(const BearingFlags& f) {
  const pipeline::BearingConfig base = f.compat ? pipeline::CompatBearingConfig() : pipeline::BearingConfig{};
  config::OfflineConfig file;
  file.bearing = base;
  if (!f.config_path.empty()) file = config::LoadOfflineConfigFile(f.config_path, base);
  OfflineSettings out;
  const std::vector<std::pair<std::string, std::string>> values(f.values.begin(), f.values.end());
  out.bearing = config::LoadBearingConfig(config::Node::FromFlags(values), file.bearing);
  if (f.compat) out.bearing.compat = true;  // the flag wins over a file's `compat: false`
  out.antenna_offset_m = file.antenna_offset_m;
  out.channel_given = f.values.count("channel") > 0;
  return out;
}

}  // namespace wsr::cli
