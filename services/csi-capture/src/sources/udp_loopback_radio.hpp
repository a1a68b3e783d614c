#pragma once
// The "air" for multi-process protocol tests: every robot's process binds a UDP port on 127.0.0.1
// and sends each frame it transmits to every other robot's port. A receiver applies loss, latency,
// jitter and duplication, then emulates its kernel: 0xC1 (raw MPDU), the WSR MPDU hook (last good
// addr3 + id), the auto-responder (reply after a turnaround drawn around 100 µs ± 50 µs, single
// shot) and a 0xBB whose CSI comes from the AirChannel, stamped with MAC/id as the WSR kernel does
// (or a stock record in stock-kernel mode). Overheard frames are received like any other; foreign
// frames of a matching length can be injected. Loopback only: nothing leaves 127.0.0.1.
// Time: each datagram carries its logical on-air time. A request's is its real send time; a kernel
// reply's is the request's reception + the drawn turnaround, however late the process gets to send
// it. Receivers add the latency. So the CSI of both directions of an exchange is evaluated at
// physically consistent instants even when a test machine deschedules a process for 100 ms.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <queue>
#include <random>
#include <string>
#include <vector>

#include "radio/frame_sink.hpp"
#include "sources/air_channel.hpp"
#include "sources/radio_source.hpp"
#include "wsr/capture/csi_source.hpp"

namespace wsr::csi_capture {

struct LoopbackAirConfig {
  std::vector<AirRobot> robots;
  std::size_t self = 0;            // index of this process's robot
  int64_t t0_realtime_ns = 0;      // scenario time 0 (CLOCK_REALTIME), shared by all processes
  bool stock_kernel = false;       // Mode B: stock 0xBB after 0xC1, no kernel responder
  bool kernel_responder = true;    // WSR kernel auto-reply (ignored in stock mode)
  bool kernel_length_only = true;  // the real kernel's rule; false = also require addr1 == magic
  bool emit_rx_mpdu = true;        // 0xC1 before every 0xBB (always in stock mode)
  double loss_probability = 0.0;   // per frame and receiver
  double duplicate_probability = 0.0;
  double latency_us = 20.0;      // air + driver delay before the receiver sees the frame
  double jitter_us = 0.0;        // ± uniform on the latency
  double turnaround_us = 100.0;  // emulated kernel responder delay
  double turnaround_jitter_us = 50.0;
  double foreign_rate_hz = 0.0;  // frames of a neighbour's length that are not requests
  uint64_t seed = 1;
  ChannelParams channel;
};

struct LoopbackAirStats {
  uint64_t frames_sent = 0;  // by this process (requests, replies, foreign)
  uint64_t datagrams_received = 0;
  uint64_t bad_datagrams = 0;  // not an air datagram (wrong magic/sender/size)
  uint64_t frames_lost = 0;    // dropped by the configured loss
  uint64_t frames_duplicated = 0;
  uint64_t frames_delivered = 0;
  uint64_t kernel_replies = 0;
  uint64_t kernel_replies_to_foreign = 0;  // replies the length-only rule sent to non-requests
  uint64_t foreign_sent = 0;
  uint64_t csi_emitted = 0;
  uint64_t fcs_bad = 0;
  uint64_t socket_drops = 0;       // datagrams the kernel dropped: our receive buffer was full
  uint64_t send_failures = 0;      // datagrams this process could not hand to the kernel
  uint64_t unreachable = 0;        // sent to a port nobody had bound (ICMP port unreachable): that
                                   // robot's process was not up yet, or had exited
  uint64_t send_errors_other = 0;  // other ICMP/local errors reported for our sends
};

// csi_capture.loopback_radio: the air and the channel model of its CSI.
struct LoopbackSettings {
  LoopbackAirConfig air;                // air.t0_realtime_ns 0 = the process's start
  std::string channel_model = "plane";  // plane | sim
  bool room = true;                     // sim: image-source reflections of the default room
};

// A CsiSource, a RadioSource (its own FrameSink) and the FrameSink of its requests and replies.
class UdpLoopbackRadio : public capture::CsiSource, public RadioSource, public FrameSink {
 public:
  // Binds 127.0.0.1:robots[self].port; throws CaptureSetupError when it cannot.
  UdpLoopbackRadio(LoopbackAirConfig config, std::unique_ptr<AirChannel> channel);
  ~UdpLoopbackRadio() override;
  UdpLoopbackRadio(const UdpLoopbackRadio&) = delete;
  UdpLoopbackRadio& operator=(const UdpLoopbackRadio&) = delete;

  // CsiSource
  std::optional<capture::ConnectorMessage> Next(std::chrono::milliseconds timeout) override;
  bool AtEnd() const override { return false; }
  capture::SourceStats stats() const override { return source_stats_; }
  std::string Describe() const override;

  // RadioSource. NextUntil also runs the emulated kernel's pending transmissions, so call it often.
  std::optional<capture::ConnectorMessage> NextUntil(int64_t deadline_monotonic_ns) override;
  FrameSink* OwnSink() override { return this; }
  int64_t SlotOriginWallNs() const override { return config_.t0_realtime_ns; }
  void AddToSummary(nlohmann::json* summary) const override;  // "air": the counters below

  // FrameSink: transmit now to every other robot.
  bool Inject(const std::vector<uint8_t>& frame_with_fcs) override;

  const LoopbackAirStats& air_stats() const { return air_; }
  const LoopbackAirConfig& config() const { return config_; }
  double ScenarioTimeS(int64_t realtime_ns) const {
    return 1e-9 * static_cast<double>(realtime_ns - config_.t0_realtime_ns);
  }

 private:
  struct Event {
    int64_t due_ns = 0;
    bool transmit = false;  // false = deliver to this receiver
    std::size_t sender = 0;
    // Logical on-air time (CLOCK_REALTIME ns): reception for a delivery, start for a transmission.
    // CSI, record stamps and positions use it, so that a process starved of CPU stays consistent.
    int64_t air_ns = 0;
    std::vector<uint8_t> frame;
    // Arrival order among equal due times: a backlog drained in one go gets one 'now', and a heap
    // alone would hand those frames out in arbitrary order (ids scrambled in the logs).
    uint64_t order = 0;
    bool operator>(const Event& o) const { return due_ns != o.due_ns ? due_ns > o.due_ns : order > o.order; }
  };
  void SendToAll(const std::vector<uint8_t>& frame, int64_t air_ns);
  void DrainSocket(int64_t now_ns);
  void DrainErrors();
  void Receive(const Event& e, int64_t now_ns);
  void SendForeign();
  double Draw(double mean, double half_width);

  LoopbackAirConfig config_;
  std::unique_ptr<AirChannel> channel_;
  int fd_ = -1;
  std::mt19937_64 rng_;
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> events_;
  uint64_t event_order_ = 0;
  std::deque<capture::ConnectorMessage> ready_;
  // Emulated WSR kernel state: addr3 and id of the last good MPDU.
  csi::MacAddress last_mac_{};
  uint32_t last_id_ = 1;  // the driver's init value
  uint16_t bfee_count_ = 0;
  int64_t next_foreign_ns_ = 0;
  uint64_t foreign_count_ = 0;
  uint32_t socket_drops_ = 0;
  LoopbackAirStats air_;
  capture::SourceStats source_stats_;
};

// Common phase offset of packet 'id' as both ends of an exchange see it (with opposite signs):
// a hash of the id, so that processes agree without talking.
double ExchangePhaseRad(uint32_t packet_id);

}  // namespace wsr::csi_capture
