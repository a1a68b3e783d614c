// WindowAssembler (the core's pairing of one robot's streams): when a motion window closes, when each link is released,
// what a link window holds, and the bounds on memory. Time is passed in, so every expectation below
// follows from the frames, poses and clock values the test constructs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <random>
#include <set>

#include "wsr/pairing/window_assembler.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

namespace {

using wsr::pairing::AssemblerOptions;
using wsr::pairing::LinkStatus;
using wsr::pairing::LinkWindow;
using wsr::pairing::StreamEnd;
using wsr::pairing::WindowAssembler;

constexpr int64_t kNsPerS = 1000000000;
constexpr int64_t kWall0 = 1700000000LL * kNsPerS;  // wall clock at the start of each scenario
constexpr double kRobot0 = 100.0;                   // the robot's host clock at id 0
constexpr double kPacketPeriodS = 0.01;             // one packet per link every 10 ms

const wsr::csi::MacAddress kRxMac{0x00, 0x16, 0xEA, 0x00, 0x00, 0x01};
const wsr::csi::MacAddress kTx2Mac{0x00, 0x16, 0xEA, 0x00, 0x00, 0x02};
const wsr::csi::MacAddress kTx3Mac{0x00, 0x16, 0xEA, 0x00, 0x00, 0x03};

int64_t WallNs(double s) { return kWall0 + static_cast<int64_t>(std::llround(s * kNsPerS)); }
double RobotTime(uint32_t id) { return kRobot0 + id * kPacketPeriodS; }
uint32_t IdOf(double t_s) { return static_cast<uint32_t>(std::lround((t_s - kRobot0) / kPacketPeriodS)); }

wsr::pairing::RobotLinks Robot() {
  wsr::pairing::RobotLinks r;
  r.name = "rx";
  r.mac = kRxMac;
  r.neighbours.push_back({"tx2", kTx2Mac});
  r.neighbours.push_back({"tx3", kTx3Mac});
  return r;
}

// A one-chain WSR record: transmitter 'mac', packet 'id', host time RobotTime(id), non-zero I/Q.
wsr::csi::CsiRecord Frame(const wsr::csi::MacAddress& mac, uint32_t id) {
  wsr::csi::CsiRecord r;
  r.format = wsr::csi::RecordFormat::kWsr;
  r.nrx = 1;
  r.ntx = 1;
  r.mac = mac;
  r.packet_id = id;
  const double t = RobotTime(id);
  r.host_time_sec = static_cast<uint32_t>(std::floor(t));
  r.host_time_usec = static_cast<uint32_t>(std::lround((t - std::floor(t)) * 1e6));
  r.iq.assign(60, static_cast<int8_t>(1 + id % 7));
  return r;
}

wsr::trajectory::PoseSample Pose(double t_s, double x_m) {
  wsr::trajectory::PoseSample p;
  p.t_s = t_s;
  p.position_m = Eigen::Vector3d(x_m, 0.0, 0.0);
  return p;
}

// Feeds one link's forward frame (my log) and, optionally, the neighbour's reverse frame of the same id.
struct Feeder {
  WindowAssembler* a;
  void Own(const wsr::csi::MacAddress& from, uint32_t id, int64_t now_ns) {
    a->CountOwnMessage();
    a->AddOwnFrame(Frame(from, id), now_ns);
  }
  void Reverse(const std::string& neighbour, uint32_t id, int64_t now_ns) {
    a->CountNeighbourMessage(neighbour);
    a->AddNeighbourFrame(neighbour, Frame(kRxMac, id), now_ns);
  }
  void PoseAt(double t_s, double x_m, int64_t now_ns) {
    a->CountPoseMessage();
    a->AddPose(Pose(t_s, x_m), now_ns);
  }
};

const LinkWindow* Find(const std::vector<LinkWindow>& v, const std::string& nb) {
  for (const auto& w : v) {
    if (w.neighbour == nb) return &w;
  }
  return nullptr;
}

AssemblerOptions ReplayConfig() {
  AssemblerOptions c;
  c.idle_close_s = 0.5;
  c.settle_s = 0.0;
  c.reverse_wait_s = 2.0;
  c.stale_neighbour_s = 1.0;
  return c;
}

}  // namespace

TEST_CASE("A finite replay's window closes the moment every announced frame and pose has arrived") {
  WindowAssembler a(ReplayConfig(), Robot());
  Feeder f{&a};
  const uint32_t n = 200;
  for (uint32_t id = 1; id <= n; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Own(kTx3Mac, id, now);
    f.Reverse("tx2", id, now);
    f.Reverse("tx3", id, now);
    f.PoseAt(RobotTime(id), 0.001 * id, now);  // 1 mm per packet: moving
  }
  const int64_t last = WallNs(n * kPacketPeriodS);
  // One own frame is still in flight: csi-capture announced 2n + 1, 2n arrived.
  a.SetOwnCsiEnd({true, 2 * n + 1});
  a.SetPoseEnd({true, n});
  CHECK(a.Poll(last).empty());
  CHECK(a.window_open());
  f.Own(kTx2Mac, n + 1, last);  // the last frame (its reverse frame never comes)
  a.SetNeighbourEnd("tx2", {true, n});
  a.SetNeighbourEnd("tx3", {true, n});
  // Same instant: no idle time has passed, so only the counts can have closed the window.
  const auto out = a.Poll(last);
  REQUIRE(out.size() == 2);
  CHECK(a.last_close_reason() == "end of stream");
  CHECK_FALSE(a.window_open());
  const auto* tx2 = Find(out, "tx2");
  const auto* tx3 = Find(out, "tx3");
  REQUIRE(tx2);
  REQUIRE(tx3);
  CHECK(tx2->status == LinkStatus::kOk);
  CHECK(tx3->status == LinkStatus::kOk);
  CHECK(tx2->packets_forward == n + 1);
  CHECK(tx2->packets_reverse == n);
  CHECK(tx2->packets.size() == n);  // id n + 1 has no reverse frame
  CHECK(tx3->packets_forward == n);
  CHECK(tx3->packets.size() == n);
  CHECK(tx2->trajectory.size() == n);
  CHECK(tx2->window_id == 1);
  CHECK(tx2->last_packet_received_ns == last);
  // Every pair is F·R of the same id: both frames carry 1 + id % 7 on I and Q, so the product of
  // (v + jv)(v + jv) is 2jv² on every subcarrier, and its position is the pose of that id.
  for (std::size_t i = 0; i < tx3->packets.size(); ++i) {
    const uint32_t id = IdOf(tx3->packets[i].t_s);
    const double v = 1 + id % 7;
    CHECK(tx3->packets[i].product[0].real() == Approx(0.0).margin(1e-12));
    CHECK(tx3->packets[i].product[29].imag() == Approx(2 * v * v));
    CHECK(tx3->packets[i].position_m.x() == Approx(0.001 * id));
  }
  CHECK(a.stats().windows == 1);
  CHECK(a.stats().links_published == 2);
}

