#pragma once
// csi-capture: takes connector messages from the configured CsiSource and publishes every 0xBB record as
// a CsiFrame on rt/wsr/<robot>/csi, and those of a neighbour's packets also on that link's
// rt/wsr/<robot>/csi/<neighbour> (docs/dds.md, "Per-link CSI"). Other codes are counted and not
// published; malformed records are logged, counted and dropped. With the radio configured (source
// loopback_radio, or netlink with a requester/responder/logger section) the loop also runs the
// round-robin requester every slot, the user-space responder (stock kernel), the .dat logger, and the
// requester token on rt/wsr/requester_token (docs/capture.md).

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "csi_capture_config.hpp"
#include "radio/radio_session.hpp"
#include "sources/source_factory.hpp"
#include "wsr/capture/channel_token.hpp"
#include "wsr/capture/csi_source.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/status.hpp"
#include "wsr/service/service_main.hpp"

namespace wsr::csi_capture {

class CsiCaptureApp : public service::ServiceApp {
 public:
  explicit CsiCaptureApp(const service::ServiceContext& context);
  int Run() override;
  void Stop() override { stop_ = true; }

 private:
  void Publish(capture::ConnectorMessage&& message);
  bool Start(std::chrono::milliseconds period);
  int RunPlain(std::chrono::milliseconds period);
  int RunRadio(std::chrono::milliseconds period);
  void SetupRadio();
  void PumpToken(int64_t now_ns);
  void WriteToken(const capture::TokenMessage& m);
  void WriteSummary(bool stopped_by_signal) const;
  void SetSourceCounters();
  int MatchedReaders() const;  // over the whole stream's writer and every link's
  void WaitForCsiAcks(std::chrono::milliseconds budget);

  service::ServiceContext context_;
  CsiCaptureConfig config_;
  MadeSource made_;
  capture::CsiSource* source_ = nullptr;  // made_.source
  dds::SourceKind kind_ = dds::SourceKind::kDatReplay;
  // Declaration order = destruction order reversed: endpoints go before the participant.
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::StatusReporter> status_;
  std::unique_ptr<dds::Writer<wsr_msgs::msg::CsiFrame>> writer_;  // every frame
  struct LinkStream {
    std::unique_ptr<dds::Writer<wsr_msgs::msg::CsiFrame>> writer;
    uint64_t published = 0;  // reported as published_from:<MAC>, the count its reader ends at
  };
  std::map<csi::MacAddress, LinkStream> links_;  // per configured neighbour's MAC
  // Radio side (null when not configured).
  std::unique_ptr<RadioSession> radio_;
  std::optional<capture::ChannelTokenArbiter> token_;
  std::unique_ptr<dds::Writer<wsr_msgs::msg::RequesterToken>> token_writer_;
  std::unique_ptr<dds::Reader<wsr_msgs::msg::RequesterToken>> token_reader_;
  uint64_t token_published_ = 0;
  uint64_t token_write_errors_ = 0;
  uint64_t token_dropped_ = 0;
  std::atomic<bool> stop_{false};
  uint32_t frame_seq_ = 0;
  uint64_t non_csi_ = 0;
  uint64_t unlisted_peer_frames_ = 0;  // frames of a transmitter not in robot.neighbours: whole stream only
  std::set<csi::MacAddress> unlisted_peers_logged_;
  uint64_t logged_drops_ = 0;
};

}  // namespace wsr::csi_capture
