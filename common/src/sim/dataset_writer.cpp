#include "wsr/sim/dataset_writer.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "wsr/core/angles.hpp"
#include "wsr/core/error.hpp"

namespace wsr::sim {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using ordered_json = nlohmann::ordered_json;

std::string RunNameFromEpoch(double epoch_s) {
  const std::time_t t = static_cast<std::time_t>(std::floor(epoch_s));
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d_%H%M%S", &tm);
  return buf;
}

std::vector<uint8_t> EncodeLog(const std::vector<csi::CsiRecord>& records, bool torn_tail) {
  std::vector<uint8_t> bytes;
  std::vector<std::size_t> boundaries{0};
  for (const csi::CsiRecord& r : records) {
    const std::vector<uint8_t> framed = csi::EncodeDatRecord(r);
    bytes.insert(bytes.end(), framed.begin(), framed.end());
    boundaries.push_back(bytes.size());
  }
  if (!torn_tail || records.empty()) return bytes;
  auto on_boundary = [&](std::size_t cut) { return std::binary_search(boundaries.begin(), boundaries.end(), cut); };
  constexpr std::size_t kPage = 4096;
  std::size_t cut = bytes.size() / kPage * kPage;
  while (cut > 0 && on_boundary(cut)) cut -= kPage;
  if (cut == 0) {
    // Shorter than a page: tear the last record in the middle instead.
    const std::size_t last = boundaries[boundaries.size() - 2];
    cut = last + (bytes.size() - last) / 2;
  }
  bytes.resize(cut);
  return bytes;
}

namespace {

void WriteFile(const fs::path& path, const void* data, std::size_t size) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw InputError("cannot create " + path.string());
  f.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  f.close();
  if (!f) throw InputError("cannot write " + path.string());
}

void WriteText(const fs::path& path, const std::string& text) { WriteFile(path, text.data(), text.size()); }

json DescValue(const std::string& desc, json value) { return json{{"desc", desc}, {"value", std::move(value)}}; }

json Xyz(const Eigen::Vector3d& v) { return json{{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }

// The published dataset.json's keys and values (grid, top-N, pairing settings), with this team's MACs,
// channel, antenna offsets and neighbour positions. Unknown to the simulator: kept as published.
ordered_json BaseDatasetConfig() {
  ordered_json c;
  c["c"] = DescValue("Speed of light, default 3e8 m/s", 3e8);
  c["bandwidth"] = DescValue("20 MHz", 20e6);
  c["channel"] = DescValue("wireless channel used in the 5.0 GHz range", 108);
  c["subCarrier"] =
      DescValue("subcarrier for the channel [1,..,30]. Default is 15.5 that corresponds to the center freqency.", 15.5);
  c["scnum_start"] = DescValue("starting subcarrier number for forward-reverse music/bartlett", 15);
  c["scnum_end"] = DescValue("end subcarrier number for forward-reverse music/bartlett", 16);
  c["multiple_sub_carriers"] = DescValue("Use multiple sub-carriers", false);
  c["nphi"] = DescValue("resolution of phi angle", 360);
  c["ntheta"] = DescValue("resolution of theta angle", 180);
  c["phi_min"] = DescValue("Minimum azimuth angle", -180);
  c["phi_max"] = DescValue("Maximum azimuth angle", 180);
  c["theta_min"] = DescValue("Minumum elevation angle", 0);
  c["theta_max"] = DescValue("Maximum elevation angle", 180);
  c["normalize_profile"] = DescValue("Normalize the profile", true);
  c["topN_count"] = DescValue("Top N AOA angles to return from AOA profile", 5);
  c["Magic_MAC_ID"] = DescValue("MAC ID of RX_SAR robot", "00:16:EA:12:34:56");
  c["use_magic_mac"] = DescValue("Flag to use magic mac-id or not", false);
  c["true_tx_positions"] = DescValue("True groundtruth positions of TX for checking accuracy", json::object());
  c["input_TX_channel_csi_fn"] =
      DescValue("Forward channel csi File for each of the neighboring TX robots", json::object());
  c["input_RX_channel_csi_fn"] =
      DescValue("Reverse channel csi File stored on the RX robot which is performing 3D SAR", json::object());
  c["max_packets_to_process"] = DescValue("Maximum number of csi packets to process", 1500);
  c["min_packets_to_process"] = DescValue("Minimum number of csi packets to process", 1);
  c["use_max_packets_threshold"] = DescValue("Flag to enable/disable max packet threshold", true);
  c["use_relative_trajectory"] = DescValue("Flag to enable/disbale usage of relative trajectory", false);
  c["interpolate_phase"] = DescValue("flag for phase angle interpolation", true);
  c["time_offset"] = DescValue("offset for time diff on different robots", 1e-05);
  c["time_threshold"] = DescValue("threshold for paring forward and backward channel", 0.0006);
  c["peak_radius"] = DescValue("radius of patch to ignore neighbor peak in degree", 4);
  c["trajectory_type"] = DescValue("Trajectory of robots (2D or 3D). Impacts AOA error calculation", "2D");
  c["sub_sample_channel_data"] =
      DescValue("flag for enabling subsampling of channle data to reduce packet count", false);
  c["antenna_position_offset"] = json{{"desc", "offset between center of displacement center and antenna tip (meters)"},
                                      {"mocap_offset", {0.0, 0.0, 0.0}},
                                      {"t265_offset", {0.0, 0.0, 0.06}},
                                      {"odom_offset", {-0.15, -0.07, 0.06}}};
  c["get_mean_pose_RX"] = DescValue("Get mean pose of the RX along its sub-trajectory", false);
  c["use_packet_id"] = DescValue("Match forward-reverse packets using packet id instead of timestamps", true);
  c["top_N_magnitude"] = DescValue(
      "Minumum realtive magnitude of a peak with respect to the top peak (in precentage) in order to be considered in "
      "top N peaks",
      40);
  c["simulated"] = DescValue("written by 'wsr simulate' (not part of the published file)", true);
  return c;
}

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

std::vector<std::string> TxNames(const Scenario& scenario) {
  // tx followed by 1 to 18 digits (longer numbers are no tx<N> a requester could be numbered after).
  auto tx_number = [](const std::string& name) -> long long {
    if (name.size() <= 2 || name.size() > 20 || name.compare(0, 2, "tx") != 0) return -1;
    for (std::size_t i = 2; i < name.size(); ++i) {
      if (!std::isdigit(static_cast<unsigned char>(name[i]))) return -1;
    }
    return std::stoll(name.substr(2));
  };
  long long highest = 1;  // the dataset's neighbours start at tx2 (robot 1 was the SAR robot)
  for (const RobotSpec& r : scenario.robots) highest = std::max(highest, tx_number(r.name));
  std::vector<std::string> names;
  for (const RobotSpec& r : scenario.robots) {
    const bool keeps = r.role == Role::kNeighbour || tx_number(r.name) >= 0;
    names.push_back(keeps ? r.name : "tx" + std::to_string(++highest));
  }
  return names;
}

RunTruth ComputeRunTruth(const SimulatedTeam& team, const std::vector<LoggedRecord>& records) {
  return ComputeRunTruth(team, records, team.requester());
}

RunTruth ComputeRunTruth(const SimulatedTeam& team, const std::vector<LoggedRecord>& records, std::size_t rq) {
  RunTruth t;
  t.requester = rq;
  const Scenario& s = team.scenario();
  // Motion window of the requester, sampled on a fine grid.
  const double end = team.EndTimeS();
  const int n = std::max(2, static_cast<int>(end * 1000.0));
  bool seen = false;
  Eigen::Vector3d sum(0, 0, 0);
  int count = 0;
  std::vector<double> window_s;  // the grid times inside the motion window
  const Eigen::Vector3d p0 = team.TrueState(rq, 0.0).position_m;
  const Eigen::Vector3d p_end = team.TrueState(rq, end).position_m;
  for (int k = 0; k <= n; ++k) {
    const double ts = end * k / n;
    const Eigen::Vector3d p = team.TrueState(rq, ts).position_m;
    // The same rule as the consumer's motion detection: left the start, not yet at the end (6 mm).
    const bool left = ((p - p0).cwiseAbs().maxCoeff() > 0.006);
    const bool not_settled = ((p - p_end).cwiseAbs().maxCoeff() > 0.006);
    if (left && !seen) {
      seen = true;
      t.motion_start_sim_s = ts;
    }
    if (seen && not_settled) {
      t.motion_end_sim_s = ts;
      sum += p;
      ++count;
      window_s.push_back(ts);
    }
  }
  t.rx_start_m = team.TrueState(rq, t.motion_start_sim_s).position_m;
  const Eigen::Vector3d centroid = count > 0 ? Eigen::Vector3d(sum / count) : t.rx_start_m;
  const std::vector<std::string> tx_names = TxNames(s);
  for (std::size_t nb = 0; nb < s.robots.size(); ++nb) {
    if (nb == rq) continue;
    LinkTruth l;
    l.name = tx_names[nb];
    l.robot = nb;
    l.requester = s.robots[nb].role == Role::kRequester;
    l.mac = s.robots[nb].mac;
    l.position_m = team.TrueState(nb, t.motion_start_sim_s).position_m;
    // A robot that moves while the requester does (by the same 6 mm rule) has no one position: its mean.
    Eigen::Vector3d nb_sum(0, 0, 0);
    for (double ts : window_s) {
      const Eigen::Vector3d p = team.TrueState(nb, ts).position_m;
      nb_sum += p;
      l.moves_during_motion = l.moves_during_motion || (p - l.position_m).cwiseAbs().maxCoeff() > 0.006;
    }
    if (l.moves_during_motion) l.position_m = nb_sum / static_cast<double>(window_s.size());
    for (const LoggedRecord& r : records) {
      if (r.robot == rq && r.transmitter == nb) ++l.forward_records;
      if (r.robot == nb && r.transmitter == rq) ++l.reverse_records;
    }
    auto bearing = [&](const Eigen::Vector3d& from, double* az, double* polar) {
      const Eigen::Vector3d d = l.position_m - from;
      *az = RadToDeg(std::atan2(d.y(), d.x()));
      *polar = RadToDeg(std::atan2(d.head<2>().norm(), d.z()));
    };
    bearing(t.rx_start_m, &l.azimuth_from_start_deg, &l.polar_from_start_deg);
    bearing(centroid, &l.azimuth_from_centroid_deg, &l.polar_from_centroid_deg);
    l.range_from_start_m = (l.position_m - t.rx_start_m).norm();
    l.range_from_end_m = (l.position_m - team.TrueState(rq, t.motion_end_sim_s).position_m).norm();
    t.links.push_back(l);
  }
  t.stats = team.stats();
  return t;
}

std::vector<RunTruth> WriteDataset(const Scenario& scenario, const std::string& out_dir, const std::string& run_name) {
  ValidateScenario(scenario);
  const std::vector<std::size_t> requesters = scenario.RequesterIndices();
  // One requester: the layout as published. Several: one run each, in a location of its own.
  const bool several = requesters.size() > 1;
  SimulatedTeam team(scenario);
  const StepOutput all = team.RunToEnd();
  const std::string run = !run_name.empty()                   ? run_name
                          : !scenario.output.run_name.empty() ? scenario.output.run_name
                                                              : RunNameFromEpoch(scenario.start_epoch_s);
  const fs::path root(out_dir);
  std::error_code ec;
  fs::create_directories(root / "config_files", ec);
  if (ec) throw InputError("cannot create " + (root / "config_files").string() + ": " + ec.message());
  const std::vector<std::string> tx_names = TxNames(scenario);

  // Every robot's log (in reception order) and every requester's poses, the same in each run.
  std::vector<std::vector<uint8_t>> log_bytes(scenario.robots.size());
  {
    std::vector<std::vector<csi::CsiRecord>> logs(scenario.robots.size());
    for (const LoggedRecord& r : all.records) logs[r.robot].push_back(r.record);
    for (std::size_t i = 0; i < logs.size(); ++i) log_bytes[i] = EncodeLog(logs[i], scenario.radio.torn_tail);
  }
  std::map<std::pair<std::size_t, PoseSensor>, std::vector<trajectory::PoseSample>> poses;
  for (const PoseOutput& p : all.poses) poses[{p.robot, p.sensor}].push_back(p.sample);

  // dataset.json: merged with an existing one (several scenarios into one DIR) when MACs agree.
  const fs::path cfg_path = root / "config_files" / "dataset.json";
  ordered_json cfg = BaseDatasetConfig();
  if (fs::exists(cfg_path)) {
    std::ifstream in(cfg_path);
    try {
      cfg = ordered_json::parse(in);
    } catch (const std::exception& e) {
      throw InputError(cfg_path.string() + ": not valid JSON (" + e.what() + "); remove it or choose another --out");
    }
  }
  auto check_mac_text = [&](const ordered_json& text, const std::string& who, const csi::MacAddress& mac) {
    const auto old = text.is_string() ? csi::ParseMac(text.get<std::string>()) : std::nullopt;
    if (!old || *old != mac) {
      throw InputError(cfg_path.string() + ": " + who + " has MAC " +
                       (text.is_string() ? text.get<std::string>() : text.dump()) + " but scenario '" + scenario.name +
                       "' gives " + csi::FormatMac(mac) + "; use another --out or the same MACs");
    }
  };
  auto check_mac = [&](const ordered_json& entry, const std::string& who, const csi::MacAddress& mac) {
    if (entry.contains("mac_id")) check_mac_text(entry["mac_id"], who, mac);
  };

  std::vector<RunTruth> truths;
  for (std::size_t k = 0; k < requesters.size(); ++k) {
    const std::size_t rq = requesters[k];
    RunTruth truth = ComputeRunTruth(team, all.records, rq);
    truth.run_name = run;
    const std::string location =
        several ? scenario.output.location_name + "_" + scenario.robots[rq].name : scenario.output.location_name;
    const fs::path rel = fs::path("Dataset") / "2D-Displacement_raw_data" / scenario.output.set_name / location;
    const fs::path loc = root / rel;
    fs::create_directories(loc, ec);
    if (ec) throw InputError("cannot create " + loc.string() + ": " + ec.message());
    truth.location_dir = loc.string();

    // CSI logs, one per robot: this requester's is csi_rx.
    auto log_name = [&](std::size_t i) {
      return (i == rq ? std::string("csi_rx_") : "csi_" + tx_names[i] + "_") + run + ".dat";
    };
    for (std::size_t i = 0; i < log_bytes.size(); ++i) {
      const fs::path p = loc / log_name(i);
      WriteFile(p, log_bytes[i].data(), log_bytes[i].size());
      truth.files.push_back(p.string());
    }

    // Trajectories of this requester.
    const std::pair<PoseSensor, std::pair<const char*, trajectory::TrajectoryFormat>> csvs[] = {
        {PoseSensor::kMocap, {"rx_trajectory_", trajectory::TrajectoryFormat::kMocap}},
        {PoseSensor::kT265, {"t265_rx_trajectory_", trajectory::TrajectoryFormat::kT265}},
        {PoseSensor::kOdom, {"odom_rx_trajectory_", trajectory::TrajectoryFormat::kOdom}}};
    for (const auto& [sensor, file] : csvs) {
      const auto it = poses.find({rq, sensor});
      if (it == poses.end()) continue;
      const fs::path p = loc / (std::string(file.first) + run + "_.csv");
      WriteText(p, trajectory::FormatTrajectoryCsv(it->second, file.second));
      truth.files.push_back(p.string());
    }

    // groundtruth_positions.json, the real file's structure; each run its own location number.
    ordered_json gt;
    gt["channel"] = DescValue("wireless channel used in the 5.0 GHz range", scenario.radio.channel);
    gt["true_rx_position"] = DescValue("Position of RX_SAR robot as per the dataset map",
                                       scenario.output.true_rx_position + static_cast<int>(k));
    json tx = json::object();
    for (const LinkTruth& l : truth.links) {
      tx[l.name] = json{{"position", Xyz(l.position_m)}, {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 0}}}};
    }
    gt["true_tx_positions"] = DescValue("True groundtruth positions of TX for checking accuracy", tx);
    WriteText(loc / "groundtruth_positions.json", gt.dump(2) + "\n");
    truth.files.push_back((loc / "groundtruth_positions.json").string());

    // dataset.json: the moving robot (of the file, or of this location) and every other robot by name.
    if (several) {
      if (!cfg.contains("rx_mac_by_location")) {
        cfg["rx_mac_by_location"] = DescValue(
            "MAC of the RX_SAR robot of each <set>/<location> (wsr simulate, several requesters: one location "
            "each; not part of the published file)",
            json::object());
      }
      const std::string key = scenario.output.set_name + "/" + location;
      ordered_json& by_location = cfg["rx_mac_by_location"]["value"];
      if (by_location.contains(key))
        check_mac_text(by_location[key], "rx_mac_by_location." + key, scenario.robots[rq].mac);
      by_location[key] = csi::FormatMac(scenario.robots[rq].mac);
    } else {
      ordered_json& rx_entry = cfg["input_RX_channel_csi_fn"]["value"];
      check_mac(rx_entry, "input_RX_channel_csi_fn", scenario.robots[rq].mac);
      rx_entry["mac_id"] = csi::FormatMac(scenario.robots[rq].mac);
      rx_entry["mac_id_val"] = "00:16:EA:12:34:56";
      rx_entry["csi_fn"] = (rel / log_name(rq)).string();
    }
    for (const LinkTruth& l : truth.links) {
      ordered_json& e = cfg["input_TX_channel_csi_fn"]["value"][l.name];
      check_mac(e, "input_TX_channel_csi_fn." + l.name, l.mac);
      e["mac_id"] = csi::FormatMac(l.mac);
      e["mac_id_val"] = "00:16:EA:12:34:56";
      e["csi_fn"] = (rel / log_name(l.robot)).string();
    }
    // The published file's one set of positions fits one run; several requesters' runs each have theirs
    // (groundtruth_positions.json).
    if (!several) {
      for (const LinkTruth& l : truth.links) {
        cfg["true_tx_positions"]["value"][l.name] =
            json{{"position", Xyz(l.position_m)}, {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 0}}}};
      }
    }

