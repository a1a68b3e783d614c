#pragma once
// csi-capture's radio side, configured in YAML (docs/capture.md "Configuration"): the kernel mode,
// the round-robin requester with its channel token, the user-space responder (stock kernels), the
// .dat logger, and the loopback air (source: loopback_radio). Every key carries its unit; every
// problem throws ConfigError naming the file and key.

#include <cstdint>
#include <optional>
#include <string>

#include "radio/udp_loopback_radio.hpp"
#include "wsr/capture/channel_token.hpp"
#include "wsr/capture/dat_logger.hpp"
#include "wsr/capture/responder.hpp"
#include "wsr/capture/scheduler.hpp"
#include "wsr/service/config.hpp"

namespace wsr::capture {

struct RequesterSettings {
  bool enabled = false;
  SchedulerConfig scheduler;
  double start_delay_s = 0.3;                 // first slot this long after the start (loopback: after t0)
  double stop_after_s = 0.0;                  // stop requesting this long after the first slot (0 = never)
  std::string id_state_file;                  // packet-id state (absolute)
  uint32_t first_packet_id = kFirstPacketId;  // start of this requester's id range (several requesters)
  bool token = false;                         // coordinate with other requesters over DDS
  ChannelTokenConfig token_config;
};

struct ResponderSettings {
  bool enabled = false;  // user-space replies (stock kernel only; the WSR kernel replies itself)
  ResponderConfig rule;
  int sched_fifo_priority = 0;  // 1..99: SCHED_FIFO for the capture thread (needs CAP_SYS_NICE)
};

struct LoggerSettings {
  bool enabled = false;
  std::string directory;  // absolute
  std::string prefix;     // file prefix: <prefix>.dat / <prefix>-NNNN.dat, <prefix>.jsonl
  RotationPolicy rotation;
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
  LoopbackAirConfig air;
  std::string channel_model = "plane";  // plane | sim
  bool room = true;
};

// Section csi_capture.loopback_radio (source: loopback_radio). 'robot' must be on the air.
LoopbackSettings LoadLoopbackSettings(const service::ConfigNode& csi_capture, const service::RobotConfig& robot);
// The radio keys of csi_capture; 'air' (loopback only) supplies defaults: own ack_len, channel, and
// the neighbour table (every other robot on the air).
RadioSettings LoadRadioSettings(const service::ConfigNode& csi_capture, const service::RobotConfig& robot,
                                const LoopbackAirConfig* air);

}  // namespace wsr::capture
