// The pairing core's parts and complete windows, as the pairing-service sends them, pass the wire conversions'
// checks: a part's pairs must lie inside [window_start, window_end], which travel as builtin Time.
// Robot clock at 2021 epoch seconds (one double ulp there is ~240 ns) and pairs exactly at pose times,
// the window's first and latest included, so the conversions' rounding of the bounds is exercised.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "wsr/dds/conversions.hpp"
#include "wsr/pairing/window_assembler.hpp"

namespace {

constexpr int64_t kNsPerS = 1000000000;
constexpr int64_t kWall0 = 1700000000LL * kNsPerS;
constexpr double kRobot0 = 1624839912.0;  // the robot's host clock at id 0 (a 2021 run)
const wsr::csi::MacAddress kRxMac{0x00, 0x16, 0xEA, 0x00, 0x00, 0x01};
const wsr::csi::MacAddress kTx2Mac{0x00, 0x16, 0xEA, 0x00, 0x00, 0x02};

// A WSR record stamped at kRobot0 + id x 10 ms, to the microsecond as the CSI tool stamps.
wsr::csi::CsiRecord Frame(const wsr::csi::MacAddress& mac, uint32_t id) {
  wsr::csi::CsiRecord r;
  r.nrx = 1;
  r.ntx = 1;
  r.mac = mac;
  r.packet_id = id;
  r.host_time_sec = static_cast<uint32_t>(kRobot0) + id / 100;
  r.host_time_usec = (id % 100) * 10000 + 7;
  r.iq.assign(60, static_cast<int8_t>(1 + id % 5));
  return r;
}

}  // namespace

TEST_CASE("Every part and close the pairing core makes passes FromLinkWindowMsg with its kind and index") {
  wsr::pairing::AssemblerOptions o;
  o.part_interval_s = 0.1;
  wsr::pairing::WindowAssembler a(o, {"rx", kRxMac, {{"tx2", kTx2Mac}}});
  std::vector<wsr::pairing::LinkWindow> out;
  for (uint32_t id = 1; id <= 150; ++id) {
    const int64_t now = kWall0 + static_cast<int64_t>(id) * kNsPerS / 100;
    a.AddOwnFrame(Frame(kTx2Mac, id), now);
    a.AddNeighbourFrame("tx2", Frame(kRxMac, id), now);
    wsr::trajectory::PoseSample p;
    p.t_s = Frame(kTx2Mac, id).HostTimeS();  // a pose at every pair's own time
    p.position_m = Eigen::Vector3d(0.002 * id, 0.5, 0.1);
    a.AddPose(p, now);
    for (auto& w : a.Poll(now)) out.push_back(std::move(w));
  }
  for (auto& w : a.Poll(kWall0 + 2 * kNsPerS)) out.push_back(std::move(w));  // idle close, released at once
  REQUIRE(out.size() > 5);
  std::size_t pairs = 0;
  for (const auto& w : out) {
    INFO("kind " << ToString(w.kind) << " index " << w.part_index);
    std::string error;
    const auto back = wsr::dds::FromLinkWindowMsg(wsr::dds::ToLinkWindowMsg(w), &error);
    INFO(error);
    REQUIRE(back);
    CHECK(back->kind == w.kind);
    CHECK(back->part_index == w.part_index);
    CHECK(back->packets.size() == w.packets.size());
    if (w.kind == wsr::pairing::LinkWindowKind::kPart) pairs += w.packets.size();
  }
  CHECK(out.front().kind == wsr::pairing::LinkWindowKind::kPart);
  REQUIRE(out.size() >= 2);
  const wsr::pairing::LinkWindow& close = out[out.size() - 2];
  CHECK(close.kind == wsr::pairing::LinkWindowKind::kClose);
  CHECK(close.packets.size() == 150 - pairs);  // what no part had
  CHECK(out.back().kind == wsr::pairing::LinkWindowKind::kComplete);
  CHECK(out.back().packets.size() == 150);  // the release is the whole window
  CHECK(pairs > 0);
  CHECK(pairs <= 150);
  // A kind beyond KIND_CLOSE is refused by name.
  wsr_msgs::msg::LinkWindow m = wsr::dds::ToLinkWindowMsg(close);
  m.kind(3);
  std::string error;
  CHECK_FALSE(wsr::dds::FromLinkWindowMsg(m, &error));
  CHECK(error == "kind 3 is not a link window kind (0, 1 or 2)");
}