TEST_CASE("A link is released as soon as its reverse stream covers the window, without any wait") {
  WindowAssembler a(ReplayConfig(), Robot());
  Feeder f{&a};
  const uint32_t n = 100;
  for (uint32_t id = 1; id <= n; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Own(kTx3Mac, id, now);
    f.Reverse("tx2", id, now);
    if (id <= n / 2) f.Reverse("tx3", id, now);  // tx3's reverse stream lags by half the window
    f.PoseAt(RobotTime(id), 0.001 * id, now);
  }
  const int64_t last = WallNs(n * kPacketPeriodS);
  a.SetOwnCsiEnd({true, 2 * n});
  a.SetPoseEnd({true, n});
  // Neither neighbour announced an end: tx2 is released by its reverse id reaching the forward one.
  auto out = a.Poll(last);
  REQUIRE(out.size() == 1);
  CHECK(out[0].neighbour == "tx2");
  CHECK(a.last_release_reason() == "reverse caught up");
  CHECK(a.pending_links() == 1);
  CHECK(a.Poll(last + kNsPerS / 10).empty());  // 0.1 s later tx3 still lags: not released yet
  for (uint32_t id = n / 2 + 1; id <= n; ++id) f.Reverse("tx3", id, last + kNsPerS / 10);
  out = a.Poll(last + kNsPerS / 10);
  REQUIRE(out.size() == 1);
  CHECK(out[0].neighbour == "tx3");
  CHECK(out[0].packets.size() == n);
  CHECK(out[0].status == LinkStatus::kOk);
  CHECK(a.pending_links() == 0);
}

TEST_CASE("Poll with max_links hands over one link per call") {
  WindowAssembler a(ReplayConfig(), Robot());
  Feeder f{&a};
  for (uint32_t id = 1; id <= 60; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Own(kTx3Mac, id, now);
    f.Reverse("tx2", id, now);
    f.Reverse("tx3", id, now);
    f.PoseAt(RobotTime(id), 0.001 * id, now);
  }
  a.SetOwnCsiEnd({true, 120});
  a.SetPoseEnd({true, 60});
  const int64_t now = WallNs(0.6);
  std::set<std::string> seen;
  for (int call = 0; call < 2; ++call) {
    const auto out = a.Poll(now, 1);
    REQUIRE(out.size() == 1);
    seen.insert(out[0].neighbour);
  }
  CHECK(seen == std::set<std::string>{"tx2", "tx3"});
  CHECK(a.Poll(now, 1).empty());
}

TEST_CASE("Without end-of-stream marks the window closes after idle_close_s of silence") {
  WindowAssembler a(ReplayConfig(), Robot());
  Feeder f{&a};
  for (uint32_t id = 1; id <= 50; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Own(kTx3Mac, id, now);
    f.Reverse("tx2", id, now);
    f.Reverse("tx3", id, now);
    f.PoseAt(RobotTime(id), 0.001 * id, now);
  }
  const int64_t last = WallNs(0.5);
  REQUIRE(a.NextDeadlineNs().has_value());
  CHECK(*a.NextDeadlineNs() == last + kNsPerS / 2);  // idle_close_s = 0.5 after the last message
  CHECK(a.Poll(last + kNsPerS * 4 / 10).empty());
  const auto out = a.Poll(last + kNsPerS / 2);
  CHECK(out.size() == 2);
  CHECK(a.last_close_reason() == "idle");
  CHECK_FALSE(a.NextDeadlineNs().has_value());  // nothing open, nothing pending: wait for messages
}

TEST_CASE("A silence before the robot moved closes nothing: the window goes on into the motion") {
  // A replay whose streams stall in the initial wait (seen under heavy load): ids 1..30 with the robot
  // still, then 1.5 s of nothing (3 x idle_close_s), then ids 31..80 driving 1 mm per packet.
  WindowAssembler a(ReplayConfig(), Robot());
  Feeder f{&a};
  for (uint32_t id = 1; id <= 30; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), 0.0, now);
  }
  CHECK_FALSE(a.NextDeadlineNs().has_value());  // no idle deadline to wake up for
  CHECK(a.Poll(WallNs(0.3 + 1.5)).empty());
  const double resume_s = 1.8;
  for (uint32_t id = 31; id <= 80; ++id) {
    const int64_t now = WallNs(resume_s + (id - 30) * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), 0.001 * (id - 30), now);
  }
  const int64_t last = WallNs(resume_s + 0.5);
  REQUIRE(a.NextDeadlineNs().has_value());
  CHECK(*a.NextDeadlineNs() == last + kNsPerS / 2);  // once moved, the idle rule is armed again
  const auto out = a.Poll(last + kNsPerS / 2);
  REQUIRE(Find(out, "tx2"));
  CHECK(a.last_close_reason() == "idle");
  const LinkWindow& w = *Find(out, "tx2");
  CHECK(w.window_id == 1);        // one window, not a still one and then the motion
  CHECK(w.packets.size() == 80);  // every packet of the replay, the still start included
  CHECK(w.trajectory.size() == 80);
  // And the bearing pipeline sees the motion (before the fix the first window was ids 1..30: NO_MOTION).
  wsr::pipeline::BearingConfig config;
  const auto aperture = wsr::pipeline::BuildApertureFromPairs(w.packets, w.trajectory, config);
  CHECK(aperture.status != wsr::pipeline::BearingStatus::kNoMotion);
}

TEST_CASE("A live robot's window closes settle_s after it stops, not while it moves slowly") {
  AssemblerOptions c = ReplayConfig();
  c.settle_s = 0.3;
  c.idle_close_s = 10.0;
  c.motion_threshold_m = 0.006;
  WindowAssembler a(c, Robot());
  Feeder f{&a};
  // Poses at 100 Hz (one per packet id). Still for 0.4 s (a window opens only after settle_s of
  // stillness), then 1 mm per pose for 1 s: every step is below the 6 mm threshold, the motion as a whole
  // is 0.1 m. Then the robot stands still at x = 0.1 m.
  const uint32_t still = 40, moving = 100, total = 240;
  std::optional<double> closed_at_s;
  std::vector<LinkWindow> out;
  for (uint32_t id = 1; id <= total && !closed_at_s; ++id) {
    const double t = id * kPacketPeriodS;
    const int64_t now = WallNs(t);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), 0.001 * std::clamp<int>(static_cast<int>(id) - static_cast<int>(still), 0, moving), now);
    out = a.Poll(now);
    if (a.stats().windows > 0) closed_at_s = t;
  }
  REQUIRE(closed_at_s.has_value());
  CHECK(a.last_close_reason() == "settled");
  CHECK(a.stats().partial_motion_discarded == 0);  // the motion started after the robot was seen still
  // Stillness is judged on the mean of the last 5 poses, which reaches the stop position 4 poses (40 ms)
  // after the stop at t = 1.4 s. The still anchor moves on the last such mean more than 6 mm from the
  // previous anchor; at 1 mm per pose that is within 7 poses (70 ms) before it. The window closes on the
  // first Poll at least settle_s after that: t ∈ [1.4 − 0.07 + 0.3, 1.4 + 0.04 + 0.3 + one pose period].
  CHECK(*closed_at_s >= 1.4 - 0.07 + 0.3 - 1e-9);
  CHECK(*closed_at_s <= 1.4 + 0.04 + 0.3 + kPacketPeriodS + 1e-9);
  const auto* tx2 = Find(out, "tx2");
  REQUIRE(tx2);
  const uint32_t last_id = static_cast<uint32_t>(std::lround(*closed_at_s / kPacketPeriodS));
  CHECK(tx2->packets.size() == last_id);
  CHECK(tx2->trajectory.size() == last_id);
}

