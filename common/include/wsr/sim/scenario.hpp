#pragma once
// The typed description of a simulated team: robots and their motion, the room and walls, the radio
// and the sensors. Built by the YAML loader (services/common: wsr/config/scenario_loader.hpp) or
// directly in code; the simulator itself never parses text. Units are in the member names.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wsr/core/error.hpp"
#include "wsr/csi/csi_record.hpp"

namespace wsr::sim {

// One piece of a path, driven at the robot's speed. Headings are CCW from +x (radians internally).
struct MotionSegment {
  enum class Kind {
    kWait,  // stand still for duration_s
    kLine,  // straight ahead: length_m horizontally along the heading, climb_m vertically
    kArc,   // circle of radius_m, sweep_deg (+ = CCW / left turn), climb_m spread over it (a helix)
  };
  Kind kind = Kind::kWait;
  double duration_s = 0.0;  // kWait
  double length_m = 0.0;    // kLine
  double radius_m = 0.0;    // kArc
  double sweep_deg = 0.0;   // kArc
  double climb_m = 0.0;     // kLine, kArc
};

struct TrajectorySpec {
  Eigen::Vector3d start_m{0, 0, 0};  // antenna position at t = 0 (world = motion-capture frame)
  double start_heading_deg = 0.0;
  double speed_mps = 0.1;               // along the 3D path
  std::vector<MotionSegment> segments;  // empty = stationary
};

// A pose sensor of the moving robot, written as one of the dataset's trajectory CSVs.
struct PoseSensorSpec {
  bool enabled = true;
  double rate_hz = 44.0;
  double period_jitter_ratio = 0.05;          // each sampling interval is period·(1 ± U(jitter))
  double noise_std_m = 0.0005;                // white position noise per sample
  double drift_std_m_per_sqrt_m = 0.0;        // random-walk position error, grows with √(distance travelled)
  double yaw_drift_std_deg_per_sqrt_m = 0.0;  // random-walk heading error of the odometry frame
  double scale_error_ratio = 0.0;             // reported displacement = (1 + ratio)·true displacement
  Eigen::Vector3d antenna_offset_m{0, 0, 0};  // antenna − sensor, in the start pose's frame
  Eigen::Vector3d frame_origin_m{0, 0, 0};    // where the sensor frame puts the start pose
  double start_delay_s = 0.0;                 // the log starts this much after simulation time 0
};

struct SensorSuite {
  PoseSensorSpec mocap;  // rx_trajectory_*: t, 0, x, y, z (world frame)
  PoseSensorSpec t265;   // t265_rx_trajectory_*: own frame, translated to frame_origin_m
  PoseSensorSpec odom;   // odom_rx_trajectory_*: own frame, z = 0
};

enum class Role { kRequester, kNeighbour };

// When a requester wants the channel: the whole run, or around each of its drives (from
// RadioSpec::motion_margin_s before a drive starts to that long after it ends: drive, wait, drive again).
enum class RequestWhen { kAlways, kMoving };

struct RobotSpec {
  std::string name;  // requester: any ("rx"); neighbours: tx2, tx3, ... (file names)
  Role role = Role::kNeighbour;
  RequestWhen request_when = RequestWhen::kAlways;  // requesters only
  csi::MacAddress mac{};
  double clock_offset_s = 0.0;   // host clock − simulation clock
  double clock_drift_ppm = 0.0;  // host clock rate error
  TrajectorySpec trajectory;
};

// An obstacle: a vertical wall over the segment from→to (xy plane), full height, attenuating every
// path that crosses it. Walls do not reflect.
struct Wall {
  Eigen::Vector2d from_m{0, 0};
  Eigen::Vector2d to_m{0, 0};
  double attenuation_db = 10.0;
};

// A rectangular room whose walls (and optionally floor and ceiling) reflect: image sources up to
// reflection_order.
struct RoomSpec {
  bool enabled = true;
  double x_min_m = -5, x_max_m = 5, y_min_m = -5, y_max_m = 5;
  double floor_z_m = 0.0;
  double ceiling_z_m = 3.0;
  bool floor_and_ceiling_reflect = true;
  double wall_reflection_coefficient = 0.3;   // amplitude per reflection on the four side walls
  double floor_reflection_coefficient = 0.3;  // amplitude per reflection on floor/ceiling
  int reflection_order = 1;
};

struct RadioSpec {
  int channel = 108;
  double tx_power_dbm = 5.0;
  double snr_db = 20.0;                // per record: mean signal power per subcarrier / noise power
  double request_period_ms = 2.7;      // one request every period, neighbours round-robin
  double request_jitter_ms = 0.05;     // uniform ± jitter on each request time
  double airtime_us = 70.0;            // request start → CSI at the receiver
  double turnaround_us = 100.0;        // responder delay, mean
  double turnaround_jitter_us = 50.0;  // responder delay, ± uniform
  double loss_probability = 0.0;       // each frame (request, reply) lost independently
  double phase_slope_std_ns = 25.0;    // per-packet detection delay → linear phase over subcarriers
  int receive_chains = 3;              // Nrx in the records (the dataset: 3)
  int signal_chains = 1;               // chains that carry signal; the rest are noise (dataset: 1)
  double iq_rms_target = 40.0;         // AGC: RMS I/Q amplitude of the signal chains (int8 units)
  int rssi_target_db = 39;             // AGC keeps rssi_a near this value
  int noise_chain_rssi_db = 11;        // rssi_b/rssi_c of chains without signal
  bool log_overheard = false;          // neighbours also log requests for others (HEAD driver)
  bool torn_tail = true;               // every .dat ends in a torn record at a 4 KiB boundary
  uint32_t first_packet_id = 2;
  // Several requesters share the channel as csi-capture's requester token has them do: one holder at a
  // time, which sends every request slot; it passes the token after holding it token_turn_s while
  // another requester wants the channel, or when it no longer wants it.
  double token_turn_s = 2.0;       // longest hold while another requester waits
  double token_handover_ms = 2.0;  // air left idle when the token passes (the old holder's last reply clears)
  double motion_margin_s = 0.5;    // request_when moving: ask this long before a drive and after it
};

struct OutputSpec {
  std::string set_name = "LOS_Set_Sim";  // Dataset/2D-Displacement_raw_data/<set_name>/
  std::string location_name = "sim_L1";  // .../<location_name>/
  std::string run_name;                  // YYYY-MM-DD_HHMMSS; empty = from start_epoch_s (UTC)
  int true_rx_position = 1;              // groundtruth_positions.json: true_rx_position
};

struct Scenario {
  std::string name = "default";
  uint64_t seed = 1;
  double start_epoch_s = 1624839912.0;  // requester's host clock at simulation time 0
  double duration_s = 0.0;              // 0 = last trajectory end + tail_s
  double tail_s = 0.5;
  RadioSpec radio;
  RoomSpec room;
  std::vector<Wall> walls;
  std::vector<RobotSpec> robots;
  SensorSuite sensors;  // of every requester (the moving robots)
  OutputSpec output;

