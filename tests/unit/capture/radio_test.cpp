// OS adaptors of the requester/responder side: packet-id state file, user-space responder runner,
// and two loopback radios in one process (the emulated kernel's reply rule and record stamping).

#include <catch2/catch.hpp>

#include "free_ports.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "radio/packet_id_state_file.hpp"
#include "radio/requester_runner.hpp"
#include "radio/responder_runner.hpp"
#include "sources/capture_error.hpp"
#include "sources/udp_loopback_radio.hpp"
#include "wsr/capture/connector.hpp"
#include "wsr/capture/mpdu.hpp"
#include "wsr/capture/scheduler.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/core/constants.hpp"
#include "wsr/core/statistics.hpp"

using namespace wsr::capture;
using namespace wsr::csi_capture;

namespace {
std::string TempDir() {
  char tmpl[] = "/tmp/wsr_cap_radio_XXXXXX";
  return std::string(::mkdtemp(tmpl));
}
const wsr::csi::MacAddress kA{0x00, 0x16, 0xea, 0x00, 0x00, 0x0a};
const wsr::csi::MacAddress kB{0x00, 0x16, 0xea, 0x00, 0x00, 0x0b};
}  // namespace

TEST_CASE("packet-id state: absent = 2, stored values survive, malformed files are refused") {
  const std::string dir = TempDir();
  PacketIdStateFile f(dir + "/ids.state");
  CHECK(f.Load() == kFirstPacketId);
  f.Store(123456);
  CHECK(f.Load() == 123456u);
  CHECK(PacketIdStateFile(dir + "/ids.state").Load() == 123456u);  // a new process reads the same
  CHECK(::access((dir + "/ids.state.tmp").c_str(), F_OK) != 0);    // replaced atomically, no leftovers

  for (const char* bad : {"next_packet_id\n", "next_packet_id 1\n", "next_packet_id 4294967295\n", "garbage 7\n",
                          "next_packet_id 12 extra\n"}) {
    std::ofstream(dir + "/bad.state") << bad;
    try {
      PacketIdStateFile(dir + "/bad.state").Load();
      FAIL("accepted '" << bad << "'");
    } catch (const CaptureSetupError& e) {
      CHECK(std::string(e.what()).find(dir + "/bad.state") != std::string::npos);
    }
  }
}

