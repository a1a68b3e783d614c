#pragma once
// CSI from the kernel: an AF_NETLINK / NETLINK_CONNECTOR socket joined to the CSI tool's connector
// group. Every datagram is validated (nlmsghdr + cn_msg lengths, connector id); bad ones are counted
// and skipped. Socket-buffer overruns (ENOBUFS) and bfee_count gaps are counted, never fatal.
// For tests the socket can be injected (a socketpair playing the kernel) and recv() replaced.

#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sources/radio_source.hpp"
#include "wsr/capture/connector.hpp"
#include "wsr/capture/csi_source.hpp"

namespace wsr::csi_capture {

struct NetlinkSourceConfig {
  // Connector group to join: CN_NETLINK_USERS + 0xf of the kernel the driver was built for
  // (26 on 4.15). EINVAL on join means the wrong value for this kernel.
  uint32_t group = capture::kCsiConnectorIdx;
  capture::ConnectorId expected_id{};  // cn_msg id accepted: {group, 1} normally
  int receive_buffer_bytes = 4 << 20;
  bool only_csi = false;  // drop codes other than 0xBB (0xC1 is needed in stock mode)
  // Tests: an already open datagram socket (e.g. socketpair); no bind, no group join. Owned.
  int injected_fd = -1;
  // Tests: replaces recv(fd, buf, cap, MSG_DONTWAIT | MSG_TRUNC); same return/errno contract.
  std::function<ssize_t(int fd, uint8_t* buf, std::size_t cap)> recv_hook;
};

// A radio source too: the radio loop reads it with sub-millisecond deadlines; its frames go out on mon0.
class NetlinkConnectorSource : public capture::CsiSource, public RadioSource {
 public:
  // Opens, binds and joins; throws CaptureSetupError naming the cause (missing CAP_NET_ADMIN, no
  // connector in the kernel, a group this kernel does not have).
  explicit NetlinkConnectorSource(NetlinkSourceConfig config);
  ~NetlinkConnectorSource() override;
  NetlinkConnectorSource(const NetlinkConnectorSource&) = delete;
  NetlinkConnectorSource& operator=(const NetlinkConnectorSource&) = delete;

  std::optional<capture::ConnectorMessage> Next(std::chrono::milliseconds timeout) override;
  bool AtEnd() const override { return false; }
  capture::SourceStats stats() const override { return stats_; }
  std::string Describe() const override;

  // RadioSource: reads until a CLOCK_MONOTONIC deadline (the requester's sub-millisecond slots).
  std::optional<capture::ConnectorMessage> NextUntil(int64_t deadline_monotonic_ns) override;
  FrameSink* OwnSink() override { return nullptr; }
  int64_t SlotOriginWallNs() const override { return 0; }

  // Problems of the last invalid datagrams (at most 16 kept), for the service's log.
  const std::deque<std::string>& recent_problems() const { return recent_problems_; }
  int effective_receive_buffer_bytes() const { return rcvbuf_bytes_; }
  uint64_t datagrams() const { return datagrams_; }

 private:
  void Setup();
  // Receives and parses everything currently readable; false when nothing was.
  bool Drain();
  void Problem(const std::string& text);

  NetlinkSourceConfig config_;
  int fd_ = -1;
  int rcvbuf_bytes_ = 0;
  std::vector<uint8_t> buffer_;
  std::deque<capture::ConnectorMessage> pending_;
  std::deque<std::string> recent_problems_;
  capture::BfeeGapCounter gaps_;
  capture::SourceStats stats_;
  uint64_t datagrams_ = 0;
};

// Mode B decorator: turns stock 0xBB records into WSR-extended ones using the preceding 0xC1
// (see wsr/capture/stock_pairing.hpp); 0xC1 messages are still passed on when 'pass_mpdus'.
std::unique_ptr<capture::CsiSource> MakeStockPairingSource(std::unique_ptr<capture::CsiSource> inner, bool pass_mpdus);

}  // namespace wsr::csi_capture
