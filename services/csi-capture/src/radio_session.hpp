#pragma once
// The radio side of csi-capture in one object: round-robin requester (with the token's enable),
// user-space responder (stock kernel), stock/WSR record pairing, .dat logger with sidecar. The app
// drives it: RunRequests() every loop, Receive() until the next slot. No DDS in here: CSI records
// come out through a callback and the token decision is passed in with SetTransmitAllowed().

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "csi_capture_config.hpp"
#include "radio/frame_sink.hpp"
#include "radio/requester_runner.hpp"
#include "radio/responder_runner.hpp"
#include "wsr/capture/connector.hpp"
#include "wsr/capture/dat_logger.hpp"
#include "wsr/capture/stock_pairing.hpp"

namespace wsr::capture {

int64_t MonotonicNowNs();
int64_t RealtimeNowNs();

// Asks for SCHED_FIFO 'priority' for the calling thread. Returns "" on success, else a warning that
// names CAP_SYS_NICE (the only way to get it without root) and what it costs.
std::string TryRealtimePriority(int priority);

class RadioSession {
 public:
  using NextFn = std::function<std::optional<ConnectorMessage>(int64_t deadline_monotonic_ns)>;
  using CsiFn = std::function<void(const ConnectorMessage&)>;

  // 'sink' may be null when neither requester nor responder is enabled. 'first_slot_ns' is the
  // monotonic time of the requester's first slot. Throws CaptureSetupError (guardrails, state file)
  // or InputError (logger files).
  // 'overruns' reads the source's overrun counter for the sidecar.
  RadioSession(csi_capture::RadioSettings settings, NextFn next, std::function<uint64_t()> overruns, FrameSink* sink,
               int64_t first_slot_ns, std::shared_ptr<spdlog::logger> log);
  ~RadioSession();

  // The token's verdict (true when no token is configured).
  void SetTransmitAllowed(bool allowed);
  // True while the requester should be asking for turns (inside its start/stop window).
  bool RequesterActive(int64_t now_ns) const;
  // Sends every request due now (logs request_sent events).
  void RunRequests();
  // Handles messages until 'deadline' or until 'stop'. Each logged CSI record goes to 'on_csi'.
  void Receive(int64_t deadline_ns, const CsiFn& on_csi, const std::atomic<bool>& stop);
  // When the next request is due (or 'fallback' when none).
  int64_t NextSlotNs(int64_t fallback) const;
  void Close();

  nlohmann::json Summary() const;
  uint64_t records_logged() const { return logged_; }
  const RequesterRunner* requester() const { return requester_ ? &*requester_ : nullptr; }
  const ResponderRunner* responder() const { return responder_ ? &*responder_ : nullptr; }
  const StockModePairer& pairer() const { return pairer_; }
  uint64_t bfee_gaps() const { return gaps_.gaps(); }

 private:
  void Handle(const ConnectorMessage& m, const CsiFn& on_csi);

  csi_capture::RadioSettings settings_;
  NextFn next_;
  std::function<uint64_t()> overruns_;
  FrameSink* sink_;
  std::shared_ptr<spdlog::logger> log_;
  std::optional<RequesterRunner> requester_;
  std::optional<ResponderRunner> responder_;
  std::unique_ptr<RotatingDatLogger> logger_;
  StockModePairer pairer_;
  BfeeGapCounter gaps_;
  int64_t first_slot_ns_ = 0;
  int64_t stop_ns_ = 0;  // requester stops here (INT64_MAX = never)
  bool allowed_ = true;
  uint64_t logged_ = 0;
  uint64_t replies_logged_ = 0;
  std::map<std::string, uint64_t> sent_per_neighbour_;
};

}  // namespace wsr::capture
