#pragma once
// aoa-engine: keeps the latest link windows of its robot (rt/wsr/<robot>/link_window), answers
// BearingRequests (rt/wsr/bearing_request) with wsr::pipeline::BuildApertureFromPairs (each pair at the antenna
// position the pairing-service sent with it) and wsr::pipeline::EstimateBearing, publishes Bearings
// (rt/wsr/<robot>/bearing) and, on request, AOA profiles; optionally one bearing per link after every window.
// While a window is open its pairs may also come in parts (LinkWindow KIND_PART): when a request for that
// link is pending (or auto_publish is on), its profile is summed as they arrive (pipeline::StreamingBearing,
// at most max_streaming_links at once), so the complete window at the close leaves little to compute. The
// complete window stays the reference: what the parts missed is added then. Every link's parts are kept
// until the close, so that the window's KIND_CLOSE (only the pairs no part had) makes the whole window
// with them and is answered before the complete window arrives; after a lost part the close waits for
// the complete window.
// Requests wait (bounded) until a matching window exists or their deadline passes; a failure is
// always answered with a status code, never with an older window's numbers.

#include <atomic>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "aoa_engine_config.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/status.hpp"
#include "wsr/pairing/link_window.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"
#include "wsr/pipeline/streaming_bearing.hpp"
#include "wsr/service/service_main.hpp"

namespace wsr::aoa_engine {

class AoaEngineApp : public service::ServiceApp {
 public:
  explicit AoaEngineApp(const service::ServiceContext& context);
  int Run() override;
  void Stop() override {
    stop_ = true;
    notifier_.Notify();
  }

 private:
  struct Computed {
    pipeline::BearingEstimate estimate;  // status and the profile (a fixed size: the grid's)
    // The answer, built once: each request gets a copy with its own id and requester. The aperture it
    // came from (displacements and times, a size that differs per window) is not kept.
    wsr_msgs::msg::Bearing bearing;
  };
  struct Window {
    pairing::LinkWindow data;
    std::string frame_id;  // the poses' frame the window came in (the bearing's frame)
    std::optional<Computed> computed;
    std::size_t pairs = 0;  // data.packets.size() on arrival: Compute releases the pairs
    bool joined = false;    // made from its close and parts: the complete window that follows is a copy
    // The profile summed while the window was open (released after Compute or when nobody asked).
    std::unique_ptr<pipeline::StreamingBearing> stream;
  };
  // A window of one link whose parts are arriving: its poses so far (a stream started later needs the
  // window's first pose) and, when the link is wanted, the profile summed so far.
  struct OpenWindow {
    double window_start_s = 0.0;
    uint32_t next_part = 0;  // UINT32_MAX: over the bounds, its further parts are ignored
    bool gap = false;        // a part was lost: the close cannot make the whole window
    std::vector<trajectory::PoseSample> poses;
    std::vector<pipeline::PairedPacket> packets;  // every part's pairs, for the close
    std::unique_ptr<pipeline::StreamingBearing> stream;
  };
  struct Pending {
    dds::BearingRequestData request;
    dds::SenderId sender;   // the requesting participant: the pending caps count per sender
    std::string neighbour;  // resolved: one entry per neighbour
    int64_t deadline_ns = 0;
  };

  void HandleWindow(wsr_msgs::msg::LinkWindow&& msg);
  void HandlePart(pairing::LinkWindow&& part);
  // Makes 'close' its whole window from the parts kept for it; false when they do not add up (a lost
  // part, the bounds): the complete window that follows is taken instead.
  bool JoinClose(pairing::LinkWindow* close);
  // True for a complete window that a joined close already gave: skipped without converting its pairs.
  bool JoinedCopy(const wsr_msgs::msg::LinkWindow& msg) const;
  // Starts summing the open windows of links that a pending request (or auto_publish) waits for.
  void StartWantedStreams();
  bool Wanted(const std::string& neighbour) const;
  std::size_t StreamingLinks() const;
  void HandleRequest(const wsr_msgs::msg::BearingRequest& msg, const dds::SenderId& sender);
  // The window a request is satisfied by, or nullptr (still pending).
  Window* Match(const Pending& pending);
  const Computed& Compute(Window& window);
  // What a bearing of 'window' says of its window and robot; the request's fields are left empty.
  dds::BearingContext WindowContext(const Window& window) const;
  void Answer(const Pending& pending, Window& window);
  void Fail(uint32_t request_id, const std::string& requester, const std::string& neighbour, dds::BearingCode code,
            const std::string& message);
  void Publish(const wsr_msgs::msg::Bearing& bearing);
  void ServicePending(int64_t now_ns);

  service::ServiceContext context_;
  AoaEngineConfig config_;
  dds::Notifier notifier_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::StatusReporter> status_;
  std::unique_ptr<dds::Writer<wsr_msgs::msg::Bearing>> bearings_;
  std::unique_ptr<dds::Writer<wsr_msgs::msg::AoaProfile>> profiles_;
  std::unique_ptr<dds::Reader<wsr_msgs::msg::LinkWindow>> windows_in_;
  std::unique_ptr<dds::Reader<wsr_msgs::msg::BearingRequest>> requests_in_;
  std::map<std::string, std::deque<Window>> windows_;
  // Per (neighbour, window id): a link's next window can open before the previous one is released.
  std::map<std::pair<std::string, uint32_t>, OpenWindow> open_;
  std::vector<Pending> pending_;
  // (sender, requester, request_id): a forged requester name cannot mark another participant's request as seen.
  using RequestKey = std::tuple<dds::SenderId, std::string, uint32_t>;
  std::set<RequestKey> seen_requests_;
  std::deque<RequestKey> seen_order_;
  std::atomic<bool> stop_{false};
  uint64_t answered_ = 0, timeouts_ = 0, expired_ = 0, computed_ = 0, other_robot_ = 0, window_id_reused_ = 0;
  uint64_t bad_requests_ = 0, over_participant_cap_ = 0, over_total_cap_ = 0, windows_ahead_ = 0;
  uint64_t parts_ = 0, part_gaps_ = 0, streamed_ = 0, abandoned_ = 0, stream_overflow_ = 0, refolds_ = 0;
  uint64_t closes_joined_ = 0, closes_unjoined_ = 0, copies_skipped_ = 0;
  double last_compute_ms_ = 0.0;
  uint64_t logged_ = 0;
};

}  // namespace wsr::aoa_engine
