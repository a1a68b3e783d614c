#pragma once
// The radio side of csi-capture in one object: round-robin requester (with the token's enable),
// user-space responder (stock kernel), stock/WSR record pairing, .dat logger with sidecar, and the
// summary file. It reads a RadioSource (the netlink connector or the loopback air) and sends through
// the source's own sink or, on a robot, mon0. Both wsr-csi-capture and wsr-radio-node run it: Step()
// in a loop. No DDS in here: CSI records come out through a callback and the token's decision is
// passed in with SetTransmitAllowed().

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "radio/frame_sink.hpp"
#include "radio/requester_runner.hpp"
#include "radio/responder_runner.hpp"
#include "sources/radio_source.hpp"
#include "wsr/capture/channel_token.hpp"
#include "wsr/capture/connector.hpp"
#include "wsr/capture/dat_logger.hpp"
#include "wsr/capture/responder.hpp"
#include "wsr/capture/scheduler.hpp"
#include "wsr/capture/stock_pairing.hpp"

namespace wsr::csi_capture {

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
  int sched_fifo_priority = 0;  // 1..99: SCHED_FIFO for the capture thread (RLIMIT_RTPRIO >= it, or CAP_SYS_NICE)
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

// Something start-up found worth a log line (the caller logs it with its own logger).
struct RadioNote {
  bool warning = false;
  std::string text;
};

class RadioSession {
 public:
  using CsiFn = std::function<void(const capture::ConnectorMessage&)>;

  // Opens what the settings ask for: mon0 (CAP_NET_RAW checked first) when the radio has no sink of
  // its own and a requester or responder is enabled, the packet-id state, the responder's priority,
  // the logger. The requester's first slot is its start delay after the radio's slot origin (a
  // loopback team's t0) or after now. Throws CaptureSetupError (capability, interface, guardrails,
  // state file) or InputError (logger files). 'radio' must outlive the session.
  RadioSession(RadioSettings settings, RadioSource& radio);
  ~RadioSession();
  RadioSession(const RadioSession&) = delete;
  RadioSession& operator=(const RadioSession&) = delete;

  const std::vector<RadioNote>& notes() const { return notes_; }
  // "kernel wsr, ack_len 59, requester on, responder off, logger DIR/PREFIX" for the start-up log.
  std::string Describe() const;

  // The token's verdict (true when no token is configured).
  void SetTransmitAllowed(bool allowed);
  // True while the requester should be asking for turns (inside its start/stop window).
  bool RequesterActive(int64_t now_ns) const;

  // One turn of the loop: sends every request due now (request_sent in the sidecar), then handles
  // messages until the next slot or 'wait_until_ns' (CLOCK_MONOTONIC), whichever is first, or until
  // 'stop'. Each logged CSI record goes to 'on_csi'.
  void Step(int64_t wait_until_ns, const CsiFn& on_csi, const std::atomic<bool>& stop);
  // Handles what is still queued after the run: until 'quiet_ns' pass without a message, 'until_ns'
  // (CLOCK_MONOTONIC) or 'stop'.
  void Drain(int64_t quiet_ns, int64_t until_ns, const CsiFn& on_csi, const std::atomic<bool>& stop);
  void Close();

  // The summary file's content: the caller's identity fields, then kernel, records, pairer, requests,
  // responder latency and the source's own counters ("air" on the loopback radio).
  nlohmann::json Summary(const std::string& robot, const csi::MacAddress& mac, const std::string& source,
                         bool stopped_by_signal) const;
  uint64_t records_logged() const { return logged_; }
  const RequesterRunner* requester() const { return requester_ ? &*requester_ : nullptr; }
  const ResponderRunner* responder() const { return responder_ ? &*responder_ : nullptr; }
  const capture::StockModePairer& pairer() const { return pairer_; }
  uint64_t bfee_gaps() const { return gaps_.gaps(); }

 private:
  void RunRequests();
  int64_t NextSlotNs(int64_t fallback) const;
  void Receive(int64_t deadline_ns, const CsiFn& on_csi, const std::atomic<bool>& stop);
  void Handle(const capture::ConnectorMessage& m, const CsiFn& on_csi);

  RadioSettings settings_;
  RadioSource& radio_;
  std::unique_ptr<FrameSink> injector_;  // mon0, when the radio has no sink of its own
  FrameSink* sink_ = nullptr;
  std::vector<RadioNote> notes_;
  std::optional<RequesterRunner> requester_;
  std::optional<ResponderRunner> responder_;
  std::unique_ptr<capture::RotatingDatLogger> logger_;
  capture::StockModePairer pairer_;
  capture::BfeeGapCounter gaps_;
  int64_t first_slot_ns_ = 0;
  int64_t stop_ns_ = 0;  // requester stops here (INT64_MAX = never)
  bool allowed_ = true;
  uint64_t logged_ = 0;
  uint64_t replies_logged_ = 0;
  std::map<std::string, uint64_t> sent_per_neighbour_;
};

// Writes 'summary' to 'path' through a temporary file and a rename: a reader never sees half of it.
void WriteSummaryFile(const std::string& path, const nlohmann::json& summary);

}  // namespace wsr::csi_capture
