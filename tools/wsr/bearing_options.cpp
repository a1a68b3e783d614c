#include "bearing_options.hpp"

#include <cmath>
#include <cstdio>

#include <yaml-cpp/yaml.h>

#include "wsr/core/error.hpp"

namespace wsr::cli {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& key, const std::string& why) {
  throw InputError(path + ": " + key + ": " + why);
}

double GetNumber(const YAML::Node& node, const std::string& path, const std::string& key, double lo, double hi) {
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(path, key, "must be a number");
  }
  if (!std::isfinite(v) || v < lo || v > hi) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "out of range [%g, %g]: %g", lo, hi, v);
    Fail(path, key, buf);
  }
  return v;
}

int GetInt(const YAML::Node& node, const std::string& path, const std::string& key, int lo, int hi) {
  const double v = GetNumber(node, path, key, -1e300, 1e300);
  if (v != std::floor(v)) Fail(path, key, "must be an integer");
  return static_cast<int>(GetNumber(node, path, key, lo, hi));
}

std::string GetString(const YAML::Node& node, const std::string& path, const std::string& key) {
  try {
    return node.as<std::string>();
  } catch (const YAML::Exception&) {
    Fail(path, key, "must be a string");
  }
}

SteeringMethod ParseMethod(const std::string& s, const std::string& where) {
  if (s == "planar-free-scale" || s == "planar_free_scale") return SteeringMethod::kPlanarFreeScale;
  if (s == "planar" || s == "2d") return SteeringMethod::kPlanar;
  if (s == "spatial" || s == "3d") return SteeringMethod::kSpatial;
  throw InputError(where + ": unknown steering method '" + s + "' (planar-free-scale, planar, spatial)");
}

SubcarrierMode ParseSubcarriers(const std::string& s, const std::string& where) {
  if (s == "centre" || s == "center") return SubcarrierMode::kCentre;
  if (s == "all") return SubcarrierMode::kAllSlopeRemoved;
  if (s == "all-raw") return SubcarrierMode::kAllTrueFrequency;
  throw InputError(where + ": unknown subcarrier mode '" + s + "' (centre, all, all-raw)");
}

void ApplyYaml(const std::string& path, OfflineConfig& cfg) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot open config");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": invalid YAML: " + e.what());
  }
  const YAML::Node node = root["bearing"];
  if (!node || !node.IsMap()) throw InputError(path + ": missing top-level section 'bearing'");
  static const char* kKnown[] = {"channel",
                                 "method",
                                 "subcarriers",
                                 "azimuth_bins",
                                 "polar_bins",
                                 "planar_polar_min_deg",
                                 "planar_polar_max_deg",
                                 "variance_threshold",
                                 "min_packets",
                                 "max_packets",
                                 "motion_threshold_m",
                                 "peaks",
                                 "antenna_offset_m",
                                 "threads",
                                 "variance_domain"};
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(std::begin(kKnown), std::end(kKnown), key) == std::end(kKnown)) {
      Fail(path, "bearing." + key, "unknown key");
    }
  }
  BearingConfig& b = cfg.bearing;
  if (node["channel"]) b.channel = GetInt(node["channel"], path, "bearing.channel", 1, 196);
  if (node["method"])
    b.method = ParseMethod(GetString(node["method"], path, "bearing.method"), path + ": bearing.method");
  if (node["subcarriers"]) {
    b.subcarriers =
        ParseSubcarriers(GetString(node["subcarriers"], path, "bearing.subcarriers"), path + ": bearing.subcarriers");
  }
  if (node["azimuth_bins"]) b.grid.n_azimuth = GetInt(node["azimuth_bins"], path, "bearing.azimuth_bins", 8, 7200);
  if (node["polar_bins"]) b.grid.n_polar = GetInt(node["polar_bins"], path, "bearing.polar_bins", 1, 3600);
  if (node["planar_polar_min_deg"]) {
    b.planar_polar_min_deg = GetNumber(node["planar_polar_min_deg"], path, "bearing.planar_polar_min_deg", 0, 90);
  }
  if (node["planar_polar_max_deg"]) {
    b.planar_polar_max_deg = GetNumber(node["planar_polar_max_deg"], path, "bearing.planar_polar_max_deg", 90, 180);
  }
  if (node["variance_threshold"]) {
    b.variance_threshold = GetNumber(node["variance_threshold"], path, "bearing.variance_threshold", 0, 10);
  }
  if (node["min_packets"]) b.min_packets = GetInt(node["min_packets"], path, "bearing.min_packets", 1, 1000000);
  if (node["max_packets"]) b.max_packets = GetInt(node["max_packets"], path, "bearing.max_packets", 0, 1000000);
  if (node["motion_threshold_m"]) {
    b.motion_threshold_m = GetNumber(node["motion_threshold_m"], path, "bearing.motion_threshold_m", 0, 1);
  }
  if (node["variance_domain"]) {
    const std::string d = GetString(node["variance_domain"], path, "bearing.variance_domain");
    if (d == "azimuth")
      b.variance_domain = VarianceDomain::kAzimuth;
    else if (d == "full")
      b.variance_domain = VarianceDomain::kFull;
    else if (d == "sphere")
      b.variance_domain = VarianceDomain::kSphere;
    else
      Fail(path, "bearing.variance_domain", "must be azimuth, full or sphere, got '" + d + "'");
  }
  if (node["threads"]) b.threads = GetInt(node["threads"], path, "bearing.threads", 1, 256);
  if (const YAML::Node p = node["peaks"]) {
    if (p["max_count"]) b.peaks.max_peaks = GetInt(p["max_count"], path, "bearing.peaks.max_count", 1, 100);
    if (p["min_relative_magnitude"]) {
      b.peaks.min_relative_magnitude =
          GetNumber(p["min_relative_magnitude"], path, "bearing.peaks.min_relative_magnitude", 0, 1);
    }
    if (p["min_separation_deg"]) {
      b.peaks.min_separation_deg = GetNumber(p["min_separation_deg"], path, "bearing.peaks.min_separation_deg", 0, 180);
    }
  }
  if (const YAML::Node o = node["antenna_offset_m"]) {
    if (!o.IsSequence() || o.size() != 3) Fail(path, "bearing.antenna_offset_m", "must be [x, y, z]");
    cfg.antenna_offset_m = Eigen::Vector3d(GetNumber(o[0], path, "bearing.antenna_offset_m[0]", -10, 10),
                                           GetNumber(o[1], path, "bearing.antenna_offset_m[1]", -10, 10),
                                           GetNumber(o[2], path, "bearing.antenna_offset_m[2]", -10, 10));
  }
  if (b.planar_polar_max_deg <= b.planar_polar_min_deg) {
    Fail(path, "bearing.planar_polar_max_deg", "must be above planar_polar_min_deg");
  }
}

}  // namespace

