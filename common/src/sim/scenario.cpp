#include "wsr/sim/scenario.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "wsr/sim/motion.hpp"

namespace wsr::sim {

const char* ToString(ScenarioErrorCode code) {
  switch (code) {
    case ScenarioErrorCode::kFileNotFound:
      return "file_not_found";
    case ScenarioErrorCode::kYamlSyntax:
      return "yaml_syntax";
    case ScenarioErrorCode::kUnknownKey:
      return "unknown_key";
    case ScenarioErrorCode::kMissingKey:
      return "missing_key";
    case ScenarioErrorCode::kWrongType:
      return "wrong_type";
    case ScenarioErrorCode::kOutOfRange:
      return "out_of_range";
    case ScenarioErrorCode::kBadMac:
      return "bad_mac";
    case ScenarioErrorCode::kDuplicateMac:
      return "duplicate_mac";
    case ScenarioErrorCode::kDuplicateName:
      return "duplicate_name";
    case ScenarioErrorCode::kBadNeighbourName:
      return "bad_neighbour_name";
    case ScenarioErrorCode::kUnknownRole:
      return "unknown_role";
    case ScenarioErrorCode::kNoRequester:
      return "no_requester";
    case ScenarioErrorCode::kMultipleRequesters:
      return "multiple_requesters";
    case ScenarioErrorCode::kNoNeighbours:
      return "no_neighbours";
    case ScenarioErrorCode::kUnknownSegmentType:
      return "unknown_segment_type";
    case ScenarioErrorCode::kBadRoom:
      return "bad_room";
    case ScenarioErrorCode::kDegenerateWall:
      return "degenerate_wall";
    case ScenarioErrorCode::kRobotOutsideRoom:
      return "robot_outside_room";
    case ScenarioErrorCode::kBadChains:
      return "bad_chains";
    case ScenarioErrorCode::kNotFinite:
      return "not_finite";
  }
  return "unknown";
}

std::vector<std::size_t> Scenario::RequesterIndices() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].role == Role::kRequester) out.push_back(i);
  }
  if (out.empty()) throw ScenarioError(ScenarioErrorCode::kNoRequester, "robots: no robot has role 'requester'");
  return out;
}

std::size_t Scenario::RequesterIndex() const {
  const std::vector<std::size_t> all = RequesterIndices();
  if (all.size() > 1) {
    throw ScenarioError(ScenarioErrorCode::kMultipleRequesters,
                        "robots: '" + robots[all[0]].name + "' and '" + robots[all[1]].name +
                            "' are both requesters; this needs exactly one (the dataset layout has one SAR "
                            "robot per run)");
  }
  return all.front();
}

std::vector<std::size_t> Scenario::NeighbourIndices() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].role == Role::kNeighbour) out.push_back(i);
  }
  return out;
}

double Scenario::EffectiveDurationS() const {
  if (duration_s > 0.0) return duration_s;
  double end = 0.0;
  for (const RobotSpec& r : robots) end = std::max(end, MotionPath(r.trajectory).EndTimeS());
  return end + tail_s;
}

