#include "wsr/dataset/dataset_layout.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>

#include <nlohmann/json.hpp>

#include "wsr/channel/pairing.hpp"
#include "wsr/core/constants.hpp"
#include "wsr/core/error.hpp"

namespace fs = std::filesystem;

namespace wsr::dataset {
namespace {

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": invalid JSON: " + e.what());
  }
}

double Number(const nlohmann::json& j, const std::string& path, const std::string& key) {
  if (!j.is_number()) throw InputError(path + ": key '" + key + "' must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw InputError(path + ": key '" + key + "' is not finite");
  return v;
}

}  // namespace

std::optional<RunFiles> RunFilesOf(const std::string& rx_csi_path) {
  static const std::regex rx_re("csi_rx_(.+)\\.dat");
  std::smatch m;
  const fs::path rx_path(rx_csi_path);
  const std::string name = rx_path.filename().string();
  if (!std::regex_match(name, m, rx_re)) return std::nullopt;
  std::error_code ec;
  RunFiles run;
  run.run = m[1];
  const fs::path dir = rx_path.parent_path();
  run.dir = dir.string();
  run.location = dir.filename().string();
  run.set = dir.parent_path().filename().string();
  run.rx_csi_path = rx_path.string();
  const std::regex tx_re("csi_(tx[0-9]+)_" +
                         std::regex_replace(run.run, std::regex("[.^$|()\\[\\]{}*+?\\\\]"), "\\$&") + "\\.dat");
  for (const auto& e : fs::directory_iterator(dir.empty() ? fs::path(".") : dir, ec)) {
    std::smatch tm;
    const std::string fname = e.path().filename().string();
    if (std::regex_match(fname, tm, tx_re)) run.neighbours.push_back({tm[1], (dir / fname).string()});
  }
  std::sort(run.neighbours.begin(), run.neighbours.end(),
            [](const NeighbourFiles& a, const NeighbourFiles& b) { return a.name < b.name; });
  const std::pair<trajectory::TrajectoryFormat, std::string> traj[] = {
      {trajectory::TrajectoryFormat::kMocap, "rx_trajectory_" + run.run + "_.csv"},
      {trajectory::TrajectoryFormat::kT265, "t265_rx_trajectory_" + run.run + "_.csv"},
      {trajectory::TrajectoryFormat::kOdom, "odom_rx_trajectory_" + run.run + "_.csv"}};
  for (const auto& [fmt, fname] : traj) {
    if (fs::is_regular_file(dir / fname, ec)) run.trajectories[fmt] = (dir / fname).string();
  }
  if (fs::is_regular_file(dir / "groundtruth_positions.json", ec)) {
    run.groundtruth_path = (dir / "groundtruth_positions.json").string();
  }
  return run;
}

std::vector<RunFiles> FindRuns(const std::string& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw InputError(root + ": not a directory");
  std::vector<RunFiles> runs;
  for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (!it->is_regular_file(ec)) continue;
    if (auto run = RunFilesOf(it->path().string())) runs.push_back(std::move(*run));
  }
  if (runs.empty()) throw InputError(root + ": no runs found (no csi_rx_*.dat below it)");
  std::sort(runs.begin(), runs.end(), [](const RunFiles& a, const RunFiles& b) {
    return std::tie(a.set, a.location, a.run) < std::tie(b.set, b.location, b.run);
  });
  return runs;
}

