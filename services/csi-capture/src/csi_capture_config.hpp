#pragma once
// csi-capture's section of a robot's config (csi_capture:), DDS-free so that it is testable alone:
// the plain service keys, the CSI source (`source:` picks one; each kind has its own sub-section, and
// every sub-section present is validated), and the radio side (docs/capture.md "Configuration"): the
// kernel mode, the round-robin requester with its channel token, the user-space responder (stock
// kernels), the .dat logger, and the loopback air (source: loopback_radio). Keys carry their units.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dat_replay_source.hpp"
#include "radio/udp_loopback_radio.hpp"
#include "simulated_source.hpp"
#include "sources/netlink_connector_source.hpp"
#include "wsr/capture/channel_token.hpp"
#include "wsr/capture/dat_logger.hpp"
#include "wsr/capture/responder.hpp"
#include "wsr/capture/scheduler.hpp"
#include "wsr/config/node.hpp"
#include "wsr/config/robot_config.hpp"
#include "wsr/sim/scenario.hpp"

namespace wsr::csi_capture {

enum class CsiSourceKind { kDatReplay, kNetlink, kSimulated, kLoopbackRadio };
// "dat_replay", "netlink", "simulated", "loopback_radio".
const std::vector<std::pair<std::string, CsiSourceKind>>& CsiSourceChoices();

struct RequesterSettings {
  bool enabled = false;
  capture::SchedulerConfig scheduler;
  double start_delay_s = 0.3;                          // first slot this long after the start (loopback: after t0)
  double stop_after_s = 0.0;                           // stop requesting this long after the first slot (0 = never)
  std::string id_state_file;                           // packet-id state (absolute)
  uint32_t first_packet_id = capture::kFirstPacketId;  // start of this requester's id range (several requesters)
  bool token = false;                                  // coordinate with other requesters over DDS
  capture::ChannelTokenConfig token_config;
};

struct ResponderSettings {
  bool enabled = false;  // user-space replies (stock kernel only; the WSR kernel replies itself)
  capture::ResponderConfig rule;
  int sched_fifo_priority = 0;  // 1..99: SCHED_FIFO for the capture thread (needs CAP_SYS_NICE)
};

struct LoggerSettings {
  bool enabled = false;
  std::string directory;  // absolute
  std::string prefix;     // file prefix: <prefix>.dat / <prefix>-NNNN.dat, <prefix>.jsonl
  capture::RotationPolicy rotation;
  bool sidecar = true;
  bool log_all_codes = false;  // also log 0xC1 messages (readers skip them)
};

struct RadioSettings {
  bool stock_kernel = false;  // kernel: stock (0xC1 pairing, user-space responder) | wsr
  uint32_t own_ack_len = 0;   // this robot's ack_len (0 = none: never addressed)
  uint32_t channel = 108;     // 5 GHz channel (the token's channel)
  RequesterSettings requester;
  ResponderSettings responder;
  LoggerSettings logger;
  std::string mon0_interface = "mon0";  // source netlink: injection interface
  std::string summary_file;             // JSON summary written at exit ("" = none), absolute
  bool Active() const { return requester.enabled || responder.enabled || logger.enabled; }
};

struct LoopbackSettings {
  capture::LoopbackAirConfig air;       // air.t0_realtime_ns 0 = the process's start
  std::string channel_model = "plane";  // plane | sim
  bool room = true;
};

struct SimulatedSettings {
  std::string scenario_path;
  std::optional<sim::Scenario> scenario;  // loaded when the source is simulated
  capture::SimulatedSourceConfig source;  // source.robot: default robot.name
};

struct CsiCaptureConfig {
  CsiSourceKind source = CsiSourceKind::kDatReplay;
  int wait_for_readers = 0;  // start only once this many readers matched (0 = at once)
  double wait_for_readers_timeout_s = 10.0;
  bool exit_at_end = false;  // exit when a finite source is done (else stay up, FINISHED)
  double status_period_s = 1.0;
  capture::DatReplayConfig dat_replay;   // source dat_replay
  capture::NetlinkSourceConfig netlink;  // source netlink
  SimulatedSettings simulated;           // source simulated
  LoopbackSettings loopback;             // source loopback_radio
  RadioSettings radio;                   // used with netlink and loopback_radio
};

// Reads and closes the section (and, for source: simulated, loads the scenario). With source
// loopback_radio, 'robot' must be on the air and the air supplies radio defaults: own ack_len and the
// requester's neighbours (every other robot on the air).
CsiCaptureConfig LoadCsiCaptureConfig(const config::Node& section, const config::RobotConfig& robot);

}  // namespace wsr::csi_capture
