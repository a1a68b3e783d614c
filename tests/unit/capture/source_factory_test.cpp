// The source factory says what it made: each kind comes back with its kind, and the radio view is
// there exactly for the two radios (netlink, loopback air) with what the radio loop needs of them.

#include <catch2/catch.hpp>

#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "sources/capture_error.hpp"
#include "sources/source_factory.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/sim/scenario.hpp"

using namespace wsr::csi_capture;
using namespace std::chrono_literals;

namespace {

std::string TempPath(const std::string& name) {
  char tmpl[] = "/tmp/wsr_cap_factory_XXXXXX";
  return std::string(::mkdtemp(tmpl)) + "/" + name;
}

// Two robots on the air; this process is robot 0 on a port unique to it.
LoopbackSettings TwoRobotAir() {
  LoopbackSettings s;
  const uint16_t port = static_cast<uint16_t>(42000 + (::getpid() * 13) % 8000);
  s.air.robots = {{"A", {0x00, 0x16, 0xea, 0, 0, 0x0a}, 59, port, {}, 0},
                  {"B", {0x00, 0x16, 0xea, 0, 0, 0x0b}, 57, static_cast<uint16_t>(port + 1), {}, 0}};
  s.air.self = 0;
  return s;
}

}  // namespace

TEST_CASE("source factory: a .dat replay is no radio and delivers the file's record") {
  // One WSR record framed as log_to_file writes it: [BE16 L][0xBB][body].
  wsr::csi::CsiRecord r;
  r.format = wsr::csi::RecordFormat::kWsr;
  r.nrx = 1;
  r.ntx = 1;
  r.iq.assign(2 * 30, 3);
  r.host_time_sec = 1624839918;
  r.packet_id = 7;
  const auto framed = wsr::csi::EncodeDatRecord(r);
  const std::string path = TempPath("one.dat");
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(framed.data()), framed.size());

  SourceConfig c;
  c.kind = CsiSourceKind::kDatReplay;
  c.dat_replay.path = path;
  c.dat_replay.speed_factor = 0.0;
  const MadeSource made = MakeCsiSource(c);
  CHECK(made.kind == CsiSourceKind::kDatReplay);
  CHECK(made.radio == nullptr);
  REQUIRE(made.source);
  const auto m = made.source->Next(100ms);
  REQUIRE(m);
  CHECK(m->code == wsr::csi::kBfeeCode);
  CHECK(std::vector<uint8_t>(framed.begin() + 3, framed.end()) == m->body);
  CHECK(m->body == wsr::csi::EncodeRecordBody(r));
  CHECK(made.source->AtEnd());
}

TEST_CASE("source factory: the simulator is no radio") {
  SourceConfig c;
  c.kind = CsiSourceKind::kSimulated;
  c.simulated.scenario = wsr::sim::DefaultScenario();
  c.simulated.source.robot = c.simulated.scenario->robots.front().name;
  const MadeSource made = MakeCsiSource(c);
  CHECK(made.kind == CsiSourceKind::kSimulated);
  CHECK(made.radio == nullptr);
  CHECK(made.source->Describe().find("simulated") == 0);
}

TEST_CASE("source factory: the loopback air is a radio with its own sink and the team's t0") {
  SourceConfig c;
  c.kind = CsiSourceKind::kLoopbackRadio;
  c.loopback = TwoRobotAir();
  c.loopback.air.t0_realtime_ns = 1'700'000'000'123'000'000;
  {
    const MadeSource made = MakeCsiSource(c);
    CHECK(made.kind == CsiSourceKind::kLoopbackRadio);
    REQUIRE(made.radio != nullptr);
    CHECK(made.radio->OwnSink() != nullptr);  // requests go on the air itself
    CHECK(made.radio->SlotOriginWallNs() == 1'700'000'000'123'000'000);
    nlohmann::json summary;
    made.radio->AddToSummary(&summary);
    CHECK(summary["air"]["frames_sent"] == 0);
  }
  // t0 0 = now.
  c.loopback.air.t0_realtime_ns = 0;
  const int64_t before = wsr::WallClockNs();
  const MadeSource made = MakeCsiSource(c);
  CHECK(made.radio->SlotOriginWallNs() >= before);
  CHECK(made.radio->SlotOriginWallNs() <= wsr::WallClockNs());

  c.loopback.channel_model = "ray";
  try {
    MakeCsiSource(c);
    FAIL("unknown channel model accepted");
  } catch (const CaptureSetupError& e) {
    CHECK(std::string(e.what()).find("'ray'") != std::string::npos);
  }
}

TEST_CASE("source factory: netlink is a radio without a sink of its own") {
  int fds[2];
  REQUIRE(::socketpair(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0, fds) == 0);
  SourceConfig c;
  c.kind = CsiSourceKind::kNetlink;
  c.netlink.injected_fd = fds[1];  // owned by the source from here
  const MadeSource made = MakeCsiSource(c);
  ::close(fds[0]);
  CHECK(made.kind == CsiSourceKind::kNetlink);
  REQUIRE(made.radio != nullptr);
  CHECK(made.radio->OwnSink() == nullptr);     // frames go out on mon0
  CHECK(made.radio->SlotOriginWallNs() == 0);  // the requester starts from the session's start
}