Scenario DefaultScenario() {
  Scenario s;
  s.name = "default";
  s.output.set_name = "LOS_Set_Sim";
  s.output.location_name = "sim_default_L1";
  s.radio.loss_probability = 0.02;
  auto robot = [](const std::string& name, Role role, const char* mac, double clock_offset_s, Eigen::Vector3d start_m) {
    RobotSpec r;
    r.name = name;
    r.role = role;
    r.mac = *csi::ParseMac(mac);
    r.clock_offset_s = clock_offset_s;
    r.trajectory.start_m = start_m;
    return r;
  };
  RobotSpec rx = robot("rx", Role::kRequester, "00:21:6A:53:89:D2", 0.0, {0.05, -0.48, 0.20});
  rx.trajectory.speed_mps = 0.13;
  MotionSegment wait;
  wait.kind = MotionSegment::Kind::kWait;
  wait.duration_s = 1.5;
  MotionSegment arc;
  arc.kind = MotionSegment::Kind::kArc;
  arc.radius_m = 0.32;
  arc.sweep_deg = 180.0;  // 1.005 m of arc
  MotionSegment settle = wait;
  settle.duration_s = 0.5;
  rx.trajectory.segments = {wait, arc, settle};
  s.robots.push_back(rx);
  s.robots.push_back(robot("tx2", Role::kNeighbour, "00:21:6A:3F:17:5A", -38.4, {-2.42, 2.65, 0.72}));
  s.robots.push_back(robot("tx3", Role::kNeighbour, "00:21:6A:30:D2:3C", -56.3, {2.53, -2.65, 0.85}));
  s.robots.push_back(robot("tx4", Role::kNeighbour, "00:21:6A:B2:6E:FA", -0.0004, {-3.73, -1.49, 0.35}));
  s.room.x_min_m = -5.0;
  s.room.x_max_m = 5.0;
  s.room.y_min_m = -4.5;
  s.room.y_max_m = 4.5;
  s.sensors.mocap = PoseSensorSpec{};
  s.sensors.mocap.rate_hz = 44.0;
  s.sensors.mocap.noise_std_m = 0.0003;
  s.sensors.t265 = PoseSensorSpec{};
  s.sensors.t265.rate_hz = 100.0;
  s.sensors.t265.noise_std_m = 0.001;
  s.sensors.t265.drift_std_m_per_sqrt_m = 0.005;
  s.sensors.t265.yaw_drift_std_deg_per_sqrt_m = 0.5;
  s.sensors.t265.antenna_offset_m = {0.0, 0.0, 0.06};
  s.sensors.odom = PoseSensorSpec{};
  s.sensors.odom.rate_hz = 13.0;
  s.sensors.odom.noise_std_m = 0.0005;
  s.sensors.odom.drift_std_m_per_sqrt_m = 0.01;
  s.sensors.odom.yaw_drift_std_deg_per_sqrt_m = 1.0;
  s.sensors.odom.scale_error_ratio = 0.02;
  s.sensors.odom.antenna_offset_m = {-0.15, -0.07, 0.06};
  s.sensors.odom.frame_origin_m = {-0.9, -6.6, 0.0};
  return s;
}

namespace {

[[noreturn]] void Fail(ScenarioErrorCode code, const std::string& field, const std::string& what) {
  throw ScenarioError(code, field + ": " + what);
}

template <typename T>
void Range(const std::string& field, T value, T lo, T hi) {
  if (!(value >= lo && value <= hi)) {
    std::ostringstream os;
    os << value << " is outside [" << lo << ", " << hi << "]";
    Fail(ScenarioErrorCode::kOutOfRange, field, os.str());
  }
}

void CheckSensor(const std::string& f, const PoseSensorSpec& s) {
  if (!s.enabled) return;
  Range(f + ".rate_hz", s.rate_hz, 0.1, 2000.0);
  Range(f + ".period_jitter_ratio", s.period_jitter_ratio, 0.0, 0.5);
  Range(f + ".noise_std_m", s.noise_std_m, 0.0, 1.0);
  Range(f + ".drift_std_m_per_sqrt_m", s.drift_std_m_per_sqrt_m, 0.0, 1.0);
  Range(f + ".yaw_drift_std_deg_per_sqrt_m", s.yaw_drift_std_deg_per_sqrt_m, 0.0, 90.0);
  Range(f + ".scale_error_ratio", s.scale_error_ratio, -0.5, 0.5);
  Range(f + ".start_delay_s", s.start_delay_s, 0.0, 3600.0);
}

bool NameOk(const std::string& n) { return !n.empty() && n.find('/') == std::string::npos && n != "." && n != ".."; }

}  // namespace

