// The netlink source against a fake kernel: a socketpair carries real connector datagrams built
// from the dev dataset's records, mixed with garbage; ENOBUFS overruns come through the recv seam.

#include <catch2/catch.hpp>

#include <linux/capability.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <thread>

#include "sources/capabilities.hpp"
#include "sources/capture_error.hpp"
#include "sources/netlink_connector_source.hpp"
#include "test_data.hpp"
#include "wsr/capture/connector.hpp"
#include "wsr/capture/mpdu.hpp"
#include "wsr/csi/dat_io.hpp"

using namespace wsr::capture;
using namespace wsr::csi_capture;
using namespace std::chrono_literals;

namespace {

std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// Bodies (after the code byte) of the first 'n' records of a real log, exactly as on disk.
std::vector<std::vector<uint8_t>> RealBodies(const std::string& path, std::size_t n) {
  const auto bytes = ReadBytes(path);
  const auto parsed = wsr::csi::ParseDat(bytes.data(), bytes.size());
  std::vector<std::vector<uint8_t>> out;
  for (std::size_t i = 0; i < parsed.spans.size() && out.size() < n; ++i) {
    const auto& s = parsed.spans[i];
    out.emplace_back(bytes.begin() + s.offset + 3, bytes.begin() + s.offset + s.size);
  }
  return out;
}

uint16_t Bfee(const std::vector<uint8_t>& body) { return static_cast<uint16_t>(body[4] | (body[5] << 8)); }

struct FakeKernel {
  int fds[2] = {-1, -1};
  FakeKernel() { REQUIRE(::socketpair(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0, fds) == 0); }
  ~FakeKernel() {
    if (fds[0] >= 0) ::close(fds[0]);
  }
  void Send(const std::vector<uint8_t>& d) {
    REQUIRE(::send(fds[0], d.data(), d.size(), 0) == static_cast<ssize_t>(d.size()));
  }
};

// Garbage datagram number 'k' (five kinds, cycled).
std::vector<uint8_t> Garbage(int k, const std::vector<uint8_t>& body) {
  auto d = BuildConnectorDatagram(kCodeCsi, body.data(), body.size());
  switch (k % 5) {
    case 0:  // random bytes
      for (std::size_t i = 0; i < d.size(); ++i) d[i] = static_cast<uint8_t>(i * 131 + 17);
      break;
    case 1:  // another connector user
      d[16] = 11;
      break;
    case 2:  // truncated: nlmsg_len promises more than the datagram has
      d.resize(d.size() / 2);
      break;
    case 3:  // cn_msg.len disagrees
      d[32] ^= 0x04;
      break;
    case 4:  // NLMSG_ERROR
      d[4] = 2;
      break;
  }
  return d;
}

}  // namespace

TEST_CASE("netlink source: real dataset records through a fake kernel, garbage counted, gaps found") {
  const std::string root = wsr::test::RequireDevDataset();
  const auto bodies = RealBodies(
      root + "/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L2/csi_rx_2021-06-27_204108.dat", 600);
  REQUIRE(bodies.size() == 600);

  // Withhold three records whose neighbours are consecutive in bfee_count: each one is a gap of 1.
  std::vector<bool> withhold(bodies.size(), false);
  int withheld = 0;
  for (std::size_t i = 100; i + 1 < bodies.size() && withheld < 3; i += 97) {
    if (static_cast<uint16_t>(Bfee(bodies[i]) - Bfee(bodies[i - 1])) == 1 &&
        static_cast<uint16_t>(Bfee(bodies[i + 1]) - Bfee(bodies[i])) == 1) {
      withhold[i] = true;
      ++withheld;
    }
  }
  REQUIRE(withheld == 3);
  // The gaps already in the file (the driver's own losses), from consecutive sent records.
  uint64_t expected_gaps = 0;
  int prev = -1;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (withhold[i]) continue;
    if (prev >= 0) {
      const uint16_t step = static_cast<uint16_t>(Bfee(bodies[i]) - Bfee(bodies[prev]));
      if (step > 0 && step <= 0x8000) expected_gaps += step - 1u;
    }
    prev = static_cast<int>(i);
  }

  FakeKernel kernel;
  NetlinkSourceConfig cfg;
  cfg.injected_fd = kernel.fds[1];
  NetlinkConnectorSource source(cfg);

  int garbage = 0;
  std::vector<std::vector<uint8_t>> sent;
  std::thread writer([&] {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      if (i % 40 == 7) kernel.Send(Garbage(garbage++, bodies[i]));
      if (withhold[i]) continue;
      kernel.Send(BuildConnectorDatagram(kCodeCsi, bodies[i].data(), bodies[i].size()));
    }
  });
  std::vector<ConnectorMessage> got;
  while (got.size() < bodies.size() - withheld) {
    auto m = source.Next(2000ms);
    if (!m) break;
    got.push_back(*m);
  }
  writer.join();
  while (auto m = source.Next(50ms)) got.push_back(*m);  // nothing more must come

  std::size_t j = 0;
  REQUIRE(got.size() == bodies.size() - withheld);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (withhold[i]) continue;
    CHECK(got[j].code == 0xBB);
    CHECK(got[j].body == bodies[i]);  // byte-exact
    CHECK(got[j].host_monotonic_ns > 0);
    ++j;
  }
  CHECK(source.stats().invalid == static_cast<uint64_t>(garbage));
  CHECK(garbage == 15);
  CHECK(source.stats().messages == got.size());
  CHECK(source.stats().bfee_gaps == expected_gaps);
  CHECK(source.stats().overruns == 0);
  CHECK(source.recent_problems().size() <= 16);
}