GroundTruth ReadGroundTruth(const std::string& path) {
  const nlohmann::json j = ReadJson(path);
  GroundTruth gt;
  try {
    const double channel = Number(j.at("channel").at("value"), path, "channel.value");
    if (channel != std::floor(channel) || channel < kMinChannel || channel > kMaxChannel) {
      throw InputError(path + ": key 'channel.value' is " + j.at("channel").at("value").dump() +
                       ", not a 5 GHz channel number " + std::to_string(kMinChannel) + ".." +
                       std::to_string(kMaxChannel));
    }
    gt.channel = static_cast<int>(channel);
    // A location number: a whole number that fits an int (a cast of anything else is undefined).
    const double rx_id = Number(j.at("true_rx_position").at("value"), path, "true_rx_position.value");
    if (rx_id != std::floor(rx_id) || rx_id < 0 || rx_id > std::numeric_limits<int>::max()) {
      throw InputError(path + ": key 'true_rx_position.value' is " + j.at("true_rx_position").at("value").dump() +
                       ", not a location number 0.." + std::to_string(std::numeric_limits<int>::max()));
    }
    gt.rx_id = static_cast<int>(rx_id);
    for (const auto& [name, entry] : j.at("true_tx_positions").at("value").items()) {
      const auto& p = entry.at("position");
      gt.neighbour_positions_m[name] =
          Eigen::Vector3d(Number(p.at("x"), path, name + ".position.x"), Number(p.at("y"), path, name + ".position.y"),
                          Number(p.at("z"), path, name + ".position.z"));
    }
  } catch (const nlohmann::json::out_of_range& e) {
    throw InputError(path + ": missing key: " + e.what());
  } catch (const nlohmann::json::type_error& e) {
    throw InputError(path + ": wrong type: " + e.what());
  }
  return gt;
}

Eigen::Vector3d DefaultAntennaOffset(trajectory::TrajectoryFormat format) {
  switch (format) {
    case trajectory::TrajectoryFormat::kT265:
      return {0.0, 0.0, 0.06};
    case trajectory::TrajectoryFormat::kOdom:
      return {-0.15, -0.07, 0.06};
    default:
      return {0.0, 0.0, 0.0};
  }
}

DatasetConfig ReadDatasetConfig(const std::string& root) {
  DatasetConfig cfg;
  for (auto f : {trajectory::TrajectoryFormat::kMocap, trajectory::TrajectoryFormat::kT265,
                 trajectory::TrajectoryFormat::kOdom, trajectory::TrajectoryFormat::kGeneric}) {
    cfg.antenna_offset_m[f] = DefaultAntennaOffset(f);
  }
  const std::string path = root + "/config_files/dataset.json";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return cfg;
  const nlohmann::json j = ReadJson(path);
  if (j.contains("input_RX_channel_csi_fn")) {
    const auto& v = j["input_RX_channel_csi_fn"].value("value", nlohmann::json::object());
    if (v.contains("mac_id") && v["mac_id"].is_string()) {
      const auto mac = csi::ParseMac(v["mac_id"].get<std::string>());
      if (!mac) throw InputError(path + ": input_RX_channel_csi_fn.value.mac_id is not a MAC address");
      cfg.rx_mac = mac;
    }
  }
  if (j.contains("rx_mac_by_location")) {
    const nlohmann::json by_location = j["rx_mac_by_location"].value("value", nlohmann::json::object());
    for (const auto& [location, mac_text] : by_location.items()) {
      const auto mac = mac_text.is_string() ? csi::ParseMac(mac_text.get<std::string>()) : std::nullopt;
      if (!mac) throw InputError(path + ": rx_mac_by_location.value." + location + " is not a MAC address");
      cfg.rx_mac_by_location[location] = *mac;
    }
  }
  if (j.contains("input_TX_channel_csi_fn")) {
    // Named: iterating items() of the temporary that value() returns would dangle.
    const nlohmann::json tx_value = j["input_TX_channel_csi_fn"].value("value", nlohmann::json::object());
    for (const auto& [name, entry] : tx_value.items()) {
      if (!entry.contains("mac_id") || !entry["mac_id"].is_string()) continue;
      const auto mac = csi::ParseMac(entry["mac_id"].get<std::string>());
      if (!mac) throw InputError(path + ": input_TX_channel_csi_fn.value." + name + ".mac_id is not a MAC address");
      cfg.neighbour_macs[name] = *mac;
    }
  }
  if (j.contains("antenna_position_offset")) {
    const auto& o = j["antenna_position_offset"];
    const std::pair<const char*, trajectory::TrajectoryFormat> keys[] = {
        {"mocap_offset", trajectory::TrajectoryFormat::kMocap},
        {"t265_offset", trajectory::TrajectoryFormat::kT265},
        {"odom_offset", trajectory::TrajectoryFormat::kOdom}};
    for (const auto& [key, fmt] : keys) {
      if (!o.contains(key)) continue;
      const auto& a = o[key];
      if (!a.is_array() || a.size() != 3)
        throw InputError(path + ": antenna_position_offset." + key + " must be [x, y, z]");
      cfg.antenna_offset_m[fmt] =
          Eigen::Vector3d(Number(a[0], path, key), Number(a[1], path, key), Number(a[2], path, key));
    }
  }
  return cfg;
}