TEST_CASE("A neighbour that sends nothing is reported as stopped and the other link is unaffected") {
  WindowAssembler a(ReplayConfig(), Robot());
  Feeder f{&a};
  const uint32_t n = 100;
  for (uint32_t id = 1; id <= n; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Own(kTx3Mac, id, now);    // tx3's frames reach me ...
    f.Reverse("tx2", id, now);  // ... but its own CSI stream (my frames in its log) never arrives
    f.PoseAt(RobotTime(id), 0.001 * id, now);
  }
  const int64_t last = WallNs(n * kPacketPeriodS);
  a.SetOwnCsiEnd({true, 2 * n});
  a.SetPoseEnd({true, n});
  a.SetNeighbourEnd("tx2", {true, n});
  auto out = a.Poll(last);
  REQUIRE(out.size() == 1);
  CHECK(out[0].neighbour == "tx2");
  CHECK(out[0].status == LinkStatus::kOk);
  CHECK(out[0].packets.size() == n);
  // tx3 is released min(reverse_wait_s, idle_close_s) = 0.5 s after the close, not before.
  REQUIRE(a.NextDeadlineNs().has_value());
  CHECK(*a.NextDeadlineNs() == last + kNsPerS / 2);
  CHECK(a.Poll(last + kNsPerS * 4 / 10).empty());
  out = a.Poll(last + kNsPerS / 2);
  REQUIRE(out.size() == 1);
  CHECK(out[0].neighbour == "tx3");
  CHECK(a.last_release_reason() == "neighbour silent");
  CHECK(out[0].status == LinkStatus::kNeighbourStreamStopped);
  CHECK(out[0].status_message.find("never received") != std::string::npos);
  CHECK(out[0].packets_forward == n);
  CHECK(out[0].packets.empty());
}

TEST_CASE("A neighbour absent from my own CSI gets NO_FORWARD_PACKETS") {
  WindowAssembler a(ReplayConfig(), Robot());
  Feeder f{&a};
  for (uint32_t id = 1; id <= 80; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);  // nothing from tx3
    f.Reverse("tx2", id, now);
    f.Reverse("tx3", id, now);
    f.PoseAt(RobotTime(id), 0.001 * id, now);
  }
  a.SetOwnCsiEnd({true, 80});
  a.SetPoseEnd({true, 80});
  const auto out = a.Poll(WallNs(0.8));
  REQUIRE(out.size() == 2);
  CHECK(Find(out, "tx2")->status == LinkStatus::kOk);
  CHECK(Find(out, "tx3")->status == LinkStatus::kNoForwardPackets);
  CHECK(Find(out, "tx3")->packets_forward == 0);
}

TEST_CASE("Buffer caps bound memory, keep the newest entries and count what they drop") {
  AssemblerOptions c = ReplayConfig();
  c.max_frames_per_stream = 100;
  c.max_poses = 40;
  WindowAssembler a(c, Robot());
  Feeder f{&a};
  const uint32_t n = 150;
  for (uint32_t id = 1; id <= n; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    if (id > n - 60) f.PoseAt(RobotTime(id), 0.001 * id, now);  // 60 poses for a cap of 40
  }
  // Dropped: 50 own frames, 50 reverse frames, 20 poses.
  CHECK(a.stats().overflow == 50 + 50 + 20);
  a.SetOwnCsiEnd({true, n});
  a.SetPoseEnd({true, 60});
  const auto out = a.Poll(WallNs(n * kPacketPeriodS));
  const auto* tx2 = Find(out, "tx2");
  REQUIRE(tx2);
  CHECK(tx2->packets_forward == 100);
  CHECK(tx2->packets_reverse == 100);
  CHECK(tx2->trajectory.size() == 40);
  CHECK(tx2->trajectory.front().t_s == Approx(RobotTime(n - 39)));
  // The pairs are the newest 100 ids (51..150).
  std::set<uint32_t> ids;
  for (const auto& p : tx2->packets) ids.insert(IdOf(p.t_s));
  CHECK(ids.size() == 100);
  CHECK(*ids.begin() == 51);
  CHECK(*ids.rbegin() == n);
}

TEST_CASE("Frames after a close go to the next window, used-up and late reverse frames are never reused") {
  WindowAssembler a(ReplayConfig(), Robot());
  Feeder f{&a};
  // Window 1: ids 1..50. Window 2: ids 51..100, one second later.
  for (uint32_t id = 1; id <= 50; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), 0.001 * id, now);
  }
  // tx2 runs ahead: its reverse frames of ids 51..55 arrive before window 1 closes.
  for (uint32_t id = 51; id <= 55; ++id) f.Reverse("tx2", id, WallNs(0.5));
  auto out = a.Poll(WallNs(0.5 + 0.5));  // idle close
  REQUIRE(Find(out, "tx2"));
  const auto w1 = *Find(out, "tx2");
  CHECK(w1.window_id == 1);
  CHECK(w1.packets.size() == 50);
  for (const auto& p : w1.packets) CHECK(IdOf(p.t_s) <= 50);

  const double t2 = 1.5;             // window 2 starts here on the wall clock
  f.Reverse("tx2", 30, WallNs(t2));  // a late duplicate of a frame window 1 already used
  for (uint32_t id = 51; id <= 100; ++id) {
    const int64_t now = WallNs(t2 + (id - 50) * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    if (id > 55) f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), 0.001 * id, now);
  }
  out = a.Poll(WallNs(t2 + 0.5 + 0.5));
  const auto* w2 = Find(out, "tx2");
  REQUIRE(w2);
  CHECK(w2->window_id == 2);
  CHECK(w2->packets_forward == 50);
  CHECK(w2->packets_reverse == 50);  // ids 51..100: the early five kept, the late id 30 dropped
  CHECK(w2->packets.size() == 50);
  for (const auto& p : w2->packets) {
    CHECK(IdOf(p.t_s) >= 51);
    CHECK(IdOf(p.t_s) <= 100);
  }
  CHECK(a.stats().stale_reverse == 1);
  CHECK(w2->trajectory.size() == 50);  // window 1's poses are not carried over
  CHECK(w2->trajectory.front().t_s == Approx(RobotTime(51)));
}

TEST_CASE("A robot that never moves closes no live window and its buffers stay bounded") {
  AssemblerOptions c = ReplayConfig();
  c.settle_s = 0.3;
  c.idle_close_s = 0.5;
  c.pre_motion_keep_s = 1.0;
  WindowAssembler a(c, Robot());
  Feeder f{&a};
  // 10 s at 100 Hz: CSI, reverse frames and a static pose source, all live (no end marks).
  const uint32_t n = 1000;
  for (uint32_t id = 1; id <= n; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), 0.5, now);
    CHECK(a.Poll(now).empty());
  }
  CHECK(a.stats().windows == 0);
  CHECK(a.stats().overflow == 0);
  // Without motion the aoa-engine has no window: a request is answered NO_WINDOW at its deadline.
  // Memory: only the last pre_motion_keep_s (1 s = 100 frames and poses) of own data, and reverse
  // frames of the last pre_motion_keep_s + reverse_wait_s (3 s = 300), are kept; the rest is trimmed.
  // Own: 1000 − 100, poses: 1000 − 100, reverse: 1000 − 300, each ±2 for the boundary samples.
  const double trimmed = static_cast<double>(a.stats().pre_motion_trimmed);
  CHECK(trimmed >= (900 + 900 + 700) - 6);
  CHECK(trimmed <= (900 + 900 + 700) + 6);

  // Now it moves (1 mm per pose for 1 s) and stops: the window holds the kept still second plus the
  // motion and the settle time, not the 10 s of standing still.
  std::vector<LinkWindow> out;
  uint32_t id = n;
  while (a.stats().windows == 0 && id < n + 300) {
    ++id;
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), 0.5 + 0.001 * std::min<uint32_t>(id - n, 100), now);
    out = a.Poll(now);
  }
  REQUIRE(a.stats().windows == 1);
  const auto* tx2 = Find(out, "tx2");
  REQUIRE(tx2);
  CHECK(tx2->status == LinkStatus::kOk);
  // Trimming stops with the first pose more than 6 mm from the still position (id n + 7, or n + 6 by
  // rounding); the last trim kept the ids of the second before it (≥ n + 6 − 100). So the window's
  // forward frames are ids n − 94 .. id (±1 for that rounding and the boundary sample).
  CHECK(tx2->packets_forward >= (id - n) + 95 - 2);
  CHECK(tx2->packets_forward <= (id - n) + 95 + 2);
}

