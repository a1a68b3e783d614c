#include "wsr/sim/scenario_loader.hpp"

#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace wsr::sim {

namespace {

class Loader {
 public:
  explicit Loader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(ScenarioErrorCode code, const YAML::Node& node, const std::string& path,
                         const std::string& what) const {
    std::string where = source_;
    if (node.IsDefined() && node.Mark().line >= 0) where += ":" + std::to_string(node.Mark().line + 1);
    throw ScenarioError(code, where + ": " + path + ": " + what);
  }

  // A map whose keys must all be in 'allowed'.
  void CheckKeys(const YAML::Node& map, const std::string& path, std::initializer_list<const char*> allowed) const {
    if (!map.IsMap()) Fail(ScenarioErrorCode::kWrongType, map, path, "expected a mapping");
    const std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (!ok.count(key)) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        Fail(ScenarioErrorCode::kUnknownKey, kv.first, Join(path, key), "unknown key (allowed: " + list + ")");
      }
    }
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  template <typename T>
  void Get(const YAML::Node& map, const std::string& path, const char* key, T* out) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) return;
    *out = As<T>(n, Join(path, key));
  }

  template <typename T>
  void Require(const YAML::Node& map, const std::string& path, const char* key, T* out) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull())
      Fail(ScenarioErrorCode::kMissingKey, map, Join(path, key), "required key is missing");
    *out = As<T>(n, Join(path, key));
  }

  template <typename T>
  T As(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) Fail(ScenarioErrorCode::kWrongType, n, path, std::string("expected a ") + TypeName<T>());
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      Fail(ScenarioErrorCode::kWrongType, n, path, "'" + n.Scalar() + "' is not a " + TypeName<T>());
    }
  }

  template <typename T>
  static const char* TypeName() {
    if constexpr (std::is_same_v<T, bool>)
      return "boolean (true/false)";
    else if constexpr (std::is_integral_v<T>)
      return "whole number";
    else if constexpr (std::is_floating_point_v<T>)
      return "number";
    else
      return "string";
  }

  template <int N>
  void GetVector(const YAML::Node& map, const std::string& path, const char* key, Eigen::Matrix<double, N, 1>* out,
                 bool required = false) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) {
      if (required) Fail(ScenarioErrorCode::kMissingKey, map, Join(path, key), "required key is missing");
      return;
    }
    if (!n.IsSequence() || n.size() != N) {
      Fail(ScenarioErrorCode::kWrongType, n, Join(path, key), "expected a list of " + std::to_string(N) + " numbers");
    }
    for (int i = 0; i < N; ++i) (*out)[i] = As<double>(n[i], Join(path, key) + "[" + std::to_string(i) + "]");
  }

  void LoadRadio(const YAML::Node& n, RadioSpec* r) const {
    const std::string p = "radio";
    CheckKeys(
        n, p,
        {"channel", "tx_power_dbm", "snr_db", "request_period_ms", "request_jitter_ms", "airtime_us", "turnaround_us",
         "turnaround_jitter_us", "loss_probability", "phase_slope_std_ns", "receive_chains", "signal_chains",
         "iq_rms_target", "rssi_target_db", "noise_chain_rssi_db", "log_overheard", "torn_tail", "first_packet_id"});
    Get(n, p, "channel", &r->channel);
    Get(n, p, "tx_power_dbm", &r->tx_power_dbm);
    Get(n, p, "snr_db", &r->snr_db);
    Get(n, p, "request_period_ms", &r->request_period_ms);
    Get(n, p, "request_jitter_ms", &r->request_jitter_ms);
    Get(n, p, "airtime_us", &r->airtime_us);
    Get(n, p, "turnaround_us", &r->turnaround_us);
    Get(n, p, "turnaround_jitter_us", &r->turnaround_jitter_us);
    Get(n, p, "loss_probability", &r->loss_probability);
    Get(n, p, "phase_slope_std_ns", &r->phase_slope_std_ns);
    Get(n, p, "receive_chains", &r->receive_chains);
    Get(n, p, "signal_chains", &r->signal_chains);
    Get(n, p, "iq_rms_target", &r->iq_rms_target);
    Get(n, p, "rssi_target_db", &r->rssi_target_db);
    Get(n, p, "noise_chain_rssi_db", &r->noise_chain_rssi_db);
    Get(n, p, "log_overheard", &r->log_overheard);
    Get(n, p, "torn_tail", &r->torn_tail);
    Get(n, p, "first_packet_id", &r->first_packet_id);
  }

  void LoadRoom(const YAML::Node& n, RoomSpec* r) const {
    const std::string p = "room";
    CheckKeys(
        n, p,
        {"enabled", "x_min_m", "x_max_m", "y_min_m", "y_max_m", "floor_z_m", "ceiling_z_m", "floor_and_ceiling_reflect",
         "wall_reflection_coefficient", "floor_reflection_coefficient", "reflection_order"});
    Get(n, p, "enabled", &r->enabled);
    Get(n, p, "x_min_m", &r->x_min_m);
    Get(n, p, "x_max_m", &r->x_max_m);
    Get(n, p, "y_min_m", &r->y_min_m);
    Get(n, p, "y_max_m", &r->y_max_m);
    Get(n, p, "floor_z_m", &r->floor_z_m);
    Get(n, p, "ceiling_z_m", &r->ceiling_z_m);
    Get(n, p, "floor_and_ceiling_reflect", &r->floor_and_ceiling_reflect);
    Get(n, p, "wall_reflection_coefficient", &r->wall_reflection_coefficient);
    Get(n, p, "floor_reflection_coefficient", &r->floor_reflection_coefficient);
    Get(n, p, "reflection_order", &r->reflection_order);
  }

  void LoadWalls(const YAML::Node& n, std::vector<Wall>* walls) const {
    if (!n.IsSequence()) Fail(ScenarioErrorCode::kWrongType, n, "walls", "expected a list of walls");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string p = "walls[" + std::to_string(i) + "]";
      CheckKeys(n[i], p, {"from_m", "to_m", "attenuation_db"});
      Wall w;
      GetVector<2>(n[i], p, "from_m", &w.from_m, true);
      GetVector<2>(n[i], p, "to_m", &w.to_m, true);
      Get(n[i], p, "attenuation_db", &w.attenuation_db);
      walls->push_back(w);
    }
  }

  void LoadSegment(const YAML::Node& n, const std::string& p, MotionSegment* s) const {
    if (!n.IsMap()) Fail(ScenarioErrorCode::kWrongType, n, p, "expected a mapping with 'type'");
    std::string type;
    Require(n, p, "type", &type);
    if (type == "wait") {
      CheckKeys(n, p, {"type", "duration_s"});
      s->kind = MotionSegment::Kind::kWait;
      Require(n, p, "duration_s", &s->duration_s);
    } else if (type == "line") {
      CheckKeys(n, p, {"type", "length_m", "climb_m"});
      s->kind = MotionSegment::Kind::kLine;
      Require(n, p, "length_m", &s->length_m);
      Get(n, p, "climb_m", &s->climb_m);
    } else if (type == "arc") {
      CheckKeys(n, p, {"type", "radius_m", "sweep_deg", "climb_m"});
      s->kind = MotionSegment::Kind::kArc;
      Require(n, p, "radius_m", &s->radius_m);
      Require(n, p, "sweep_deg", &s->sweep_deg);
      Get(n, p, "climb_m", &s->climb_m);
    } else if (type == "helix") {
      CheckKeys(n, p, {"type", "radius_m", "turns", "climb_m"});
      s->kind = MotionSegment::Kind::kArc;
      double turns = 0.0;
      Require(n, p, "radius_m", &s->radius_m);
      Require(n, p, "turns", &turns);
      Require(n, p, "climb_m", &s->climb_m);
      s->sweep_deg = 360.0 * turns;
    } else {
      Fail(ScenarioErrorCode::kUnknownSegmentType, n["type"], p + ".type",
           "'" + type + "' is not one of wait, line, arc, helix");
    }
  }

  void LoadRobot(const YAML::Node& n, const std::string& p, RobotSpec* r) const {
    CheckKeys(n, p, {"name", "role", "mac", "clock_offset_s", "clock_drift_ppm", "trajectory"});
    Require(n, p, "name", &r->name);
    std::string role;
    Require(n, p, "role", &role);
    if (role == "requester")
      r->role = Role::kRequester;
    else if (role == "neighbour" || role == "neighbor")
      r->role = Role::kNeighbour;
    else
      Fail(ScenarioErrorCode::kUnknownRole, n["role"], p + ".role", "'" + role + "' is not 'requester' or 'neighbour'");
    std::string mac;
    Require(n, p, "mac", &mac);
    const auto parsed = ParseMac(mac);
    if (!parsed)
      Fail(ScenarioErrorCode::kBadMac, n["mac"], p + ".mac", "'" + mac + "' is not six hex bytes (00:21:6A:53:89:D2)");
    r->mac = *parsed;
    Get(n, p, "clock_offset_s", &r->clock_offset_s);
    Get(n, p, "clock_drift_ppm", &r->clock_drift_ppm);
    const YAML::Node t = n["trajectory"];
    if (!t.IsDefined()) Fail(ScenarioErrorCode::kMissingKey, n, p + ".trajectory", "required key is missing");
    const std::string tp = p + ".trajectory";
    CheckKeys(t, tp, {"start_m", "start_heading_deg", "speed_mps", "segments"});
    GetVector<3>(t, tp, "start_m", &r->trajectory.start_m, true);
    Get(t, tp, "start_heading_deg", &r->trajectory.start_heading_deg);
    Get(t, tp, "speed_mps", &r->trajectory.speed_mps);
    const YAML::Node segs = t["segments"];
    if (segs.IsDefined() && !segs.IsNull()) {
      if (!segs.IsSequence()) Fail(ScenarioErrorCode::kWrongType, segs, tp + ".segments", "expected a list");
      for (std::size_t i = 0; i < segs.size(); ++i) {
        MotionSegment s;
        LoadSegment(segs[i], tp + ".segments[" + std::to_string(i) + "]", &s);
        r->trajectory.segments.push_back(s);
      }
    }
  }

  void LoadSensor(const YAML::Node& n, const std::string& p, PoseSensorSpec* s) const {
    CheckKeys(
        n, p,
        {"enabled", "rate_hz", "period_jitter_ratio", "noise_std_m", "drift_std_m_per_sqrt_m",
         "yaw_drift_std_deg_per_sqrt_m", "scale_error_ratio", "antenna_offset_m", "frame_origin_m", "start_delay_s"});
    Get(n, p, "enabled", &s->enabled);
    Get(n, p, "rate_hz", &s->rate_hz);
    Get(n, p, "period_jitter_ratio", &s->period_jitter_ratio);
    Get(n, p, "noise_std_m", &s->noise_std_m);
    Get(n, p, "drift_std_m_per_sqrt_m", &s->drift_std_m_per_sqrt_m);
    Get(n, p, "yaw_drift_std_deg_per_sqrt_m", &s->yaw_drift_std_deg_per_sqrt_m);
    Get(n, p, "scale_error_ratio", &s->scale_error_ratio);
    GetVector<3>(n, p, "antenna_offset_m", &s->antenna_offset_m);
    GetVector<3>(n, p, "frame_origin_m", &s->frame_origin_m);
    Get(n, p, "start_delay_s", &s->start_delay_s);
  }

  Scenario Load(const YAML::Node& root) const {
    // Unset keys keep the defaults of the built-in demo team (sensor rates, offsets, room, radio).
    Scenario s = DefaultScenario();
    s.robots.clear();
    s.walls.clear();
    if (!root.IsMap()) Fail(ScenarioErrorCode::kWrongType, root, "(top level)", "expected a mapping");
    CheckKeys(root, "",
              {"name", "seed", "start_epoch_s", "duration_s", "tail_s", "radio", "room", "walls", "robots", "sensors",
               "output"});
    Get(root, "", "name", &s.name);
    Get(root, "", "seed", &s.seed);
    Get(root, "", "start_epoch_s", &s.start_epoch_s);
    Get(root, "", "duration_s", &s.duration_s);
    Get(root, "", "tail_s", &s.tail_s);
    if (root["radio"].IsDefined()) LoadRadio(root["radio"], &s.radio);
    if (root["room"].IsDefined()) LoadRoom(root["room"], &s.room);
    if (root["walls"].IsDefined() && !root["walls"].IsNull()) LoadWalls(root["walls"], &s.walls);
    const YAML::Node robots = root["robots"];
    if (!robots.IsDefined()) Fail(ScenarioErrorCode::kMissingKey, root, "robots", "required key is missing");
    if (!robots.IsSequence()) Fail(ScenarioErrorCode::kWrongType, robots, "robots", "expected a list of robots");
    for (std::size_t i = 0; i < robots.size(); ++i) {
      RobotSpec r;
      LoadRobot(robots[i], "robots[" + std::to_string(i) + "]", &r);
      s.robots.push_back(r);
    }
    const YAML::Node sensors = root["sensors"];
    if (sensors.IsDefined() && !sensors.IsNull()) {
      CheckKeys(sensors, "sensors", {"mocap", "t265", "odom"});
      if (sensors["mocap"].IsDefined()) LoadSensor(sensors["mocap"], "sensors.mocap", &s.sensors.mocap);
      if (sensors["t265"].IsDefined()) LoadSensor(sensors["t265"], "sensors.t265", &s.sensors.t265);
      if (sensors["odom"].IsDefined()) LoadSensor(sensors["odom"], "sensors.odom", &s.sensors.odom);
    }
    const YAML::Node out = root["output"];
    if (out.IsDefined() && !out.IsNull()) {
      CheckKeys(out, "output", {"set", "location", "run", "true_rx_position"});
      Get(out, "output", "set", &s.output.set_name);
      Get(out, "output", "location", &s.output.location_name);
      Get(out, "output", "run", &s.output.run_name);
      Get(out, "output", "true_rx_position", &s.output.true_rx_position);
    }
    try {
      ValidateScenario(s);
    } catch (const ScenarioError& e) {
      throw ScenarioError(e.code(), source_ + ": " + e.detail());
    }
    return s;
  }

 private:
  std::string source_;
};

}  // namespace

Scenario ParseScenarioYaml(const std::string& text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(ScenarioErrorCode::kYamlSyntax,
                        source_name + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  return Loader(source_name).Load(root);
}

Scenario LoadScenarioFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(ScenarioErrorCode::kFileNotFound, path + ": cannot open scenario file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseScenarioYaml(ss.str(), path);
}

}  // namespace wsr::sim