  // Every requester, in the file's order; throws ScenarioError (kNoRequester) when there is none.
  std::vector<std::size_t> RequesterIndices() const;
  // The only requester, for what handles one (the dataset layout has one SAR robot per run); throws
  // ScenarioError (kNoRequester, kMultipleRequesters) otherwise.
  std::size_t RequesterIndex() const;
  std::vector<std::size_t> NeighbourIndices() const;
  double EffectiveDurationS() const;
};

// The default demo team in code: a requester on a 1 m semicircle and three static neighbours at
// 3.5–5 m in an office-sized room, LOS. Matches config/scenarios/default.yaml.
Scenario DefaultScenario();

// Every way a scenario can be wrong. ToString gives the stable name used in messages and as the
// file name of the matching example in tests/data/bad_scenarios/.
enum class ScenarioErrorCode {
  kFileNotFound,
  kYamlSyntax,
  kUnknownKey,  // a key the schema does not have (usually a typo)
  kMissingKey,  // a required key is absent
  kWrongType,   // e.g. a string where a number is expected
  kOutOfRange,  // a number outside its documented range
  kBadMac,      // not six hex bytes
  kDuplicateMac,
  kDuplicateName,
  kBadNeighbourName,  // neighbours must be named tx<N> (the dataset's file names)
  kUnknownRole,
  kNoRequester,
  kMultipleRequesters,  // several requesters where one is needed (SimulatedTeam::requester(), wsr demo)
  kNoNeighbours,
  kUnknownSegmentType,
  kBadRoom,           // min ≥ max, or ceiling below floor
  kDegenerateWall,    // a wall of zero length
  kRobotOutsideRoom,  // some trajectory leaves the reflecting room
  kBadChains,         // signal_chains > receive_chains
  kNotFinite,         // NaN or infinity where a number is expected (the loader's check)
};
const char* ToString(ScenarioErrorCode code);

class ScenarioError : public InputError {
 public:
  ScenarioError(ScenarioErrorCode code, const std::string& message)
      : InputError(message + " (" + ToString(code) + ")"), code_(code), detail_(message) {}
  ScenarioErrorCode code() const { return code_; }
  const std::string& detail() const { return detail_; }  // the message without the code name

 private:
  ScenarioErrorCode code_;
  std::string detail_;
};

// Checks everything a typed scenario must satisfy beyond types (names, MACs, ranges, geometry);
// throws ScenarioError naming the field. The YAML loader calls it after parsing.
void ValidateScenario(const Scenario& scenario);

}  // namespace wsr::sim
