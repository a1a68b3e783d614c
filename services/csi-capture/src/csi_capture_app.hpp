#pragma once
// csi-capture: takes connector messages from the configured CsiSource and publishes every 0xBB record as
// a CsiFrame on rt/wsr/<robot>/csi. Other codes are counted and not published; malformed records are
// logged, counted and dropped.

#include <atomic>
#include <chrono>
#include <memory>

#include "wsr/capture/csi_source.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/status.hpp"
#include "wsr/service/service_main.hpp"

namespace wsr::capture {

struct CsiCaptureConfig {
  int wait_for_readers = 0;           // start only once this many readers matched (0 = at once)
  double wait_for_readers_timeout_s = 10.0;
  bool exit_at_end = false;           // exit when a finite source is done (else stay up, FINISHED)
  double status_period_s = 1.0;
};
CsiCaptureConfig LoadCsiCaptureConfig(const service::ConfigNode& section);

class CsiCaptureApp : public service::ServiceApp {
 public:
  explicit CsiCaptureApp(const service::ServiceContext& context);
  int Run() override;
  void Stop() override { stop_ = true; }

 private:
  void Publish(ConnectorMessage&& message);

  service::ServiceContext context_;
  CsiCaptureConfig config_;
  dds::SourceKind kind_ = dds::SourceKind::kDatReplay;
  std::unique_ptr<CsiSource> source_;
  // Declaration order = destruction order reversed: endpoints go before the participant.
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::StatusReporter> status_;
  std::unique_ptr<dds::Writer<wsr::msg::CsiFrame>> writer_;
  std::atomic<bool> stop_{false};
  uint32_t frame_seq_ = 0;
  uint64_t non_csi_ = 0;
  uint64_t logged_drops_ = 0;
};

}  // namespace wsr::capture
