#include "sources/netlink_connector_source.hpp"

#include <linux/capability.h>
#include <linux/netlink.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "sources/capabilities.hpp"
#include "sources/capture_error.hpp"
#include "wsr/capture/stock_pairing.hpp"
#include "wsr/core/clock.hpp"

namespace wsr::csi_capture {

using capture::ConnectorMessage;

namespace {

// A datagram larger than any connector message the driver can send (RX_MPDU carries whole frames).
constexpr std::size_t kReceiveBufferBytes = 64 * 1024;
constexpr std::size_t kKeptProblems = 16;

}  // namespace

NetlinkConnectorSource::NetlinkConnectorSource(NetlinkSourceConfig config)
    : config_(std::move(config)), buffer_(kReceiveBufferBytes) {
  Setup();
}

NetlinkConnectorSource::~NetlinkConnectorSource() {
  if (fd_ >= 0) ::close(fd_);
}

void NetlinkConnectorSource::Setup() {
  if (config_.injected_fd >= 0) {
    fd_ = config_.injected_fd;
    return;
  }
  fd_ = ::socket(AF_NETLINK, SOCK_DGRAM | SOCK_CLOEXEC, NETLINK_CONNECTOR);
  if (fd_ < 0) {
    const int e = errno;
    throw CaptureSetupError(std::string("netlink: cannot open a NETLINK_CONNECTOR socket: ") + std::strerror(e) +
                            (e == EPROTONOSUPPORT ? " (kernel built without CONFIG_CONNECTOR?)" : ""));
  }
  sockaddr_nl addr{};
  addr.nl_family = AF_NETLINK;
  addr.nl_pid = 0;     // the kernel assigns the port id
  addr.nl_groups = 0;  // join by NETLINK_ADD_MEMBERSHIP below, not the legacy bitmask
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw CaptureSetupError(std::string("netlink: bind failed: ") + std::strerror(e));
  }
  int group = static_cast<int>(config_.group);
  if (::setsockopt(fd_, SOL_NETLINK, NETLINK_ADD_MEMBERSHIP, &group, sizeof(group)) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    const std::string purpose = "to join netlink connector group " + std::to_string(config_.group);
    if (e == EPERM || e == EACCES) {
      const CapabilityCheck c = CheckEffectiveCapabilities({CAP_NET_ADMIN}, purpose);
      throw CaptureSetupError("netlink: " + (c.ok() ? std::string("permission denied ") + purpose : c.message));
    }
    if (e == EINVAL) {
      throw CaptureSetupError("netlink: group " + std::to_string(config_.group) +
                              " does not exist on this kernel's connector (it must equal the driver's "
                              "CN_NETLINK_USERS + 0xf; 26 on 4.15): set csi_capture.netlink.group");
    }
    throw CaptureSetupError("netlink: NETLINK_ADD_MEMBERSHIP " + std::to_string(config_.group) +
                            " failed: " + std::strerror(e));
  }
  // SO_RCVBUFFORCE goes past rmem_max but needs CAP_NET_ADMIN (which a joined socket has); fall
  // back to SO_RCVBUF, which the kernel caps at net.core.rmem_max.
  int size = config_.receive_buffer_bytes;
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &size, sizeof(size)) != 0) {
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &size, sizeof(size));
  }
  socklen_t len = sizeof(rcvbuf_bytes_);
  ::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes_, &len);
}

void NetlinkConnectorSource::Problem(const std::string& text) {
  ++stats_.invalid;
  recent_problems_.push_back(text);
  while (recent_problems_.size() > kKeptProblems) recent_problems_.pop_front();
}