TEST_CASE("A live window waits for its own CSI when the CSI lags the poses: the motion's frames are all in") {
  AssemblerOptions c = ReplayConfig();
  c.settle_s = 0.3;
  c.idle_close_s = 1.0;
  WindowAssembler a(c, Robot());
  Feeder f{&a};
  // Poses at 100 Hz arrive on time; the robot's own CSI (one tx2 frame per pose period, host time =
  // robot time) arrives 2 s late, as from a csi-capture behind on a loaded host. Still 2.5 s, then 1 mm
  // per pose for 1 s (ids 251..350), then still. The poses say "settled" about 0.34 s after the stop
  // (id ≈ 384), when the frames delivered reach id ≈ 184: closing on the poses would keep none of the
  // motion's frames. The window must wait for a frame stamped after the stop (id 354, the stop's 5-pose
  // mean), which arrives at id 554.
  const uint32_t lag = 200;  // pose periods
  std::optional<uint32_t> closed_at;
  std::vector<LinkWindow> out;
  for (uint32_t id = 1; id <= 900 && !closed_at; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.PoseAt(RobotTime(id), 0.001 * std::clamp<int>(static_cast<int>(id) - 250, 0, 100), now);
    if (id > lag) f.Own(kTx2Mac, id - lag, now);
    f.Reverse("tx2", id, now);
    out = a.Poll(now);
    if (a.stats().windows > 0) closed_at = id;
  }
  REQUIRE(closed_at.has_value());
  CHECK(a.last_close_reason() == "settled");
  CHECK(*closed_at >= 350 + lag);
  CHECK(*closed_at <= 354 + lag + 1);
  const auto* tx2 = Find(out, "tx2");
  REQUIRE(tx2);
  CHECK(tx2->status == LinkStatus::kOk);
  // Every frame of the motion (ids 251..350) is in the window.
  CHECK(tx2->packets_forward >= 100);
  CHECK(tx2->packets.size() >= 100);
}

TEST_CASE("A still robot's sensor noise is not motion: ten minutes of T265-like jitter close no window") {
  AssemblerOptions c = ReplayConfig();
  c.settle_s = 1.0;
  c.idle_close_s = 1.0;
  WindowAssembler a(c, Robot());
  Feeder f{&a};
  // A robot that waits its turn to drive, its pose source a T265 with 1 mm of white noise per axis at
  // 100 Hz. Two raw samples differ by σ = 1.41 mm per axis, so the 6 mm threshold is 4.24 σ: P = 2.2e-5
  // per axis, 6.7e-5 per sample against the window's first sample: over 60 000 samples the first such
  // crossing is all but certain, and it closed a window as settled with a robot that never moved (this
  // seed did so on single samples). Means of 5 differ by σ = 0.63 mm: 9.5 σ, never.
  std::mt19937_64 rng(16);
  std::normal_distribution<double> noise_m(0.0, 0.001);
  const auto jitter = [&] { return Eigen::Vector3d(noise_m(rng), noise_m(rng), noise_m(rng)); };
  const uint32_t n = 60000;
  for (uint32_t id = 1; id <= n; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    if (id % 10 == 0) f.Own(kTx2Mac, id, now);  // another robot's requests keep its stream alive
    a.CountPoseMessage();
    wsr::trajectory::PoseSample p = Pose(RobotTime(id), 0.5);
    p.position_m += jitter();
    a.AddPose(p, now);
    a.Poll(now);
  }
  CHECK(a.stats().windows == 0);
  // Its own drive then closes one window, as settled.
  uint32_t id = n;
  while (a.stats().windows == 0 && id < n + 400) {
    ++id;
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    a.CountPoseMessage();
    wsr::trajectory::PoseSample p = Pose(RobotTime(id), 0.5 + 0.001 * std::min<uint32_t>(id - n, 100));
    p.position_m += jitter();
    a.AddPose(p, now);
    a.Poll(now);
  }
  CHECK(a.stats().windows == 1);
  CHECK(a.last_close_reason() == "settled");
}

TEST_CASE("A finite replay without motion closes at its end and the engine's aperture says NO_MOTION") {
  WindowAssembler a(ReplayConfig(), Robot());
  Feeder f{&a};
  for (uint32_t id = 1; id <= 100; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), 0.5, now);
  }
  a.SetOwnCsiEnd({true, 100});
  a.SetPoseEnd({true, 100});
  const auto out = a.Poll(WallNs(1.0));
  const auto* tx2 = Find(out, "tx2");
  REQUIRE(tx2);
  CHECK(tx2->packets.size() == 100);
  // What the aoa-engine does with it (BuildApertureFromPairs, the same core call).
  const wsr::pipeline::LinkAperture ap =
      wsr::pipeline::BuildApertureFromPairs(tx2->packets, tx2->trajectory, wsr::pipeline::BearingConfig{});
  CHECK(ap.status == wsr::pipeline::BearingStatus::kNoMotion);
}

TEST_CASE("A restarted pairing-service numbers its windows above every id its previous run used") {
  // Ids are whole seconds since 2020-01-01 at the service's start, then +1 per window; a window takes
  // at least seconds of motion, so a run that started at S and closed k windows before a restart at
  // S + d (d ≥ k seconds later) used ids S..S+k-1 < S + d.
  const int64_t start_ns = WallNs(0.0);  // 2023-11-14T22:13:20Z
  const uint32_t first = wsr::pairing::FirstWindowIdAt(start_ns);
  CHECK(first == 1700000000u - 1577836800u);
  CHECK(wsr::pairing::FirstWindowIdAt(start_ns + 3 * kNsPerS) == first + 3);
  CHECK(wsr::pairing::FirstWindowIdAt(0) == 1u);  // a clock before 2020 still gives a valid id

  // Both runs see the same one-window replay; the second starts 10 s later.
  std::vector<uint32_t> ids;
  for (const int64_t run_start_ns : {start_ns, start_ns + 10 * kNsPerS}) {
    WindowAssembler a(ReplayConfig(), Robot(), wsr::pairing::FirstWindowIdAt(run_start_ns));
    Feeder f{&a};
    for (uint32_t id = 1; id <= 60; ++id) {
      const int64_t now = run_start_ns + static_cast<int64_t>(id) * 10000000;
      f.Own(kTx2Mac, id, now);
      f.Reverse("tx2", id, now);
      f.PoseAt(RobotTime(id), 0.001 * id, now);
    }
    const auto out = a.Poll(run_start_ns + 2 * kNsPerS);  // idle close
    const auto* w = Find(out, "tx2");
    REQUIRE(w);
    ids.push_back(w->window_id);
  }
  REQUIRE(ids.size() == 2);
  CHECK(ids[0] == first);
  CHECK(ids[1] == first + 10);  // not 1 again: the engine and the localizer see a new window
}

