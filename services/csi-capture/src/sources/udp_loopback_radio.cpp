#include "sources/udp_loopback_radio.hpp"

#include <arpa/inet.h>
#include <linux/errqueue.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "sources/capture_error.hpp"
#include "wsr/capture/connector.hpp"
#include "wsr/capture/mpdu.hpp"
#include "wsr/capture/responder.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/core/constants.hpp"

namespace wsr::csi_capture {

using capture::AppendFcs;
using capture::BuildRequestMpdu;
using capture::ConnectorMessage;
using capture::DecideReply;
using capture::kAddr1Offset;
using capture::kCodeCsi;
using capture::kCodeRxMpdu;
using capture::KernelResponderConfig;
using capture::kFcsBytes;
using capture::kIdOffset;
using capture::kMagicMac;
using capture::ParseMpdu;
using capture::ResponderConfig;
using capture::ResponderDecision;
using capture::ResponderVerdict;

namespace {

constexpr uint8_t kAirMagic[4] = {'W', 'S', 'R', 'A'};
constexpr std::size_t kAirHeaderBytes = 16;  // magic, version, flags, sender u16, send time i64
const csi::MacAddress kForeignMac{0x02, 0x46, 0x4f, 0x52, 0x45, 0x49};
const csi::MacAddress kForeignAddr1{0x02, 0x00, 0x5e, 0x00, 0x00, 0x01};

uint64_t SplitMix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace

double ExchangePhaseRad(uint32_t packet_id) {
  return 2.0 * kPi * static_cast<double>(SplitMix(packet_id) >> 11) / 9007199254740992.0;
}

UdpLoopbackRadio::UdpLoopbackRadio(LoopbackAirConfig config, std::unique_ptr<AirChannel> channel)
    : config_(std::move(config)), channel_(std::move(channel)), rng_(SplitMix(config_.seed * 131 + config_.self)) {
  if (config_.self >= config_.robots.size()) throw CaptureSetupError("loopback air: self index out of range");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) throw CaptureSetupError(std::string("loopback air: socket: ") + std::strerror(errno));
  // A process descheduled for 100 ms on a loaded machine must not lose the air: ask for 8 MiB
  // (SO_RCVBUFFORCE passes rmem_max when permitted), and count what the kernel still drops.
  int size = 8 << 20;
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &size, sizeof(size)) != 0) {
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &size, sizeof(size));
  }
  int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof(one));
  // ICMP errors of our own sends (port unreachable: a robot whose process has not bound its port
  // yet, or has exited) are queued on the error queue instead of vanishing: counted as 'unreachable'.
  ::setsockopt(fd_, IPPROTO_IP, IP_RECVERR, &one, sizeof(one));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(config_.robots[config_.self].port);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    const int e = errno;
    ::close(fd_);
    throw CaptureSetupError("loopback air: bind 127.0.0.1:" + std::to_string(config_.robots[config_.self].port) + ": " +
                            std::strerror(e));
  }
  next_foreign_ns_ = MonotonicNs();
}

UdpLoopbackRadio::~UdpLoopbackRadio() {
  if (fd_ >= 0) ::close(fd_);
}

std::string UdpLoopbackRadio::Describe() const {
  return "loopback air, robot " + config_.robots[config_.self].name +
         " on 127.0.0.1:" + std::to_string(config_.robots[config_.self].port) + ", channel model " + channel_->Name() +
         (config_.stock_kernel ? ", stock kernel" : ", WSR kernel");
}

double UdpLoopbackRadio::Draw(double mean, double half_width) {
  if (half_width <= 0.0) return mean;
  std::uniform_real_distribution<double> u(mean - half_width, mean + half_width);
  return u(rng_);
}