TEST_CASE("netlink source: ENOBUFS overruns are counted and reading continues") {
  const std::string root = wsr::test::RequireDevDataset();
  const auto bodies = RealBodies(
      root + "/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L2/csi_tx2_2021-06-27_203220.dat", 200);
  REQUIRE(bodies.size() == 200);
  FakeKernel kernel;
  std::atomic<int> calls{0};
  int injected = 0;
  NetlinkSourceConfig cfg;
  cfg.injected_fd = kernel.fds[1];
  // Every 25th recv reports that the kernel had to drop datagrams (the socket buffer was full).
  cfg.recv_hook = [&](int fd, uint8_t* buf, std::size_t cap) -> ssize_t {
    if (++calls % 25 == 0) {
      ++injected;
      errno = ENOBUFS;
      return -1;
    }
    return ::recv(fd, buf, cap, MSG_DONTWAIT | MSG_TRUNC);
  };
  NetlinkConnectorSource source(cfg);
  std::thread writer([&] {
    for (const auto& b : bodies) kernel.Send(BuildConnectorDatagram(kCodeCsi, b.data(), b.size()));
  });
  std::size_t n = 0;
  while (n < bodies.size()) {
    auto m = source.Next(2000ms);
    if (!m) break;
    CHECK(m->body == bodies[n]);
    ++n;
  }
  writer.join();
  CHECK(n == bodies.size());
  CHECK(injected > 0);
  CHECK(source.stats().overruns == static_cast<uint64_t>(injected));
  CHECK(source.stats().invalid == 0);
}

TEST_CASE("netlink source: stock-kernel mode pairs 0xC1 + stock 0xBB from the CSI-tool sample") {
  const std::string dir = wsr::test::RequireCsitool();
  const auto bodies = RealBodies(dir + "/log.all_csi.6.7.6", 25);
  REQUIRE(bodies.size() == 25);
  FakeKernel kernel;
  NetlinkSourceConfig cfg;
  cfg.injected_fd = kernel.fds[1];
  auto source = MakeStockPairingSource(std::make_unique<NetlinkConnectorSource>(cfg), false);
  const wsr::csi::MacAddress requester{0x00, 0x21, 0x6a, 0x30, 0xd2, 0x3c};
  const wsr::csi::MacAddress responder{0x00, 0x21, 0x6a, 0x53, 0x89, 0xd2};
  std::thread writer([&] {
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const auto req = BuildRequestMpdu(requester, static_cast<uint32_t>(100 + i), 57);
      const auto reply = BuildReplyMpdu(req.data(), req.size(), responder);
      kernel.Send(BuildConnectorDatagram(kCodeRxMpdu, reply.data(), reply.size()));
      kernel.Send(BuildConnectorDatagram(kCodeCsi, bodies[i].data(), bodies[i].size()));
    }
  });
  std::size_t n = 0;
  while (n < bodies.size()) {
    auto m = source->Next(2000ms);
    if (!m) break;
    const auto d = wsr::csi::DecodeRecordBody(m->body.data(), m->body.size());
    REQUIRE(d.record);
    CHECK(d.record->format == wsr::csi::RecordFormat::kWsr);
    CHECK(d.record->mac == responder);
    CHECK(d.record->packet_id == 100 + n);
    // The stock fields and CSI survive: re-encoding as stock gives the kernel's body back.
    auto stock = *d.record;
    stock.format = wsr::csi::RecordFormat::kStock;
    stock.host_time_sec = stock.host_time_usec = 0;
    stock.mac = {};
    stock.packet_id = 0;
    CHECK(wsr::csi::EncodeRecordBody(stock) == bodies[n]);
    ++n;
  }
  writer.join();
  CHECK(n == bodies.size());
}

TEST_CASE("capabilities: a process without CAP_NET_ADMIN gets an error naming it") {
  // In a child, so that this test process keeps its capabilities.
  int pipefd[2];
  REQUIRE(::pipe(pipefd) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::close(pipefd[0]);
    std::string report;
    if (!DropEffectiveCapability(CAP_NET_ADMIN)) report = "capset failed";
    const auto check = CheckEffectiveCapabilities({CAP_NET_ADMIN, CAP_NET_RAW}, "to join group 26");
    report += "CHECK:" + check.message + "\n";
    try {
      NetlinkSourceConfig cfg;  // a real socket: the join must fail without CAP_NET_ADMIN
      NetlinkConnectorSource s(cfg);
      report += "JOIN:succeeded\n";
    } catch (const CaptureSetupError& e) {
      report += std::string("JOIN:") + e.what() + "\n";
    }
    (void)!::write(pipefd[1], report.data(), report.size());
    ::_exit(0);
  }
  ::close(pipefd[1]);
  std::string out;
  char buf[512];
  ssize_t n;
  while ((n = ::read(pipefd[0], buf, sizeof(buf))) > 0) out.append(buf, static_cast<std::size_t>(n));
  ::close(pipefd[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  INFO(out);
  CHECK(out.find("capset failed") == std::string::npos);
  CHECK(out.find("CHECK:missing CAP_NET_ADMIN to join group 26") != std::string::npos);
  CHECK(out.find("setcap cap_net_admin+ep") != std::string::npos);
  // Either the kernel refused the join (EPERM → named capability) or it has no connector at all.
  const bool named = out.find("JOIN:netlink: missing CAP_NET_ADMIN") != std::string::npos;
  const bool no_connector = out.find("CONFIG_CONNECTOR") != std::string::npos;
  CHECK((named || no_connector));
}