TEST_CASE("A live robot already moving when the service starts gives no window until it was seen still") {
  // A pairing-service (re)started mid-motion never saw that motion's start: publishing the tail as an
  // OK window would give a bearing from a fraction of the aperture. Moving from the first pose for 1 s
  // (1 mm per pose), still for 0.5 s, a second 1 s motion back, then still: one window, the second motion's.
  AssemblerOptions c = ReplayConfig();
  c.settle_s = 0.3;
  c.idle_close_s = 10.0;
  WindowAssembler a(c, Robot());
  Feeder f{&a};
  auto x_at = [](uint32_t id) {  // id 1..100 moving out, 101..150 still, 151..250 back, then still
    if (id <= 100) return 0.001 * id;
    if (id <= 150) return 0.1;
    if (id <= 250) return 0.1 - 0.001 * (id - 150);
    return 0.0;
  };
  std::vector<LinkWindow> windows;
  for (uint32_t id = 1; id <= 320; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), x_at(id), now);
    for (auto& w : a.Poll(now)) {
      if (w.neighbour == "tx2") windows.push_back(w);
    }
  }
  REQUIRE(windows.size() == 1);
  CHECK(a.stats().windows == 1);
  const LinkWindow& w = windows.front();
  // The window starts where the robot stood still (x = 0.1 m, from about id 100), never inside the
  // first motion, and holds the whole second motion (ids 151..250).
  REQUIRE_FALSE(w.trajectory.empty());
  CHECK(w.trajectory.front().position_m.x() == Approx(0.1).margin(0.0065));
  CHECK(w.trajectory.back().position_m.x() == Approx(0.0).margin(1e-12));
  std::set<uint32_t> ids;
  for (const auto& p : w.packets) ids.insert(IdOf(p.t_s));
  CHECK(*ids.begin() >= 94);  // the anchor of the still period is at most 6 poses before id 100
  for (uint32_t id = 151; id <= 250; ++id) CHECK(ids.count(id) == 1);
  CHECK(a.stats().partial_motion_discarded > 0);
}

TEST_CASE("Moving again after a stop gives one window with the whole motion, even with odometry drift") {
  AssemblerOptions c = ReplayConfig();
  c.settle_s = 0.3;
  c.idle_close_s = 10.0;
  c.motion_threshold_m = 0.006;
  WindowAssembler a(c, Robot());
  Feeder f{&a};
  // 100 Hz poses. Still at x = 0 until 0.4 s; 1 mm per pose to x = 0.1 m (1.4 s); still until 1.7 s (the
  // first window closes settle_s after the stop); then the pose drifts back 4 mm while the robot stands
  // (visual odometry does), below the 6 mm threshold, until 4.0 s; then 1 mm per pose for 1 s and still
  // until 7.0 s. The drift puts the still reference (the first pose after the first window, 0.1 m) and
  // the oldest pose kept before the motion (~0.0965 m) apart, so the second motion leaves the latter 3 mm
  // before the former. Both must agree that the robot moves: one window per motion, the second from
  // before its start to settle_s after its stop.
  const auto x_at = [](uint32_t id) {
    if (id <= 40) return 0.0;
    if (id <= 140) return 0.001 * (id - 40);
    if (id <= 170) return 0.1;
    if (id <= 400) return 0.1 - 0.004 * (id - 170) / 230.0;
    if (id <= 500) return 0.096 + 0.001 * (id - 400);
    return 0.196;
  };
  std::vector<LinkWindow> tx2_windows;
  for (uint32_t id = 1; id <= 700; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), x_at(id), now);
    const auto out = a.Poll(now);
    // Each Poll releases the links whose reverse frames are complete (tx2 at once, the silent tx3 later).
    if (const auto* tx2 = Find(out, "tx2")) tx2_windows.push_back(*tx2);
  }
  CHECK(a.stats().windows == 2);
  REQUIRE(tx2_windows.size() == 2);
  const LinkWindow* second = &tx2_windows[1];
  REQUIRE_FALSE(second->trajectory.empty());
  // It starts before the motion (pre_motion_keep_s of still data) and ends settle_s after the stop at 5.0 s,
  // counted from the last anchor move, within 7 poses (70 ms) of the stop at 1 mm per pose.
  CHECK(second->trajectory.front().t_s <= RobotTime(400));
  CHECK(second->trajectory.back().t_s >= RobotTime(500) - 0.07 + c.settle_s - 1e-9);
  CHECK(second->trajectory.back().position_m.x() == Approx(0.196));
}

TEST_CASE("A pause delivered as a backlog still ends the window: settle_s is measured in the poses' time") {
  AssemblerOptions c = ReplayConfig();
  c.settle_s = 0.3;
  c.idle_close_s = 10.0;
  c.motion_threshold_m = 0.006;
  WindowAssembler a(c, Robot());
  Feeder f{&a};
  // Pose time: still 0.4 s, 1 mm per pose for 1 s, still 0.5 s, 1 mm per pose for 1 s, still 1 s. Every
  // message arrives 5x faster than it was recorded (a service catching up): the 0.5 s pause arrives in
  // 0.1 s. It is longer than settle_s where it happened, so the two motions are two windows.
  const auto x_at = [](uint32_t id) {
    if (id <= 40) return 0.0;
    if (id <= 140) return 0.001 * (id - 40);
    if (id <= 190) return 0.1;
    if (id <= 290) return 0.1 + 0.001 * (id - 190);
    return 0.2;
  };
  for (uint32_t id = 1; id <= 390; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS / 5.0);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), x_at(id), now);
    a.Poll(now);
  }
  CHECK(a.stats().windows == 2);
  CHECK(a.last_close_reason() == "settled");
}

// ---- parts: a window's pairs sent while it is open ----------------------------------------------------