void UdpLoopbackRadio::SendToAll(const std::vector<uint8_t>& frame, int64_t air_ns) {
  std::vector<uint8_t> d(kAirHeaderBytes);
  std::memcpy(d.data(), kAirMagic, 4);
  d[4] = 1;  // version
  d[5] = 0;
  const uint16_t sender = static_cast<uint16_t>(config_.self);
  std::memcpy(d.data() + 6, &sender, 2);
  std::memcpy(d.data() + 8, &air_ns, 8);
  d.insert(d.end(), frame.begin(), frame.end());
  for (std::size_t i = 0; i < config_.robots.size(); ++i) {
    if (i == config_.self) continue;
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    to.sin_port = htons(config_.robots[i].port);
    // A send buffer that is momentarily full (EAGAIN on this non-blocking socket) is retried for up
    // to 5 ms: the loopback air should only lose what the configuration asks for. Counted if still lost.
    for (int attempt = 0;; ++attempt) {
      if (::sendto(fd_, d.data(), d.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to)) >= 0) break;
      // An ICMP error of an earlier send (IP_RECVERR) is reported once, by this call: it says
      // nothing about this datagram, which is sent again at once.
      if ((errno == ECONNREFUSED || errno == EHOSTUNREACH) && attempt < 5) {
        DrainErrors();
        continue;
      }
      if ((errno != EAGAIN && errno != EWOULDBLOCK && errno != ENOBUFS) || attempt >= 5) {
        ++air_.send_failures;
        break;
      }
      pollfd pfd{fd_, POLLOUT, 0};
      ::poll(&pfd, 1, 1);
    }
  }
  ++air_.frames_sent;
}

bool UdpLoopbackRadio::Inject(const std::vector<uint8_t>& frame_with_fcs) {
  SendToAll(frame_with_fcs, WallClockNs());
  return true;
}

void UdpLoopbackRadio::DrainErrors() {
  uint8_t buf[256];
  alignas(cmsghdr) uint8_t control[512];
  for (;;) {
    iovec iov{buf, sizeof(buf)};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    if (::recvmsg(fd_, &msg, MSG_ERRQUEUE | MSG_DONTWAIT) < 0) return;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != IPPROTO_IP || c->cmsg_type != IP_RECVERR) continue;
      sock_extended_err ee{};
      std::memcpy(&ee, CMSG_DATA(c), sizeof(ee));
      if (ee.ee_origin == SO_EE_ORIGIN_ICMP && ee.ee_type == 3 && ee.ee_code == 3)
        ++air_.unreachable;
      else
        ++air_.send_errors_other;
    }
  }
}

void UdpLoopbackRadio::DrainSocket(int64_t now_ns) {
  uint8_t buf[4096];
  alignas(cmsghdr) uint8_t control[CMSG_SPACE(sizeof(uint32_t))];
  DrainErrors();
  for (;;) {
    iovec iov{buf, sizeof(buf)};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    const ssize_t n = ::recvmsg(fd_, &msg, 0);
    if (n < 0) {
      // A pending ICMP error is reported once by the next call: count it and read on.
      if (errno == ECONNREFUSED || errno == EHOSTUNREACH) {
        DrainErrors();
        continue;
      }
      return;  // EAGAIN (or an error: nothing more to read now)
    }
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        uint32_t dropped = 0;  // cumulative drops of this socket
        std::memcpy(&dropped, CMSG_DATA(c), sizeof(dropped));
        if (dropped > socket_drops_) {
          source_stats_.overruns += dropped - socket_drops_;
          air_.socket_drops += dropped - socket_drops_;
          socket_drops_ = dropped;
        }
      }
    }
    ++air_.datagrams_received;
    uint16_t sender = 0;
    int64_t air_ns = 0;
    if (n >= static_cast<ssize_t>(kAirHeaderBytes)) {
      std::memcpy(&sender, buf + 6, 2);
      std::memcpy(&air_ns, buf + 8, 8);
    }
    if (n < static_cast<ssize_t>(kAirHeaderBytes) || std::memcmp(buf, kAirMagic, 4) != 0 || buf[4] != 1 ||
        sender >= config_.robots.size() || sender == config_.self) {
      ++air_.bad_datagrams;
      continue;
    }
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (u(rng_) < config_.loss_probability) {
      ++air_.frames_lost;
      continue;
    }
    Event e;
    e.sender = sender;
    e.frame.assign(buf + kAirHeaderBytes, buf + n);
    const int copies = u(rng_) < config_.duplicate_probability ? 2 : 1;
    if (copies == 2) ++air_.frames_duplicated;
    for (int c = 0; c < copies; ++c) {
      const double delay_us = std::max(0.0, Draw(config_.latency_us, config_.jitter_us)) + 30.0 * c;
      e.due_ns = now_ns + static_cast<int64_t>(delay_us * 1000.0);
      e.air_ns = air_ns + static_cast<int64_t>(delay_us * 1000.0);
      e.order = event_order_++;
      events_.push(e);
    }
  }
}