    // The simulator's own truth, for tests and the accuracy table.
    ordered_json st;
    st["scenario"] = scenario.name;
    st["seed"] = scenario.seed;
    st["run"] = run;
    if (several) {
      st["requester"] = scenario.robots[rq].name;
      st["requests_sent"] = truth.stats.requests_sent[rq];
      st["records_logged"] = truth.stats.records_logged[rq];
      // The shared channel over the whole run (the same in every requester's file).
      st["token_handovers"] = truth.stats.token_handovers;
      st["idle_slots"] = truth.stats.idle_slots;
      st["air_busy_s"] = truth.stats.air_busy_s;
      st["duration_s"] = team.EndTimeS();
    }
    st["motion_start_host_s"] = team.HostTimeS(rq, truth.motion_start_sim_s);
    st["motion_end_host_s"] = team.HostTimeS(rq, truth.motion_end_sim_s);
    st["rx_start_position_m"] = Vec(truth.rx_start_m);
    st["requests"] = truth.stats.requests;
    st["requests_lost"] = truth.stats.requests_lost;
    st["replies_lost"] = truth.stats.replies_lost;
    st["snr_db"] = scenario.radio.snr_db;
    st["loss_probability"] = scenario.radio.loss_probability;
    for (const LinkTruth& l : truth.links) {
      ordered_json& j = st["links"][l.name];
      if (several) j = ordered_json{{"robot", scenario.robots[l.robot].name}, {"requester", l.requester}};
      j["mac"] = csi::FormatMac(l.mac);
      j["position_m"] = Vec(l.position_m);
      // Written when it is the case, so that a team of still neighbours' files stay as they were.
      if (several || l.moves_during_motion) j["moves_during_motion"] = l.moves_during_motion;
      j["forward_records"] = l.forward_records;
      j["reverse_records"] = l.reverse_records;
      j["azimuth_from_start_deg"] = l.azimuth_from_start_deg;
      j["polar_from_start_deg"] = l.polar_from_start_deg;
      j["azimuth_from_centroid_deg"] = l.azimuth_from_centroid_deg;
      j["polar_from_centroid_deg"] = l.polar_from_centroid_deg;
      j["range_from_start_m"] = l.range_from_start_m;
      j["range_from_end_m"] = l.range_from_end_m;
    }
    WriteText(loc / ("sim_truth_" + run + ".json"), st.dump(2) + "\n");
    truth.files.push_back((loc / ("sim_truth_" + run + ".json")).string());
    truths.push_back(std::move(truth));
  }

  cfg["channel"]["value"] = scenario.radio.channel;
  cfg["antenna_position_offset"]["mocap_offset"] = Vec(scenario.sensors.mocap.antenna_offset_m);
  cfg["antenna_position_offset"]["t265_offset"] = Vec(scenario.sensors.t265.antenna_offset_m);
  cfg["antenna_position_offset"]["odom_offset"] = Vec(scenario.sensors.odom.antenna_offset_m);
  WriteText(cfg_path, cfg.dump(4) + "\n");
  return truths;
}

}  // namespace wsr::sim