namespace {

using wsr::pairing::LinkWindowKind;

bool SameBits(const wsr::pipeline::PairedPacket& a, const wsr::pipeline::PairedPacket& b) {
  return std::memcmp(&a.t_s, &b.t_s, sizeof a.t_s) == 0 &&
         std::memcmp(a.product.data(), b.product.data(), sizeof a.product) == 0 &&
         std::memcmp(a.position_m.data(), b.position_m.data(), 3 * sizeof(double)) == 0;
}

void CheckSamePairsOf(const LinkWindow& a, const LinkWindow& b) {
  REQUIRE(a.packets.size() == b.packets.size());
  for (std::size_t i = 0; i < a.packets.size(); ++i) {
    if (!SameBits(a.packets[i], b.packets[i])) FAIL_CHECK("pair " << i << " differs");
  }
}

// DriveTwoWindows: how many ids tx3's reverse frames lag behind.
constexpr uint32_t kLag = 40;

// Every link window of a run, with what the assembler had been given when Poll returned it.
struct Returned {
  LinkWindow w;
  std::map<std::string, uint32_t> reverse_high;  // highest reverse id fed per neighbour
  double first_pose_t_s = 0.0;                   // the open window's first and latest pose
  double latest_pose_t_s = 0.0;
};

// Two motion windows of a replay with tx2 and tx3, polled every 10 ms (wall clock = the packets' pace).
// Window A: ids 1..300, window B: ids 301..600, each still for 30 poses and then driving 1 mm per pose.
// tx2's reverse frames arrive with the forward ones; tx3's run 40 ids behind, so part of each window's
// reverse stream arrives after its close (A's while B is open, B's after B closed).
std::vector<Returned> DriveTwoWindows(double part_interval_s) {
  AssemblerOptions c = ReplayConfig();
  c.part_interval_s = part_interval_s;
  WindowAssembler a(c, Robot(), 7);
  Feeder f{&a};
  std::vector<Returned> out;
  std::map<std::string, uint32_t> high;
  double first_t = 0.0, latest_t = 0.0;
  const auto poll = [&](int64_t now) {
    for (LinkWindow& w : a.Poll(now)) out.push_back({std::move(w), high, first_t, latest_t});
  };
  const auto tx3_reverse = [&](uint32_t id, int64_t now) {
    f.Reverse("tx3", id, now);
    high["tx3"] = id;
  };
  double wall0_s = 0.0;
  for (uint32_t first : {1u, 301u}) {
    first_t = RobotTime(first);
    int64_t now = 0;
    for (uint32_t id = first; id < first + 300; ++id) {
      now = WallNs(wall0_s + (id - first + 1) * kPacketPeriodS);
      f.Own(kTx2Mac, id, now);
      f.Own(kTx3Mac, id, now);
      f.Reverse("tx2", id, now);
      high["tx2"] = id;
      if (id > kLag) tx3_reverse(id - kLag, now);
      const double start_m = first == 1 ? 0.0 : 0.269;  // B starts where A stopped
      const double x_m = start_m + 0.001 * std::max<int>(0, static_cast<int>(id - first) - 30);
      f.PoseAt(RobotTime(id), x_m, now);
      latest_t = RobotTime(id);
      poll(now);
    }
    now += kNsPerS / 2;
    poll(now);  // idle close: tx2 is released at once, tx3 waits for its reverse stream
    wall0_s = (now - kWall0) / 1e9 + 0.1;
  }
  for (uint32_t id = 600 - kLag + 1; id <= 600; ++id) tx3_reverse(id, WallNs(wall0_s));
  poll(WallNs(wall0_s));
  return out;
}

}  // namespace

TEST_CASE(
    "Parts carry, bit for bit, pairs of the complete window, the window sent without parts, and their "
    "close joined to them is that window") {
  const std::vector<Returned> whole = DriveTwoWindows(0.0);
  const std::vector<Returned> parted = DriveTwoWindows(0.1);
  REQUIRE(whole.size() == 4);  // 2 windows x 2 links
  std::size_t parts_seen = 0;
  for (const Returned& ref : whole) {
    const LinkWindow& c = ref.w;
    INFO(c.neighbour << " window " << c.window_id);
    CHECK(c.kind == LinkWindowKind::kComplete);
    CHECK(c.status == LinkStatus::kOk);
    CHECK(c.packets.size() == 300);
    std::vector<wsr::pipeline::PairedPacket> joined;
    std::vector<wsr::trajectory::PoseSample> poses;
    const LinkWindow* close = nullptr;    // kClose: what the parts did not have
    const LinkWindow* release = nullptr;  // kComplete, after it
    uint32_t next_index = 0;
    for (const Returned& r : parted) {
      if (r.w.neighbour != c.neighbour || r.w.window_id != c.window_id) continue;
      REQUIRE(release == nullptr);  // nothing of a window after its whole window
      if (r.w.kind == LinkWindowKind::kComplete) {
        release = &r.w;
      } else if (r.w.kind == LinkWindowKind::kClose) {
        REQUIRE(close == nullptr);
        close = &r.w;
      } else {
        REQUIRE(r.w.kind == LinkWindowKind::kPart);
        REQUIRE(close == nullptr);  // no part after the close
        ++parts_seen;
        CHECK(r.w.part_index == next_index++);
        CHECK(r.w.status == LinkStatus::kOk);
        // A part spans the window so far, and holds only pairs the close cannot change: both frames
        // arrived (the id is within the reverse stream so far) and the pose after the pair's time too.
        CHECK(r.w.window_start_s == r.first_pose_t_s);
        CHECK(r.w.window_end_s == r.latest_pose_t_s);
        for (const auto& p : r.w.packets) {
          CHECK(IdOf(p.t_s) <= r.reverse_high.at(c.neighbour));
          CHECK(p.t_s >= r.first_pose_t_s);
          CHECK(p.t_s <= r.latest_pose_t_s);
        }
      }
      if (r.w.kind == LinkWindowKind::kPart) {
        joined.insert(joined.end(), r.w.packets.begin(), r.w.packets.end());
        poses.insert(poses.end(), r.w.trajectory.begin(), r.w.trajectory.end());
      }
    }
    REQUIRE(release != nullptr);
    REQUIRE(close != nullptr);
    CHECK(next_index > 10);  // ~2.6 s of motion at one part per 0.1 s
    CHECK(release->part_index == next_index);
    CHECK(close->part_index == next_index);
    // The release is the whole window, as without parts, in every field and pair; and so is its close
    // joined to the parts' pairs.
    const LinkWindow rebuilt = wsr::pairing::JoinParts(*close, joined);
    CHECK(close->packets.size() + joined.size() == c.packets.size());
    CHECK(rebuilt.kind == LinkWindowKind::kComplete);
    for (const LinkWindow* w : {release, &rebuilt}) {
      CheckSamePairsOf(*w, c);
      CHECK(w->status == c.status);
      CHECK(w->window_start_s == c.window_start_s);
      CHECK(w->window_end_s == c.window_end_s);
      CHECK(w->packets_forward == c.packets_forward);
      CHECK(w->packets_reverse == c.packets_reverse);
      CHECK(w->last_packet_received_ns == c.last_packet_received_ns);
      REQUIRE(w->trajectory.size() == c.trajectory.size());
      REQUIRE(poses.size() <= w->trajectory.size());
      for (std::size_t i = 0; i < poses.size(); ++i) {
        CHECK(poses[i].t_s == w->trajectory[i].t_s);
        CHECK(poses[i].position_m == w->trajectory[i].position_m);
      }
    }
    // Every pair a part sent is the whole window's pair of that time, bit for bit, and sent once. What the
    // parts did not send came too late for them: tx3's reverse frames lag by kLag ids, and the pairs of
    // the last part interval (0.1 s at 100 Hz) follow the last part.
    std::map<double, const wsr::pipeline::PairedPacket*> by_time;
    for (const auto& p : c.packets) by_time[p.t_s] = &p;
    std::set<double> sent;
    for (const auto& p : joined) {
      CHECK(sent.insert(p.t_s).second);
      const auto it = by_time.find(p.t_s);
      REQUIRE(it != by_time.end());
      if (!SameBits(p, *it->second)) FAIL_CHECK("a part's pair at " << p.t_s << " differs from the whole window's");
    }
    CHECK(joined.size() + kLag + 10 >= c.packets.size());
  }
  CHECK(parts_seen > 40);
}

