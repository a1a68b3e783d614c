// csi-capture's netlink path on arbitrary datagrams: the connector parser alone, then the netlink source
// (recv() replaced by the fuzz input) behind the stock-mode pairer, as the service reads the kernel.
// Input: datagrams, each [BE16 length][bytes]; a length with the top bit set stands for one ENOBUFS
// (an overrun) instead. Every message parsed lies inside its datagram; nothing may crash or throw.
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "sources/netlink_connector_source.hpp"
#include "wsr/capture/connector.hpp"

namespace {

struct Datagram {
  bool overrun = false;
  std::vector<uint8_t> bytes;
};

std::vector<Datagram> Split(const uint8_t* data, std::size_t size) {
  std::vector<Datagram> out;
  std::size_t pos = 0;
  while (pos + 2 <= size) {
    const std::size_t word = static_cast<std::size_t>((data[pos] << 8) | data[pos + 1]);
    pos += 2;
    Datagram d;
    if (word & 0x8000) {
      d.overrun = true;
    } else {
      const std::size_t n = std::min(word, size - pos);
      d.bytes.assign(data + pos, data + pos + n);
      pos += n;
    }
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<Datagram> datagrams = Split(data, size);
  for (const Datagram& d : datagrams) {
    const wsr::capture::DatagramParseResult r = wsr::capture::ParseConnectorDatagram(d.bytes.data(), d.bytes.size());
    std::size_t payload = 0;
    for (const auto& m : r.messages) payload += 1 + m.body.size();
    if (payload + r.messages.size() * (wsr::capture::kNlMsgHdrBytes + wsr::capture::kCnMsgBytes) > d.bytes.size()) {
      wsr::fuzz::Violated("messages larger than their datagram");
    }
    for (const auto& p : r.problems) {
      if (p.offset >= d.bytes.size() && !d.bytes.empty()) wsr::fuzz::Violated("problem offset outside the datagram");
    }
  }

  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0, fds) != 0) wsr::fuzz::Violated("socketpair");
  ::close(fds[1]);
  std::size_t next = 0;
  wsr::csi_capture::NetlinkSourceConfig config;
  config.injected_fd = fds[0];  // owned by the source from here on
  config.recv_hook = [&](int, uint8_t* buf, std::size_t cap) -> ssize_t {
    if (next >= datagrams.size()) {
      errno = EAGAIN;
      return -1;
    }
    const Datagram& d = datagrams[next++];
    if (d.overrun) {
      errno = ENOBUFS;
      return -1;
    }
    if (!d.bytes.empty()) std::memcpy(buf, d.bytes.data(), std::min(cap, d.bytes.size()));
    return static_cast<ssize_t>(d.bytes.size());
  };
  auto source = std::make_unique<wsr::csi_capture::NetlinkConnectorSource>(std::move(config));
  auto paired = wsr::csi_capture::MakeStockPairingSource(std::move(source), /*pass_mpdus=*/true);
  // With no time to wait, Next() also returns nothing when the pairer kept the message it read: go on
  // while messages still leave the source.
  uint64_t taken = 0;
  for (;;) {
    const bool got = paired->Next(std::chrono::milliseconds(0)).has_value();
    const uint64_t now = paired->stats().messages;
    if (!got && now == taken) break;
    taken = now;
    if (taken > size) wsr::fuzz::Violated("more messages than input bytes");
  }
  return 0;
}