TEST_CASE("responder runner: replies once per matching frame, latency recorded") {
  NullSink sink;
  ResponderConfig cfg;
  cfg.my_length = 57;
  cfg.my_mac = kB;
  ResponderRunner runner(cfg, &sink);
  const auto req = BuildRequestMpdu(kA, 10, 57);
  double latency = -1;
  CHECK(runner.OnFrame(req, wsr::MonotonicNs() - 200'000, &latency));  // received 200 µs ago
  CHECK(latency >= 200.0);
  CHECK(latency < 1e6);
  CHECK_FALSE(runner.OnFrame(BuildRequestMpdu(kA, 11, 59), wsr::MonotonicNs()));
  CHECK(runner.replies() == 1);
  CHECK(sink.frames() == 1);
  CHECK(runner.rejected(ResponderVerdict::kWrongLength) == 1);
  CHECK(runner.latency().count() == 1);

  LatencyStats s;
  std::vector<double> samples_us;
  for (int i = 1; i <= 100; ++i) {  // 1..100 µs
    s.Add(i);
    samples_us.push_back(i);
  }
  CHECK(s.mean_us() == Approx(50.5));
  // Bins are [5k, 5k+5): [0, 5) holds 1..4, [5k, 5k+5) holds 5k..5k+4, [100, 105) holds 100. The
  // j-th of k samples of a bin is placed at 5k + (j + ½)·5/k.
  // q = 0.5: rank h = 0.5·99 = 49.5, between ranks 49 and 50, the 1st and 2nd of bin [50, 55)
  // (4 + 9·5 = 49 samples below it): 50.5 and 51.5, so 51.0 (exact percentile: 50.5).
  CHECK(s.Quantile(0.5) == Approx(51.0));
  // q = 0.99: h = 98.01, ranks 98 (the 5th of [95, 100): 99.5) and 99 (the only one of [100, 105):
  // 102.5, clamped to the maximum 100): 99.5 + 0.01·0.5 = 99.505 (exact: 99.01).
  CHECK(s.Quantile(0.99) == Approx(99.505));
  CHECK(s.Quantile(0.0) == 1.0);  // the exact minimum and maximum at the ends
  CHECK(s.Quantile(1.0) == 100.0);
  for (const double q : {0.1, 0.25, 0.5, 0.75, 0.9, 0.99}) {  // within one bin of the exact rule
    CHECK(std::abs(s.Quantile(q) - wsr::Percentile(samples_us, q)) <= 5.0);
  }
  CHECK(s.max_us() == 100.0);
  CHECK(LatencyStats().Quantile(0.5) == 0.0);
}

TEST_CASE("loopback radio: the emulated WSR kernel stamps records and replies to its length") {
  const int port = wsr::test::FreeUdpPortBlock(4, 1);
  LoopbackAirConfig cfg;
  cfg.robots = {{"A", kA, 59, static_cast<uint16_t>(port), {}, 0},
                {"B", kB, 57, static_cast<uint16_t>(port + 1), {}, 0}};
  cfg.robots[1].motion.start_m = {3, 4, 0};
  cfg.t0_realtime_ns = 0;
  cfg.turnaround_jitter_us = 0.0;
  cfg.channel.delay_std_ns = 0.0;  // no detection-delay slope: the product phase is exactly two-way
  LoopbackAirConfig cb = cfg;
  cb.self = 1;
  UdpLoopbackRadio a(cfg, std::make_unique<PlaneWaveLosChannel>(cfg.channel));
  UdpLoopbackRadio b(cb, std::make_unique<PlaneWaveLosChannel>(cb.channel));

  const auto request = BuildRequestMpdu(kA, 4242, 57);
  REQUIRE(a.Inject(request));
  REQUIRE(a.Inject(BuildRequestMpdu(kA, 4243, 61)));  // for someone else: overheard, no reply

  std::vector<ConnectorMessage> at_b;
  const int64_t end = wsr::MonotonicNs() + 300'000'000;
  while (at_b.size() < 4 && wsr::MonotonicNs() < end) {
    if (auto m = b.NextUntil(wsr::MonotonicNs() + 10'000'000)) at_b.push_back(*m);
  }
  REQUIRE(at_b.size() == 4);  // 0xC1 + 0xBB per frame
  CHECK(at_b[0].code == kCodeRxMpdu);
  CHECK(at_b[0].body == request);
  REQUIRE(at_b[1].code == kCodeCsi);
  const auto rec = wsr::csi::DecodeRecordBody(at_b[1].body.data(), at_b[1].body.size());
  REQUIRE(rec.record);
  CHECK(rec.record->format == wsr::csi::RecordFormat::kWsr);
  CHECK(rec.record->mac == kA);
  CHECK(rec.record->packet_id == 4242);
  CHECK(rec.record->nrx == 3);
  CHECK(wsr::csi::DecodeRecordBody(at_b[3].body.data(), at_b[3].body.size()).record->packet_id == 4243);

  // B's kernel replied once (to 4242 only), L + 5 bytes, addr3 = B, same id.
  std::vector<ConnectorMessage> at_a;
  const int64_t end_a = wsr::MonotonicNs() + 300'000'000;
  while (at_a.size() < 2 && wsr::MonotonicNs() < end_a) {
    b.NextUntil(wsr::MonotonicNs() + 1'000'000);  // lets B's pending reply go out
    if (auto m = a.NextUntil(wsr::MonotonicNs() + 1'000'000)) at_a.push_back(*m);
  }
  REQUIRE(at_a.size() == 2);
  CHECK(at_a[0].body == BuildReplyMpdu(request.data(), request.size(), kB));
  const auto fwd = wsr::csi::DecodeRecordBody(at_a[1].body.data(), at_a[1].body.size());
  CHECK(fwd.record->mac == kB);
  CHECK(fwd.record->packet_id == 4242);
  CHECK(b.air_stats().kernel_replies == 1);

  // Reciprocity and CFO cancellation: forward × reverse has the two-way phase −4πf·d/c, d = 5 m,
  // whatever φ was (noise at 30 dB SNR: a few degrees).
  const auto& f = *fwd.record;
  const auto& r = *rec.record;
  for (int s = 0; s < 30; ++s) {
    const std::complex<double> p = f.Raw(s, 0, 0) * r.Raw(s, 0, 0);
    const double fs = wsr::ChannelCentreHz(108) + wsr::SubcarrierOffsetHz(s);
    const double expected = -4.0 * wsr::kPi * fs * 5.0 / wsr::kSpeedOfLightMps;
    const double diff = std::remainder(std::arg(p) - expected, 2.0 * wsr::kPi);
    CHECK(std::abs(diff) < 0.25);
  }
}

namespace {
// A sink that checks, at every injection, that the id on air is covered by the state file.
class CheckingSink : public FrameSink {
 public:
  explicit CheckingSink(std::string path) : path_(std::move(path)) {}
  bool Inject(const std::vector<uint8_t>& frame) override {
    const auto v = ParseMpdu(frame.data(), frame.size());
    ids.push_back(v->packet_id);
    lengths.push_back(frame.size());
    covered = covered && v->packet_id < PacketIdStateFile(path_).Load();
    return true;
  }
  std::string Describe() const override { return "checking sink"; }
  std::vector<uint32_t> ids;
  std::vector<std::size_t> lengths;
  bool covered = true;

 private:
  std::string path_;
};
}  // namespace

TEST_CASE("requester runner: guardrails, ids persisted before use, slot token") {
  const std::string dir = TempDir();
  const std::string state = dir + "/ids.state";
  SchedulerConfig cfg;
  cfg.own_mac = kA;
  cfg.neighbours = {{"b", kB, 57}, {"c", {0, 0x16, 0xea, 0, 0, 0x0c}, 61}};
  cfg.slot_period_ns = 1'000'000;
  cfg.id_block = 10;

  SchedulerConfig bad = cfg;
  bad.neighbours[1].request_length = 57;
  CheckingSink sink(state);
  try {
    RequesterRunner r(bad, 59, PacketIdStateFile(state), &sink, 0);
    FAIL("duplicate length accepted");
  } catch (const CaptureSetupError& e) {
    CHECK(std::string(e.what()).find("already used by 'b'") != std::string::npos);
  }
  CHECK_THROWS_AS(RequesterRunner(cfg, 61, PacketIdStateFile(state), &sink, 0), CaptureSetupError);

  {
    RequesterRunner r(cfg, 59, PacketIdStateFile(state), &sink, 0);
    for (int64_t t = 0; t < 25'000'000; t += 500'000) r.Tick(t, t);
    CHECK(r.scheduler().sent() == 25);
    r.SetEnabled(false);  // another requester holds the channel
    for (int64_t t = 25'000'000; t < 35'000'000; t += 500'000) CHECK_FALSE(r.Tick(t, t));
    r.SetEnabled(true);
    auto s = r.Tick(35'000'000, 0);
    REQUIRE(s);
    CHECK(s->packet_id == 27);
    CHECK(r.scheduler().skipped_slots() == 10);  // the slots without the token
  }
  CHECK(sink.covered);
  CHECK(sink.ids.front() == 2);
  CHECK(sink.lengths[0] == 57);
  CHECK(sink.lengths[1] == 61);
  // Restart: the new process continues past everything the old one could have used.
  RequesterRunner again(cfg, 59, PacketIdStateFile(state), &sink, 0);
  const auto s = again.Tick(0, 0);
  REQUIRE(s);
  CHECK(s->packet_id > sink.ids[sink.ids.size() - 2]);
  CHECK(s->packet_id == 32);  // 26 ids used of the blocks [2,12) [12,22) [22,32): resume at 32
}

TEST_CASE("loopback radio: frames sent to a robot whose port nobody has bound are counted, and sending goes on") {
  // Port + 1 is never bound (B's process "not up yet"): the kernel answers ICMP port unreachable,
  // which IP_RECVERR turns into a counter instead of a silent loss. Then B comes up: delivered.
  const int port = wsr::test::FreeUdpPortBlock(4, 3);
  LoopbackAirConfig cfg;
  cfg.robots = {{"A", kA, 59, static_cast<uint16_t>(port), {}, 0},
                {"B", kB, 57, static_cast<uint16_t>(port + 1), {}, 0}};
  cfg.t0_realtime_ns = 0;
  UdpLoopbackRadio a(cfg, std::make_unique<PlaneWaveLosChannel>(cfg.channel));
  for (uint32_t id = 10; id < 15; ++id) {
    REQUIRE(a.Inject(BuildRequestMpdu(kA, id, 57)));
    a.NextUntil(wsr::MonotonicNs() + 5'000'000);  // reads the error queue
  }
  CHECK(a.air_stats().unreachable == 5);
  CHECK(a.air_stats().send_failures == 0);
  LoopbackAirConfig cb = cfg;
  cb.self = 1;
  UdpLoopbackRadio b(cb, std::make_unique<PlaneWaveLosChannel>(cb.channel));
  REQUIRE(a.Inject(BuildRequestMpdu(kA, 20, 57)));
  int csi = 0;
  for (int i = 0; i < 20 && csi == 0; ++i) {
    while (auto m = b.NextUntil(wsr::MonotonicNs() + 5'000'000)) {
      if (m->code == kCodeCsi) ++csi;
    }
  }
  CHECK(csi == 1);
  CHECK(a.air_stats().unreachable == 5);
  CHECK(a.air_stats().frames_sent == 6);
}

TEST_CASE("loopback radio: a backlog drained at once is delivered in arrival order") {
  // A receiver that was descheduled finds hundreds of frames in its socket and gives them all the
  // same reception instant; without jitter they must still come out in the order they were sent
  // (the heap of pending deliveries alone would scramble them, and pairing by id with them).
  const int port = wsr::test::FreeUdpPortBlock(4, 5);
  LoopbackAirConfig cfg;
  cfg.robots = {{"A", kA, 59, static_cast<uint16_t>(port), {}, 0},
                {"B", kB, 0, static_cast<uint16_t>(port + 1), {}, 0}};  // B never replies
  cfg.t0_realtime_ns = 0;
  LoopbackAirConfig cb = cfg;
  cb.self = 1;
  UdpLoopbackRadio a(cfg, std::make_unique<PlaneWaveLosChannel>(cfg.channel));
  UdpLoopbackRadio b(cb, std::make_unique<PlaneWaveLosChannel>(cb.channel));
  for (uint32_t id = 100; id < 400; ++id) REQUIRE(a.Inject(BuildRequestMpdu(kA, id, 57)));
  std::vector<uint32_t> ids;
  const int64_t end = wsr::MonotonicNs() + 500'000'000;
  while (ids.size() < 300 && wsr::MonotonicNs() < end) {
    if (auto m = b.NextUntil(wsr::MonotonicNs() + 10'000'000)) {
      if (m->code == kCodeRxMpdu) {
        const auto v = ParseMpdu(m->body.data(), m->body.size());
        REQUIRE(v);
        ids.push_back(v->packet_id);
      }
    }
  }
  REQUIRE(ids.size() == 300);
  for (std::size_t i = 0; i < ids.size(); ++i) CHECK(ids[i] == 100 + i);
}
