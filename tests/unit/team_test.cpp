// Who is who in a run (wsr/dataset/team.hpp): MACs given win over inference, the moving robot's MAC
// is the one its neighbours hear most, positions follow names, and the truth is measured from where
// the truth trajectory starts to move.
#include <catch2/catch.hpp>

#include "wsr/dataset/team.hpp"

using namespace wsr;

namespace {

csi::MacAddress Mac(const char* text) { return *csi::ParseMac(text); }

std::vector<csi::CsiRecord> Log(const csi::MacAddress& from, int n) {
  std::vector<csi::CsiRecord> log(n);
  for (auto& r : log) r.mac = from;
  return log;
}

}  // namespace

TEST_CASE("Given MACs win, the moving robot's MAC is the one its neighbours hear most, positions follow names") {
  const csi::MacAddress rx = Mac("00:21:6A:53:89:D2"), other = Mac("00:21:6A:00:00:01");
  std::vector<csi::CsiRecord> tx2_log = Log(rx, 30), tx3_log = Log(rx, 20);
  const std::vector<csi::CsiRecord> stray = Log(other, 40);  // one busy stranger, heard by tx2 only
  tx2_log.insert(tx2_log.end(), stray.begin(), stray.end());
  dataset::TeamInputs in;
  in.neighbour_logs = {{"tx2", &tx2_log}, {"tx3", &tx3_log}};
  in.neighbour_macs["tx3"] = Mac("00:21:6A:30:D2:3C");
  in.neighbour_positions_m["tx2"] = {-2.42, 2.65, 0.72};
  const dataset::Team team = dataset::ResolveTeam(in);
  CHECK(team.rx_mac == rx);  // 50 records from rx against 40 from the stranger
  REQUIRE(team.neighbours.size() == 2);
  CHECK(team.neighbours[0].name == "tx2");
  CHECK_FALSE(team.neighbours[0].mac.has_value());  // no rx log to infer it from
  CHECK(*team.neighbours[0].position_m == Eigen::Vector3d(-2.42, 2.65, 0.72));
  CHECK(team.Find("tx3")->mac == Mac("00:21:6A:30:D2:3C"));
  CHECK_FALSE(team.Find("tx3")->position_m.has_value());
  CHECK_FALSE(team.truth_origin_m.has_value());  // no truth trajectory

  in.rx_mac = other;  // a given MAC wins over the count
  CHECK(dataset::ResolveTeam(in).rx_mac == other);
}

TEST_CASE("The truth origin is the truth trajectory's first pose past the motion threshold") {
  // 10 poses at rest, then 1 cm steps along x: the first pose more than 6 mm from the start is the
  // 11th, at x = 1.01 m.
  std::vector<trajectory::PoseSample> truth;
  for (int i = 0; i < 40; ++i) {
    trajectory::PoseSample p;
    p.t_s = 0.1 * i;
    p.position_m = {1.0 + 0.01 * std::max(0, i - 9), 2.0, 0.3};
    truth.push_back(p);
  }
  dataset::TeamInputs in;
  in.truth_trajectory = &truth;
  in.motion_threshold_m = 0.006;
  const dataset::Team team = dataset::ResolveTeam(in);
  REQUIRE(team.truth_origin_m.has_value());
  CHECK(team.truth_origin_m->x() == Approx(1.01).margin(1e-12));
  CHECK(team.truth_origin_m->y() == 2.0);
  CHECK(team.truth_motion.begin == 10);
  CHECK(dataset::StartOfMotion(truth, 0.006) == *team.truth_origin_m);
  // A robot that never moves: its first pose.
  const std::vector<trajectory::PoseSample> still(5, truth.front());
  in.truth_trajectory = &still;
  CHECK(*dataset::ResolveTeam(in).truth_origin_m == still.front().position_m);
}