TEST_CASE("Parts bookkeeping: counts, no withdrawal, window ids as without parts") {
  AssemblerOptions c = ReplayConfig();
  c.part_interval_s = 0.1;
  WindowAssembler a(c, Robot(), 7);
  Feeder f{&a};
  std::vector<LinkWindow> out;
  for (uint32_t id = 1; id <= 200; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), 0.001 * id, now);
    for (auto& w : a.Poll(now)) out.push_back(std::move(w));
  }
  for (auto& w : a.Poll(WallNs(2.0 + 0.5))) out.push_back(std::move(w));  // idle close
  for (auto& w : a.Poll(WallNs(2.5 + 0.5))) out.push_back(std::move(w));  // tx3, silent: released 0.5 s later
  const std::size_t parts = static_cast<std::size_t>(
      std::count_if(out.begin(), out.end(), [](const LinkWindow& w) { return w.kind == LinkWindowKind::kPart; }));
  CHECK(a.stats().parts == parts);
  CHECK(a.stats().parts_withdrawn == 0);
  CHECK(a.stats().windows == 1);
  for (const auto& w : out) CHECK(w.window_id == 7);
  // Each link's release: its close, then its whole window.
  CHECK(a.stats().closes == 2);
  for (const char* link : {"tx2", "tx3"}) {
    std::vector<LinkWindowKind> releases;
    for (const auto& w : out) {
      if (w.neighbour == link && w.kind != LinkWindowKind::kPart) releases.push_back(w.kind);
    }
    CHECK(releases == std::vector<LinkWindowKind>{LinkWindowKind::kClose, LinkWindowKind::kComplete});
  }
  // tx3 sent nothing in my CSI: its parts carry poses only, and its close says NO_FORWARD_PACKETS.
  const auto tx3_close = std::find_if(out.begin(), out.end(), [](const LinkWindow& w) {
    return w.neighbour == "tx3" && w.kind != LinkWindowKind::kPart;
  });
  REQUIRE(tx3_close != out.end());
  CHECK(tx3_close->kind == LinkWindowKind::kClose);
  CHECK(tx3_close->status == LinkStatus::kNoForwardPackets);
  for (const auto& w : out) {
    if (w.neighbour == "tx3") CHECK(w.packets.empty());
  }
}

TEST_CASE("No part is sent before the robot moved, then one per link per part_interval_s") {
  AssemblerOptions c = ReplayConfig();
  c.part_interval_s = 0.1;
  WindowAssembler a(c, Robot());
  Feeder f{&a};
  for (uint32_t id = 1; id <= 100; ++id) {  // one second standing still
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), 0.0, now);
    CHECK(a.Poll(now).empty());
  }
  CHECK(a.stats().parts == 0);
  CHECK_FALSE(a.NextDeadlineNs().has_value());  // nothing to wake up for
  std::optional<int64_t> moved_at;
  std::vector<int64_t> part_times;
  for (uint32_t id = 101; id <= 200; ++id) {  // then a 5 cm step and 1 mm per pose
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), 0.05 + 0.001 * (id - 101), now);
    // The mean of the last 5 poses is 1 cm at once (0, 0, 0, 0, 5 cm): more than 6 mm, moved at id 101.
    if (!moved_at) moved_at = now;
    for (const auto& w : a.Poll(now)) {
      REQUIRE(w.kind == LinkWindowKind::kPart);
      if (w.neighbour == "tx2") part_times.push_back(now);
      REQUIRE(a.NextDeadlineNs().has_value());
      CHECK(*a.NextDeadlineNs() <= now + kNsPerS / 10);  // the next part is a deadline to wake for
    }
  }
  REQUIRE(moved_at.has_value());
  REQUIRE(part_times.size() >= 8);
  CHECK(part_times.front() == *moved_at + kNsPerS / 10);
  for (std::size_t i = 1; i < part_times.size(); ++i) CHECK(part_times[i] - part_times[i - 1] == kNsPerS / 10);
}