bool NetlinkConnectorSource::Drain() {
  bool any = false;
  for (;;) {
    ssize_t n;
    if (config_.recv_hook) {
      n = config_.recv_hook(fd_, buffer_.data(), buffer_.size());
    } else {
      n = ::recv(fd_, buffer_.data(), buffer_.size(), MSG_DONTWAIT | MSG_TRUNC);
    }
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == ENOBUFS) {
        // The kernel dropped datagrams because our buffer was full: count and keep reading.
        ++stats_.overruns;
        any = true;
        continue;
      }
      if (errno != EAGAIN && errno != EWOULDBLOCK) Problem(std::string("recv: ") + std::strerror(errno));
      return any;
    }
    any = true;
    const int64_t mono = MonotonicNs();
    const int64_t real = WallClockNs();
    ++datagrams_;
    if (static_cast<std::size_t>(n) > buffer_.size()) {
      Problem("datagram of " + std::to_string(n) + " bytes truncated to " + std::to_string(buffer_.size()));
      continue;
    }
    const capture::DatagramParseResult r =
        capture::ParseConnectorDatagram(buffer_.data(), static_cast<std::size_t>(n), config_.expected_id);
    for (const capture::DatagramProblem& p : r.problems) {
      Problem("datagram " + std::to_string(datagrams_) + " offset " + std::to_string(p.offset) + ": " +
              ToString(p.error) + ": " + p.detail);
    }
    for (const capture::DatagramMessage& m : r.messages) {
      if (m.code == capture::kCodeCsi) {
        uint16_t bfee = 0;
        if (capture::ReadBfeeCount(m.body, &bfee)) stats_.bfee_gaps += gaps_.Observe(bfee);
      } else if (config_.only_csi) {
        continue;
      }
      ConnectorMessage out;
      out.code = m.code;
      out.body = m.body;
      out.host_monotonic_ns = mono;
      out.host_realtime_ns = real;
      pending_.push_back(std::move(out));
    }
  }
}

std::optional<ConnectorMessage> NetlinkConnectorSource::Next(std::chrono::milliseconds timeout) {
  return NextUntil(MonotonicNs() + static_cast<int64_t>(timeout.count()) * 1'000'000);
}

std::optional<ConnectorMessage> NetlinkConnectorSource::NextUntil(int64_t deadline) {
  for (;;) {
    if (!pending_.empty()) {
      ConnectorMessage m = std::move(pending_.front());
      pending_.pop_front();
      ++stats_.messages;
      return m;
    }
    if (Drain()) continue;
    const int64_t left_ns = deadline - MonotonicNs();
    if (left_ns <= 0) return std::nullopt;
    pollfd pfd{fd_, POLLIN, 0};
    // ppoll: a requester's slot deadline is sub-millisecond.
    const timespec wait = ToTimespec(left_ns);
    const int r = ::ppoll(&pfd, 1, &wait, nullptr);
    if (r < 0 && errno != EINTR) {
      Problem(std::string("poll: ") + std::strerror(errno));
      return std::nullopt;
    }
    if (r < 0) return std::nullopt;  // a signal: let the caller check its stop flag
  }
}

std::string NetlinkConnectorSource::Describe() const {
  if (config_.injected_fd >= 0) return "netlink (injected fd " + std::to_string(fd_) + ")";
  return "netlink connector group " + std::to_string(config_.group) + ", rcvbuf " + std::to_string(rcvbuf_bytes_) +
         " B";
}

namespace {

class StockPairingSource : public capture::CsiSource {
 public:
  StockPairingSource(std::unique_ptr<capture::CsiSource> inner, bool pass_mpdus)
      : inner_(std::move(inner)), pass_mpdus_(pass_mpdus) {}
  std::optional<ConnectorMessage> Next(std::chrono::milliseconds timeout) override {
    const int64_t deadline_ns = MonotonicNs() + std::chrono::nanoseconds(timeout).count();
    for (;;) {
      const int64_t left_ms = (deadline_ns - MonotonicNs()) / 1'000'000;
      auto m = inner_->Next(std::chrono::milliseconds(std::max<int64_t>(0, left_ms)));
      if (!m) return std::nullopt;
      auto out = pairer_.Feed(*m);
      if (out) return out;
      if (pass_mpdus_ && m->code == capture::kCodeRxMpdu) return m;
      if (MonotonicNs() >= deadline_ns) return std::nullopt;
    }
  }
  bool AtEnd() const override { return inner_->AtEnd(); }
  capture::SourceStats stats() const override {
    capture::SourceStats s = inner_->stats();
    s.invalid += pairer_.stats().csi_invalid;
    return s;
  }
  std::string Describe() const override { return inner_->Describe() + ", stock-kernel pairing"; }

 private:
  std::unique_ptr<capture::CsiSource> inner_;
  bool pass_mpdus_;
  capture::StockModePairer pairer_;
};

}  // namespace

std::unique_ptr<capture::CsiSource> MakeStockPairingSource(std::unique_ptr<capture::CsiSource> inner, bool pass_mpdus) {
  return std::make_unique<StockPairingSource>(std::move(inner), pass_mpdus);
}

}  // namespace wsr::csi_capture