void ValidateScenario(const Scenario& s) {
  Range("start_epoch_s", s.start_epoch_s, 1.0, 4294960000.0);  // tv_sec is a u32
  Range("duration_s", s.duration_s, 0.0, 36000.0);
  Range("tail_s", s.tail_s, 0.0, 3600.0);

  const RadioSpec& r = s.radio;
  Range("radio.channel", r.channel, 1, 196);
  Range("radio.tx_power_dbm", r.tx_power_dbm, -30.0, 30.0);
  Range("radio.snr_db", r.snr_db, -20.0, 80.0);
  Range("radio.request_period_ms", r.request_period_ms, 0.2, 1000.0);
  Range("radio.request_jitter_ms", r.request_jitter_ms, 0.0, 0.45 * r.request_period_ms);
  Range("radio.airtime_us", r.airtime_us, 0.0, 10000.0);
  Range("radio.turnaround_us", r.turnaround_us, 0.0, 100000.0);
  Range("radio.turnaround_jitter_us", r.turnaround_jitter_us, 0.0, r.turnaround_us);
  Range("radio.loss_probability", r.loss_probability, 0.0, 0.99);
  Range("radio.phase_slope_std_ns", r.phase_slope_std_ns, 0.0, 200.0);
  Range("radio.receive_chains", r.receive_chains, 1, 3);
  Range("radio.signal_chains", r.signal_chains, 1, 3);
  if (r.signal_chains > r.receive_chains) {
    Fail(ScenarioErrorCode::kBadChains, "radio.signal_chains",
         std::to_string(r.signal_chains) + " chains with signal but only " + std::to_string(r.receive_chains) +
             " receive chains");
  }
  Range("radio.iq_rms_target", r.iq_rms_target, 1.0, 90.0);
  Range("radio.rssi_target_db", r.rssi_target_db, 1, 100);
  Range("radio.noise_chain_rssi_db", r.noise_chain_rssi_db, 1, 60);
  Range<uint32_t>("radio.first_packet_id", r.first_packet_id, 2u, 0x7fffffffu);

  const RoomSpec& room = s.room;
  if (room.enabled) {
    if (!(room.x_min_m < room.x_max_m) || !(room.y_min_m < room.y_max_m) || !(room.floor_z_m < room.ceiling_z_m)) {
      Fail(ScenarioErrorCode::kBadRoom, "room",
           "needs x_min_m < x_max_m, y_min_m < y_max_m and floor_z_m < ceiling_z_m");
    }
    Range("room.wall_reflection_coefficient", room.wall_reflection_coefficient, 0.0, 1.0);
    Range("room.floor_reflection_coefficient", room.floor_reflection_coefficient, 0.0, 1.0);
    Range("room.reflection_order", room.reflection_order, 0, 4);
  }
  for (std::size_t i = 0; i < s.walls.size(); ++i) {
    const std::string f = "walls[" + std::to_string(i) + "]";
    if ((s.walls[i].to_m - s.walls[i].from_m).norm() < 1e-6) {
      Fail(ScenarioErrorCode::kDegenerateWall, f, "from_m and to_m are the same point");
    }
    Range(f + ".attenuation_db", s.walls[i].attenuation_db, 0.0, 100.0);
  }

  if (!NameOk(s.output.set_name)) Fail(ScenarioErrorCode::kOutOfRange, "output.set", "must be a non-empty folder name");
  if (!NameOk(s.output.location_name))
    Fail(ScenarioErrorCode::kOutOfRange, "output.location", "must be a non-empty folder name");

  std::set<std::string> names;
  std::set<csi::MacAddress> macs;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSpec& rb = s.robots[i];
    const std::string f = "robots[" + std::to_string(i) + "]";
    if (!NameOk(rb.name)) Fail(ScenarioErrorCode::kOutOfRange, f + ".name", "must be a non-empty name");
    if (!names.insert(rb.name).second)
      Fail(ScenarioErrorCode::kDuplicateName, f + ".name", "'" + rb.name + "' used twice");
    if (!macs.insert(rb.mac).second)
      Fail(ScenarioErrorCode::kDuplicateMac, f + ".mac", csi::FormatMac(rb.mac) + " used twice");
    if (rb.role == Role::kNeighbour) {
      const bool ok = rb.name.size() > 2 && rb.name.compare(0, 2, "tx") == 0 &&
                      std::all_of(rb.name.begin() + 2, rb.name.end(),
                                  [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
      if (!ok)
        Fail(ScenarioErrorCode::kBadNeighbourName, f + ".name",
             "'" + rb.name + "': neighbours are named tx<N> (tx2, tx3, ...)");
    }
    if (rb.role == Role::kNeighbour && rb.request_when != RequestWhen::kAlways) {
      Fail(ScenarioErrorCode::kOutOfRange, f + ".request_when",
           "applies to requesters only; '" + rb.name + "' is a neighbour (it answers, it never asks)");
    }
    Range(f + ".clock_offset_s", rb.clock_offset_s, -1e6, 1e6);
    Range(f + ".clock_drift_ppm", rb.clock_drift_ppm, -1000.0, 1000.0);
    const TrajectorySpec& t = rb.trajectory;
    Range(f + ".trajectory.speed_mps", t.speed_mps, 1e-3, 10.0);
    for (std::size_t k = 0; k < t.segments.size(); ++k) {
      const MotionSegment& seg = t.segments[k];
      const std::string g = f + ".trajectory.segments[" + std::to_string(k) + "]";
      switch (seg.kind) {
        case MotionSegment::Kind::kWait:
          Range(g + ".duration_s", seg.duration_s, 0.0, 36000.0);
          break;
        case MotionSegment::Kind::kLine:
          Range(g + ".length_m", seg.length_m, -1000.0, 1000.0);
          Range(g + ".climb_m", seg.climb_m, -100.0, 100.0);
          break;
        case MotionSegment::Kind::kArc:
          Range(g + ".radius_m", seg.radius_m, 1e-3, 1000.0);
          Range(g + ".sweep_deg", seg.sweep_deg, -36000.0, 36000.0);
          Range(g + ".climb_m", seg.climb_m, -100.0, 100.0);
          break;
      }
    }
    if (room.enabled) {
      const MotionPath path(t);
      const double end = path.EndTimeS();
      const int n = std::max(2, static_cast<int>(end * 50.0));
      for (int k = 0; k <= n; ++k) {
        const double ts = end * k / n;
        const Eigen::Vector3d p = path.At(ts).position_m;
        if (p.x() <= room.x_min_m || p.x() >= room.x_max_m || p.y() <= room.y_min_m || p.y() >= room.y_max_m ||
            p.z() <= room.floor_z_m || p.z() >= room.ceiling_z_m) {
          std::ostringstream os;
          os << "'" << rb.name << "' is at (" << p.x() << ", " << p.y() << ", " << p.z() << ") at t = " << ts
             << " s, outside the room";
          Fail(ScenarioErrorCode::kRobotOutsideRoom, f + ".trajectory", os.str());
        }
      }
    }
  }
  // Every requester asks every other robot (another requester answers too), so one requester needs a
  // neighbour and two requesters need nobody else.
  if (s.RequesterIndices().size() == 1 && s.NeighbourIndices().empty())
    Fail(ScenarioErrorCode::kNoNeighbours, "robots", "no robot has role 'neighbour'");
  Range("radio.token_turn_s", r.token_turn_s, 0.01, 3600.0);
  Range("radio.token_handover_ms", r.token_handover_ms, 0.0, 1000.0);
  Range("radio.motion_margin_s", r.motion_margin_s, 0.0, 60.0);

  CheckSensor("sensors.mocap", s.sensors.mocap);
  CheckSensor("sensors.t265", s.sensors.t265);
  CheckSensor("sensors.odom", s.sensors.odom);
}

}  // namespace wsr::sim