TEST_CASE("Reverse frames that arrive late are sent in a part once both frames exist, and only once") {
  AssemblerOptions c = ReplayConfig();
  c.part_interval_s = 0.1;
  WindowAssembler a(c, Robot());
  Feeder f{&a};
  std::vector<LinkWindow> out;
  const auto poll = [&](int64_t now) {
    for (auto& w : a.Poll(now)) {
      if (w.neighbour == "tx2") out.push_back(std::move(w));
    }
  };
  // The robot drives from the start; tx2's CSI of it is held up until 1 s, then arrives all at once.
  for (uint32_t id = 1; id <= 200; ++id) {
    const int64_t now = WallNs(id * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    f.PoseAt(RobotTime(id), 0.001 * id, now);
    if (id == 100) {
      for (uint32_t r = 1; r <= 100; ++r) f.Reverse("tx2", r, now);
    } else if (id > 100) {
      f.Reverse("tx2", id, now);
    }
    poll(now);
  }
  poll(WallNs(2.0 + 0.5));
  REQUIRE(out.size() > 10);
  std::set<uint32_t> ids;
  for (const auto& w : out) {
    const bool before_burst = w.kind == LinkWindowKind::kPart && w.window_end_s < RobotTime(100);
    if (before_burst) CHECK(w.packets.empty());  // no reverse frame yet: poses only
    if (w.kind != LinkWindowKind::kPart) continue;
    for (const auto& p : w.packets) CHECK(ids.insert(IdOf(p.t_s)).second);  // no pair in two parts
  }
  CHECK(out.back().kind == LinkWindowKind::kComplete);
  CHECK(out.back().packets.size() == 200);
  // The parts sent every pair but those after the last part (one interval: ~10 pairs).
  CHECK(ids.size() >= 190);
  CHECK(*ids.begin() == 1);
}

namespace {

// tx2's ids 5000..5100 while the robot drives; its reverse frames of 5000..5050 arrive with them, so parts
// send pairs up to 5050. Then, still within the window, tx2's reverse stream restarts: ids 3000..3100
// and then 'second' (an id falling back by more than 1000 starts a new epoch in PairByPacketId, and each
// forward epoch takes the reverse epoch sharing most ids with it). Returns tx2's release.
LinkWindow RestartedReverse(double part_interval_s, const std::vector<uint32_t>& second, int8_t second_iq,
                            wsr::pairing::AssemblerStats* stats) {
  AssemblerOptions c = ReplayConfig();
  c.part_interval_s = part_interval_s;
  WindowAssembler a(c, Robot());
  Feeder f{&a};
  std::optional<LinkWindow> released;
  const auto poll = [&](int64_t now) {
    for (auto& w : a.Poll(now)) {
      if (w.neighbour == "tx2" && w.kind != LinkWindowKind::kPart) released = std::move(w);
    }
  };
  int64_t now = 0;
  for (uint32_t id = 5000; id <= 5100; ++id) {
    now = WallNs((id - 4999) * kPacketPeriodS);
    f.Own(kTx2Mac, id, now);
    if (id <= 5050) f.Reverse("tx2", id, now);
    f.PoseAt(RobotTime(id), 0.002 * (id - 5000), now);
    poll(now);
  }
  const uint64_t parts_before = a.stats().parts;
  for (uint32_t id = 3000; id <= 3100; ++id) f.Reverse("tx2", id, now);
  for (uint32_t id : second) {
    wsr::csi::CsiRecord r = Frame(kRxMac, id);
    if (second_iq != 0) r.iq.assign(60, second_iq);
    a.CountNeighbourMessage("tx2");
    a.AddNeighbourFrame("tx2", r, now);
  }
  for (int step = 1; step <= 50; ++step) poll(now + step * kNsPerS / 100);  // 0.5 s: the idle close
  REQUIRE(released.has_value());
  if (part_interval_s > 0.0) CHECK(parts_before > 0);
  *stats = a.stats();
  return *released;
}

std::vector<uint32_t> Ids(uint32_t from, uint32_t to) {
  std::vector<uint32_t> v;
  for (uint32_t id = from; id <= to; ++id) v.push_back(id);
  return v;
}

}  // namespace

TEST_CASE("A restart that re-pairs the window withdraws its parts: the release is whole, with every pair") {
  wsr::pairing::AssemblerStats off, on;
  // The restarted epoch 3000..3100, 5040..5100 shares 61 ids with the forward window, the first only 51:
  // the final pairing is 5040..5100 against the second epoch, and the parts' 5000..5039 are not in it.
  const LinkWindow whole = RestartedReverse(0.0, Ids(5040, 5100), 0, &off);
  const LinkWindow parted = RestartedReverse(0.1, Ids(5040, 5100), 0, &on);
  CHECK(whole.kind == LinkWindowKind::kComplete);
  CHECK(whole.restarts == 1);
  CHECK(whole.packets.size() == 61);
  CHECK(IdOf(whole.packets.front().t_s) == 5040);
  CHECK(parted.kind == LinkWindowKind::kComplete);
  CheckSamePairsOf(parted, whole);
  CHECK(on.parts_withdrawn == 1);
  CHECK(on.closes == 0);  // withdrawn parts: the whole window alone
  CHECK(off.parts_withdrawn == 0);
}

TEST_CASE("Parts are withdrawn when the final pairing gives a sent pair another product") {
  wsr::pairing::AssemblerStats on;
  // The restarted epoch 3000..3100, 5000..5100 shares all 101 ids: every forward frame now pairs with the
  // second epoch's record of its id. Same ids and times as the parts sent, but the second epoch's I/Q is
  // another (3 + 3j): the products the engine summed are not the final ones.
  const LinkWindow parted = RestartedReverse(0.1, Ids(5000, 5100), 3, &on);
  wsr::pairing::AssemblerStats off;
  const LinkWindow whole = RestartedReverse(0.0, Ids(5000, 5100), 3, &off);
  CHECK(whole.packets.size() == 101);
  CHECK(parted.kind == LinkWindowKind::kComplete);
  CheckSamePairsOf(parted, whole);
  CHECK(on.parts_withdrawn == 1);
  CHECK(on.closes == 0);
  // The same restart with the same records as before re-pairs to the very same products: the parts stand.
  wsr::pairing::AssemblerStats same;
  const LinkWindow kept = RestartedReverse(0.1, Ids(5000, 5100), 0, &same);
  CHECK(kept.kind == LinkWindowKind::kComplete);
  CHECK(same.parts_withdrawn == 0);
  CHECK(same.closes == 1);
  CHECK(kept.part_index > 0);
}

TEST_CASE("A frame cap that drops a sent pair's frame withdraws the parts, and stops them: memory stays bounded") {
  // 150 ids for tx2 with a cap of 100 own frames: from id 101 on, the oldest frames (whose pairs parts have
  // sent) leave the window, so the close cannot contain those pairs.
  const auto run = [](int cap, wsr::pairing::AssemblerStats* stats) {
    AssemblerOptions c = ReplayConfig();
    c.part_interval_s = 0.1;
    c.max_frames_per_stream = cap;
    WindowAssembler a(c, Robot());
    Feeder f{&a};
    std::vector<LinkWindow> out;
    for (uint32_t id = 1; id <= 150; ++id) {
      const int64_t now = WallNs(id * kPacketPeriodS);
      f.Own(kTx2Mac, id, now);
      f.Reverse("tx2", id, now);
      f.PoseAt(RobotTime(id), 0.001 * id, now);
      for (auto& w : a.Poll(now)) {
        if (w.neighbour == "tx2") out.push_back(std::move(w));
      }
    }
    for (auto& w : a.Poll(WallNs(1.5 + 0.5))) {
      if (w.neighbour == "tx2") out.push_back(std::move(w));
    }
    *stats = a.stats();
    return out;
  };
  wsr::pairing::AssemblerStats capped_stats, free_stats;
  const std::vector<LinkWindow> capped = run(100, &capped_stats);
  const std::vector<LinkWindow> free = run(1000, &free_stats);
  REQUIRE_FALSE(capped.empty());
  const LinkWindow& release = capped.back();
  CHECK(release.kind == LinkWindowKind::kComplete);
  CHECK(capped_stats.parts_withdrawn == 1);
  CHECK(capped_stats.closes == 0);
  CHECK(release.packets.size() == 100);  // ids 51..150: what the cap kept
  CHECK(IdOf(release.packets.front().t_s) == 51);
  CHECK(free.back().kind == LinkWindowKind::kComplete);
  CHECK(free_stats.parts_withdrawn == 0);
  CHECK(free_stats.closes == 1);
  // The first part after the drop finds its pairs gone and sends none; no tx2 part follows it.
  for (const auto& w : capped) {
    if (w.kind == LinkWindowKind::kPart) CHECK(w.window_end_s <= RobotTime(101 + 10) + 1e-9);
  }
  CHECK(capped.size() < free.size());
}

TEST_CASE("Two pairs of one time make no close: the whole window alone, since a join could order them otherwise") {
  // tx2's frames 1..200 while the robot drives, parts every 0.1 s; in the second run frame 150 carries
  // frame 149's host time. Sorted by time, the two could come out in either order from the parts and the
  // close, so the release is the complete window alone (the parts still stand: nothing contradicts them).
  const auto run = [](bool tie, wsr::pairing::AssemblerStats* stats) {
    AssemblerOptions c = ReplayConfig();
    c.part_interval_s = 0.1;
    WindowAssembler a(c, Robot());
    Feeder f{&a};
    std::vector<LinkWindow> out;
    for (uint32_t id = 1; id <= 200; ++id) {
      const int64_t now = WallNs(id * kPacketPeriodS);
      wsr::csi::CsiRecord own = Frame(kTx2Mac, id);
      if (tie && id == 150) {
        const wsr::csi::CsiRecord earlier = Frame(kTx2Mac, 149);
        own.host_time_sec = earlier.host_time_sec;
        own.host_time_usec = earlier.host_time_usec;
      }
      a.CountOwnMessage();
      a.AddOwnFrame(own, now);
      f.Reverse("tx2", id, now);
      f.PoseAt(RobotTime(id), 0.001 * id, now);
      for (auto& w : a.Poll(now)) {
        if (w.neighbour == "tx2" && w.kind != LinkWindowKind::kPart) out.push_back(std::move(w));
      }
    }
    for (auto& w : a.Poll(WallNs(2.0 + 0.5))) {
      if (w.neighbour == "tx2" && w.kind != LinkWindowKind::kPart) out.push_back(std::move(w));
    }
    *stats = a.stats();
    return out;
  };
  wsr::pairing::AssemblerStats tied_stats, plain_stats;
  const std::vector<LinkWindow> tied = run(true, &tied_stats);
  const std::vector<LinkWindow> plain = run(false, &plain_stats);
  REQUIRE(tied.size() == 1);
  CHECK(tied.front().kind == LinkWindowKind::kComplete);
  CHECK(tied.front().packets.size() == 200);
  CHECK(tied.front().part_index > 0);
  CHECK(tied_stats.closes == 0);
  CHECK(tied_stats.parts_withdrawn == 0);
  REQUIRE(plain.size() == 2);
  CHECK(plain.front().kind == LinkWindowKind::kClose);
  CHECK(plain.back().kind == LinkWindowKind::kComplete);
  CHECK(plain_stats.closes == 1);
}