std::optional<csi::MacAddress> RxMacOf(const DatasetConfig& config, const RunFiles& run) {
  const auto it = config.rx_mac_by_location.find(run.set + "/" + run.location);
  return it != config.rx_mac_by_location.end() ? std::optional<csi::MacAddress>(it->second) : config.rx_mac;
}

csi::MacAddress InferRxMac(const std::vector<std::vector<csi::CsiRecord>>& neighbour_logs) {
  std::map<csi::MacAddress, std::size_t> counts;
  for (const auto& log : neighbour_logs) {
    for (const csi::CsiRecord& r : log) ++counts[r.mac];
  }
  csi::MacAddress best{};
  std::size_t best_count = 0;
  for (const auto& [mac, n] : counts) {
    if (n > best_count) {
      best = mac;
      best_count = n;
    }
  }
  return best;
}

std::optional<csi::MacAddress> InferNeighbourMac(const std::vector<csi::CsiRecord>& rx_log,
                                                 const std::vector<csi::CsiRecord>& neighbour_log,
                                                 const csi::MacAddress& rx_mac) {
  const std::vector<csi::CsiRecord> reverse = channel::FilterByMac(neighbour_log, rx_mac);
  std::map<csi::MacAddress, std::size_t> candidates;
  for (const csi::CsiRecord& r : rx_log) {
    if (r.mac != rx_mac) ++candidates[r.mac];
  }
  std::optional<csi::MacAddress> best;
  double best_score = -2.0;
  for (const auto& [mac, n] : candidates) {
    if (n < 10) continue;
    const std::vector<csi::CsiRecord> forward = channel::FilterByMac(rx_log, mac);
    const channel::PairingResult pairing = channel::PairByPacketId(forward, reverse);
    if (pairing.pairs.empty()) continue;
    // Mean Pearson correlation over subcarriers of |F| and |R| (reciprocal channel), on up to 300 pairs.
    const std::size_t step = std::max<std::size_t>(1, pairing.pairs.size() / 300);
    double score = 0.0;
    int used = 0;
    for (std::size_t p = 0; p < pairing.pairs.size(); p += step) {
      const csi::CsiRecord& f = forward[pairing.pairs[p].forward];
      const csi::CsiRecord& r = reverse[pairing.pairs[p].reverse];
      double mf = 0, mr = 0, sff = 0, srr = 0, sfr = 0;
      double a[30], b[30];
      for (int s = 0; s < 30; ++s) {
        a[s] = std::abs(f.AtAntenna(s, 0, 0));
        b[s] = std::abs(r.AtAntenna(s, 0, 0));
        mf += a[s] / 30;
        mr += b[s] / 30;
      }
      for (int s = 0; s < 30; ++s) {
        sff += (a[s] - mf) * (a[s] - mf);
        srr += (b[s] - mr) * (b[s] - mr);
        sfr += (a[s] - mf) * (b[s] - mr);
      }
      if (sff > 0 && srr > 0) {
        score += sfr / std::sqrt(sff * srr);
        ++used;
      }
    }
    if (used == 0) continue;
    score /= used;
    if (score > best_score) {
      best_score = score;
      best = mac;
    }
  }
  return best;
}

}  // namespace wsr::dataset