void UdpLoopbackRadio::Receive(const Event& e, int64_t now_ns) {
  ++air_.frames_delivered;
  const auto view = ParseMpdu(e.frame.data(), e.frame.size());
  if (!view) return;              // too short for the NIC to report anything
  const int64_t real = e.air_ns;  // the kernel's gettimeofday at (logical) reception
  if (config_.emit_rx_mpdu || config_.stock_kernel) {
    ConnectorMessage c1;
    c1.code = kCodeRxMpdu;
    c1.body = e.frame;
    c1.host_monotonic_ns = now_ns;
    c1.host_realtime_ns = real;
    ready_.push_back(std::move(c1));
  }
  if (!view->fcs_ok) ++air_.fcs_bad;
  const AirRobot& me = config_.robots[config_.self];
  if (!config_.stock_kernel && view->fcs_ok) {
    // The WSR MPDU hook: remember addr3 and the id, then check_and_send_ack.
    last_mac_ = view->addr3;
    last_id_ = view->packet_id;
    if (config_.kernel_responder && me.ack_len > 0) {
      ResponderConfig rc = KernelResponderConfig(me.ack_len, me.mac);
      rc.require_magic_addr1 = !config_.kernel_length_only;
      ResponderDecision d = DecideReply(rc, e.frame.data(), e.frame.size());
      if (d.verdict == ResponderVerdict::kReply) {
        Event tx;
        tx.transmit = true;
        tx.frame = std::move(d.reply);
        const int64_t turnaround_ns =
            static_cast<int64_t>(std::max(10.0, Draw(config_.turnaround_us, config_.turnaround_jitter_us)) * 1000.0);
        tx.due_ns = now_ns + turnaround_ns;
        tx.air_ns = e.air_ns + turnaround_ns;
        tx.order = event_order_++;
        events_.push(std::move(tx));
        ++air_.kernel_replies;
        if (view->addr1 != kMagicMac) ++air_.kernel_replies_to_foreign;
      }
    }
  }
  // CSI of the frame. Requests (odd length) carry −φ, replies (even) +φ: forward × reverse cancels φ.
  const bool foreign = view->addr1 != kMagicMac || !view->fcs_ok;
  std::uniform_real_distribution<double> u(0.0, 2.0 * kPi);
  const double phi = foreign ? u(rng_) : ExchangePhaseRad(view->packet_id);
  const double phase = (view->length % 2 == 1) ? -phi : phi;
  csi::CsiRecord r = channel_->Synthesize(config_.robots[e.sender], me, ScenarioTimeS(real), phase, rng_);
  r.timestamp_low_us = static_cast<uint32_t>(real / 1000) + me.nic_clock_offset_us;
  r.bfee_count = ++bfee_count_;
  if (config_.stock_kernel) {
    r.format = csi::RecordFormat::kStock;
  } else {
    r.format = csi::RecordFormat::kWsr;
    r.host_time_sec = static_cast<uint32_t>(real / 1'000'000'000);
    r.host_time_usec = static_cast<uint32_t>((real % 1'000'000'000) / 1000);
    r.mac = last_mac_;  // a bad-FCS frame keeps the previous frame's label, as in the driver
    r.packet_id = last_id_;
  }
  ConnectorMessage bb;
  bb.code = kCodeCsi;
  bb.body = csi::EncodeRecordBody(r);
  bb.host_monotonic_ns = now_ns;
  bb.host_realtime_ns = real;
  ready_.push_back(std::move(bb));
  ++air_.csi_emitted;
}

void UdpLoopbackRadio::SendForeign() {
  // Lengths some robot answers to: the dangerous case for a length-only responder.
  std::vector<uint32_t> lengths;
  for (const AirRobot& r : config_.robots) {
    if (r.ack_len > 0) lengths.push_back(r.ack_len);
  }
  if (lengths.empty()) return;
  const uint32_t len = lengths[foreign_count_ % lengths.size()];
  std::vector<uint8_t> f = BuildRequestMpdu(kForeignMac, 0x7F000000u + static_cast<uint32_t>(foreign_count_), len);
  if (foreign_count_ % 2 == 0) {
    // Another network's frame: addr1 is not the magic MAC, the FCS is good.
    std::copy(kForeignAddr1.begin(), kForeignAddr1.end(), f.begin() + kAddr1Offset);
    f.resize(f.size() - kFcsBytes);
    AppendFcs(&f);
  } else {
    f[kIdOffset + 6] ^= 0x5A;  // a corrupted frame: magic addr1, bad FCS
  }
  ++foreign_count_;
  ++air_.foreign_sent;
  SendToAll(f, WallClockNs());
}

std::optional<ConnectorMessage> UdpLoopbackRadio::NextUntil(int64_t deadline_ns) {
  for (;;) {
    if (!ready_.empty()) {
      ConnectorMessage m = std::move(ready_.front());
      ready_.pop_front();
      ++source_stats_.messages;
      return m;
    }
    int64_t now = MonotonicNs();
    DrainSocket(now);
    while (!events_.empty() && events_.top().due_ns <= now) {
      Event e = events_.top();
      events_.pop();
      if (e.transmit) {
        SendToAll(e.frame, e.air_ns);
      } else {
        Receive(e, now);
      }
    }
    if (config_.foreign_rate_hz > 0.0 && now >= next_foreign_ns_) {
      SendForeign();
      next_foreign_ns_ += static_cast<int64_t>(1e9 / config_.foreign_rate_hz);
      if (next_foreign_ns_ < now) next_foreign_ns_ = now;
    }
    if (!ready_.empty()) continue;
    now = MonotonicNs();
    if (now >= deadline_ns) return std::nullopt;
    int64_t wake = deadline_ns;
    if (!events_.empty()) wake = std::min(wake, events_.top().due_ns);
    if (config_.foreign_rate_hz > 0.0) wake = std::min(wake, next_foreign_ns_);
    const int64_t wait = std::max<int64_t>(0, wake - now);
    const timespec ts = ToTimespec(wait);
    pollfd pfd{fd_, POLLIN, 0};
    if (::ppoll(&pfd, 1, &ts, nullptr) < 0 && errno == EINTR) return std::nullopt;  // let the caller see its signal
  }
}

std::optional<ConnectorMessage> UdpLoopbackRadio::Next(std::chrono::milliseconds timeout) {
  return NextUntil(MonotonicNs() + static_cast<int64_t>(timeout.count()) * 1'000'000);
}

void UdpLoopbackRadio::AddToSummary(nlohmann::json* summary) const {
  const LoopbackAirStats& a = air_;
  (*summary)["air"] = {{"frames_sent", a.frames_sent},
                       {"datagrams_received", a.datagrams_received},
                       {"bad_datagrams", a.bad_datagrams},
                       {"frames_lost", a.frames_lost},
                       {"frames_duplicated", a.frames_duplicated},
                       {"frames_delivered", a.frames_delivered},
                       {"kernel_replies", a.kernel_replies},
                       {"kernel_replies_to_foreign", a.kernel_replies_to_foreign},
                       {"foreign_sent", a.foreign_sent},
                       {"csi_emitted", a.csi_emitted},
                       {"fcs_bad", a.fcs_bad},
                       {"socket_drops", a.socket_drops},
                       {"send_failures", a.send_failures},
                       {"unreachable", a.unreachable},
                       {"send_errors_other", a.send_errors_other}};
}

}  // namespace wsr::csi_capture