bool ParseGrid(const std::string& text, int* n_azimuth, int* n_polar) {
  int a = 0, p = 0;
  char x = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &a, &x, &p, &tail) != 3 || (x != 'x' && x != 'X')) return false;
  if (a < 8 || a > 7200 || p < 1 || p > 3600) return false;
  *n_azimuth = a;
  *n_polar = p;
  return true;
}

void AddBearingFlags(CLI::App* cmd, BearingFlags& f) {
  cmd->add_flag("--compat", f.compat, "reproduce the published toolbox's numbers (its grid, κ, rules)");
  cmd->add_option("--mode", f.mode, "2d (planar motion, the default) or 3d (full sphere, elevation reported)")
      ->check(CLI::IsMember({"2d", "3d"}));
  cmd->add_option("--method", f.method, "steering for 2d: planar-free-scale (default) or planar")
      ->check(CLI::IsMember({"planar-free-scale", "planar", "spatial"}));
  cmd->add_option("--subcarriers", f.subcarriers,
                  "all (30, delay slope removed; default), centre (one value per packet), all-raw (30 at their true "
                  "frequencies)")
      ->check(CLI::IsMember({"centre", "center", "all", "all-raw"}));
  cmd->add_option("--config", f.config_path, "YAML with a 'bearing' section (see config/offline.yaml)");
  cmd->add_option("--threshold", f.threshold, "profile-variance rejection threshold τ (default 0.9)");
  cmd->add_option("--channel", f.channel, "5 GHz channel number (default: from the data, else 108)");
  cmd->add_option("--grid", f.grid, "azimuth x polar bins, e.g. 360x180");
  cmd->add_option("--threads", f.threads, "worker threads for each profile")->check(CLI::Range(1, 64));
}

OfflineConfig MakeOfflineConfig(const BearingFlags& f) {
  OfflineConfig cfg;
  BearingConfig& b = cfg.bearing;
  if (f.compat) {
    // The settings of the published outputs (config_files/dataset.json).
    b.compat = true;
    b.grid.n_polar = 180;
    b.max_packets = 1500;
    b.min_packets = 1;
    b.peaks.max_peaks = 5;
    b.peaks.min_relative_magnitude = 0.40;
    b.peaks.min_separation_deg = 4;
  }
  if (!f.config_path.empty()) ApplyYaml(f.config_path, cfg);
  if (f.mode == "3d") b.method = SteeringMethod::kSpatial;
  if (f.mode == "2d" && b.method == SteeringMethod::kSpatial) b.method = SteeringMethod::kPlanarFreeScale;
  if (!f.method.empty()) b.method = ParseMethod(f.method, "--method");
  if (!f.subcarriers.empty()) b.subcarriers = ParseSubcarriers(f.subcarriers, "--subcarriers");
  if (f.threshold) {
    if (!(*f.threshold >= 0.0)) throw InputError("--threshold must be ≥ 0");
    b.variance_threshold = *f.threshold;
  }
  if (f.channel) b.channel = *f.channel;
  if (!f.grid.empty() && !ParseGrid(f.grid, &b.grid.n_azimuth, &b.grid.n_polar)) {
    throw InputError("--grid: expected AZxPOLAR with 8..7200 x 1..3600 bins, got '" + f.grid + "'");
  }
  b.threads = std::max(b.threads, f.threads);
  return cfg;
}

}  // namespace wsr::cli
