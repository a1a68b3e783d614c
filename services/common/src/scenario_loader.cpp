#include "wsr/config/scenario_loader.hpp"

#include <cctype>
#include <climits>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "wsr/core/constants.hpp"

namespace wsr::config {

namespace {

using sim::ScenarioErrorCode;

// The ranges are ValidateScenario's (it names the field); the reader only insists on finite numbers.
constexpr double kLowest = std::numeric_limits<double>::lowest();
constexpr double kHighest = std::numeric_limits<double>::max();

ConfigErrorKind KindOf(ScenarioErrorCode code) {
  switch (code) {
    case ScenarioErrorCode::kFileNotFound:
      return ConfigErrorKind::kFileNotFound;
    case ScenarioErrorCode::kYamlSyntax:
      return ConfigErrorKind::kYamlSyntax;
    case ScenarioErrorCode::kUnknownKey:
      return ConfigErrorKind::kUnknownKey;
    case ScenarioErrorCode::kMissingKey:
      return ConfigErrorKind::kMissingKey;
    case ScenarioErrorCode::kWrongType:
      return ConfigErrorKind::kWrongType;
    case ScenarioErrorCode::kOutOfRange:
      return ConfigErrorKind::kOutOfRange;
    case ScenarioErrorCode::kNotFinite:
      return ConfigErrorKind::kNotFinite;
    default:
      return ConfigErrorKind::kInvalidValue;
  }
}

ScenarioErrorCode CodeOf(ConfigErrorKind kind) {
  switch (kind) {
    case ConfigErrorKind::kFileNotFound:
      return ScenarioErrorCode::kFileNotFound;
    case ConfigErrorKind::kYamlSyntax:
      return ScenarioErrorCode::kYamlSyntax;
    case ConfigErrorKind::kUnknownKey:
      return ScenarioErrorCode::kUnknownKey;
    case ConfigErrorKind::kMissingKey:
      return ScenarioErrorCode::kMissingKey;
    case ConfigErrorKind::kWrongType:
      return ScenarioErrorCode::kWrongType;
    case ConfigErrorKind::kNotFinite:
      return ScenarioErrorCode::kNotFinite;
    case ConfigErrorKind::kOutOfRange:
    case ConfigErrorKind::kInvalidValue:
      return ScenarioErrorCode::kOutOfRange;
  }
  return ScenarioErrorCode::kOutOfRange;
}

[[noreturn]] void Fail(ScenarioErrorCode code, const Node& n, const std::string& key, const std::string& what) {
  throw ScenarioConfigError(code, n.Where(key) + ": " + what);
}

// Optional keys: absent keeps the default already in 'out'.
void Get(const Node& n, const char* key, double* out) { *out = n.Double(key, *out, kLowest, kHighest); }
void Get(const Node& n, const char* key, int* out) { *out = n.Int(key, *out, INT_MIN, INT_MAX); }
void Get(const Node& n, const char* key, bool* out) { *out = n.Bool(key, *out); }
void Get(const Node& n, const char* key, std::string* out) { *out = n.String(key, *out); }
void Get(const Node& n, const char* key, uint32_t* out) {
  *out = static_cast<uint32_t>(n.Int64(key, *out, 0, UINT32_MAX));
}
void Get(const Node& n, const char* key, uint64_t* out) {
  *out = static_cast<uint64_t>(n.Int64(key, static_cast<int64_t>(*out), 0, INT64_MAX));
}

void LoadRadio(const Node& n, sim::RadioSpec* r) {
  r->channel = n.Int("channel", r->channel, kMinChannel, kMaxChannel);
  Get(n, "tx_power_dbm", &r->tx_power_dbm);
  Get(n, "snr_db", &r->snr_db);
  Get(n, "request_period_ms", &r->request_period_ms);
  Get(n, "request_jitter_ms", &r->request_jitter_ms);
  Get(n, "airtime_us", &r->airtime_us);
  Get(n, "turnaround_us", &r->turnaround_us);
  Get(n, "turnaround_jitter_us", &r->turnaround_jitter_us);
  Get(n, "loss_probability", &r->loss_probability);
  Get(n, "phase_slope_std_ns", &r->phase_slope_std_ns);
  Get(n, "receive_chains", &r->receive_chains);
  Get(n, "signal_chains", &r->signal_chains);
  Get(n, "iq_rms_target", &r->iq_rms_target);
  Get(n, "rssi_target_db", &r->rssi_target_db);
  Get(n, "noise_chain_rssi_db", &r->noise_chain_rssi_db);
  Get(n, "log_overheard", &r->log_overheard);
  Get(n, "torn_tail", &r->torn_tail);
  Get(n, "first_packet_id", &r->first_packet_id);
  Get(n, "token_turn_s", &r->token_turn_s);
  Get(n, "token_handover_ms", &r->token_handover_ms);
  Get(n, "motion_margin_s", &r->motion_margin_s);
  n.Close();
}

void LoadRoom(const Node& n, sim::RoomSpec* r) {
  Get(n, "enabled", &r->enabled);
  Get(n, "x_min_m", &r->x_min_m);
  Get(n, "x_max_m", &r->x_max_m);
  Get(n, "y_min_m", &r->y_min_m);
  Get(n, "y_max_m", &r->y_max_m);
  Get(n, "floor_z_m", &r->floor_z_m);
  Get(n, "ceiling_z_m", &r->ceiling_z_m);
  Get(n, "floor_and_ceiling_reflect", &r->floor_and_ceiling_reflect);
  Get(n, "wall_reflection_coefficient", &r->wall_reflection_coefficient);
  Get(n, "floor_reflection_coefficient", &r->floor_reflection_coefficient);
  Get(n, "reflection_order", &r->reflection_order);
  n.Close();
}

sim::Wall LoadWall(const Node& n) {
  sim::Wall w;
  w.from_m = n.Vector2("from_m");
  w.to_m = n.Vector2("to_m");
  Get(n, "attenuation_db", &w.attenuation_db);
  n.Close();
  return w;
}

// The keys a segment takes depend on its type: the others are unknown keys at Close().
sim::MotionSegment LoadSegment(const Node& n) {
  sim::MotionSegment s;
  const std::string type = AsciiLower(n.String("type"));
  if (type == "wait") {
    s.kind = sim::MotionSegment::Kind::kWait;
    s.duration_s = n.Double("duration_s", kLowest, kHighest);
  } else if (type == "line") {
    s.kind = sim::MotionSegment::Kind::kLine;
    s.length_m = n.Double("length_m", kLowest, kHighest);
    Get(n, "climb_m", &s.climb_m);
  } else if (type == "arc") {
    s.kind = sim::MotionSegment::Kind::kArc;
    s.radius_m = n.Double("radius_m", kLowest, kHighest);
    s.sweep_deg = n.Double("sweep_deg", kLowest, kHighest);
    Get(n, "climb_m", &s.climb_m);
  } else if (type == "helix") {
    s.kind = sim::MotionSegment::Kind::kArc;
    s.radius_m = n.Double("radius_m", kLowest, kHighest);
    s.sweep_deg = 360.0 * n.Double("turns", kLowest, kHighest);
    s.climb_m = n.Double("climb_m", kLowest, kHighest);
  } else {
    Fail(ScenarioErrorCode::kUnknownSegmentType, n, "type",
         "'" + n.String("type") + "' is not one of: wait, line, arc, helix");
  }
  n.Close();
  return s;
}

sim::RobotSpec LoadRobot(const Node& n) {
  sim::RobotSpec r;
  r.name = n.String("name");
  const std::string role = AsciiLower(n.String("role"));
  if (role == "requester") {
    r.role = sim::Role::kRequester;
  } else if (role == "neighbour" || role == "neighbor") {
    r.role = sim::Role::kNeighbour;
  } else {
    Fail(ScenarioErrorCode::kUnknownRole, n, "role", "'" + n.String("role") + "' is not one of: requester, neighbour");
  }
  const std::string mac = n.String("mac");
  const auto parsed = csi::ParseMac(mac);
  if (!parsed) Fail(ScenarioErrorCode::kBadMac, n, "mac", "'" + mac + "' is not six hex bytes (00:21:6A:53:89:D2)");
  r.mac = *parsed;
  Get(n, "clock_offset_s", &r.clock_offset_s);
  Get(n, "clock_drift_ppm", &r.clock_drift_ppm);
  r.request_when = n.Enum<sim::RequestWhen>(
      "request_when", {{"always", sim::RequestWhen::kAlways}, {"moving", sim::RequestWhen::kMoving}},
      sim::RequestWhen::kAlways);
  const Node t = n.Child("trajectory");
  r.trajectory.start_m = t.Vector3("start_m");
  Get(t, "start_heading_deg", &r.trajectory.start_heading_deg);
  Get(t, "speed_mps", &r.trajectory.speed_mps);
  for (const Node& seg : t.List("segments")) r.trajectory.segments.push_back(LoadSegment(seg));
  n.Close();
  return r;
}

void LoadSensor(const Node& n, sim::PoseSensorSpec* s) {
  Get(n, "enabled", &s->enabled);
  Get(n, "rate_hz", &s->rate_hz);
  Get(n, "period_jitter_ratio", &s->period_jitter_ratio);
  Get(n, "noise_std_m", &s->noise_std_m);
  Get(n, "drift_std_m_per_sqrt_m", &s->drift_std_m_per_sqrt_m);
  Get(n, "yaw_drift_std_deg_per_sqrt_m", &s->yaw_drift_std_deg_per_sqrt_m);
  Get(n, "scale_error_ratio", &s->scale_error_ratio);
  s->antenna_offset_m = n.Vector3("antenna_offset_m", s->antenna_offset_m);
  s->frame_origin_m = n.Vector3("frame_origin_m", s->frame_origin_m);
  Get(n, "start_delay_s", &s->start_delay_s);
  n.Close();
}

// "file:line:col: field" of a field that ValidateScenario names ("robots[1].mac", "room", ...).
std::string Locate(const Node& root, const std::string& field) {
  Node at = root;
  std::string rest = field;
  for (;;) {
    const auto dot = rest.find('.');
    std::string part = rest.substr(0, dot);
    const auto bracket = part.find('[');
    const bool last = dot == std::string::npos;
    if (bracket != std::string::npos) {
      const std::string key = part.substr(0, bracket);
      const std::size_t index = std::stoul(part.substr(bracket + 1));
      const std::vector<Node> list = at.List(key);
      if (index >= list.size()) return at.Where(key);
      at = list[index];
      if (last) return at.Where();
    } else {
      if (last || !at.Has(part)) return at.Where(part);
      at = at.Child(part);
    }
    rest = rest.substr(dot + 1);
  }
}

sim::Scenario Load(const Node& root) {
  // Unset keys keep the defaults of the built-in demo team (sensor rates, offsets, room, radio).
  sim::Scenario s = sim::DefaultScenario();
  s.robots.clear();
  s.walls.clear();
  Get(root, "name", &s.name);
  Get(root, "seed", &s.seed);
  Get(root, "start_epoch_s", &s.start_epoch_s);
  Get(root, "duration_s", &s.duration_s);
  Get(root, "tail_s", &s.tail_s);
  if (const auto radio = root.OptionalChild("radio")) LoadRadio(*radio, &s.radio);
  if (const auto room = root.OptionalChild("room")) LoadRoom(*room, &s.room);
  for (const Node& w : root.List("walls")) s.walls.push_back(LoadWall(w));
  if (!root.Has("robots")) root.Fail("robots", "required key is missing", ConfigErrorKind::kMissingKey);
  for (const Node& r : root.List("robots")) s.robots.push_back(LoadRobot(r));
  if (const auto sensors = root.OptionalChild("sensors")) {
    if (const auto n = sensors->OptionalChild("mocap")) LoadSensor(*n, &s.sensors.mocap);
    if (const auto n = sensors->OptionalChild("t265")) LoadSensor(*n, &s.sensors.t265);
    if (const auto n = sensors->OptionalChild("odom")) LoadSensor(*n, &s.sensors.odom);
  }
  if (const auto out = root.OptionalChild("output")) {
    Get(*out, "set", &s.output.set_name);
    Get(*out, "location", &s.output.location_name);
    Get(*out, "run", &s.output.run_name);
    Get(*out, "true_rx_position", &s.output.true_rx_position);
  }
  root.Close();
  try {
    sim::ValidateScenario(s);
  } catch (const sim::ScenarioError& e) {
    // "field: what": put the field's place in the file in front.
    const std::string& detail = e.detail();
    const auto colon = detail.find(": ");
    if (colon == std::string::npos) throw ScenarioConfigError(e.code(), root.file() + ": " + detail);
    throw ScenarioConfigError(e.code(), Locate(root, detail.substr(0, colon)) + detail.substr(colon));
  }
  return s;
}

sim::Scenario Guarded(const std::function<Node()>& open) {
  try {
    return Load(open());
  } catch (const ScenarioConfigError&) {
    throw;
  } catch (const ConfigError& e) {
    throw ScenarioConfigError(CodeOf(e.kind()), e.what());
  }
}

}  // namespace

ScenarioConfigError::ScenarioConfigError(sim::ScenarioErrorCode code, const std::string& message)
    : ConfigError(KindOf(code), message + " (" + sim::ToString(code) + ")"), code_(code) {}

sim::Scenario LoadScenarioFile(const std::string& path) {
  return Guarded([&] { return Node::LoadFile(path); });
}

sim::Scenario ParseScenarioYaml(const std::string& text, const std::string& source_name) {
  return Guarded([&] { return Node::Parse(text, source_name); });
}

}  // namespace wsr::config
