// wsr/trajectory/plausibility.hpp: what a receiver accepts of a pose stream. The reference is physics: a
// robot moving at a known speed, sampled like the T265 (200 Hz) or a mocap (100 Hz).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "wsr/trajectory/plausibility.hpp"

namespace wt = wsr::trajectory;

namespace {
wt::PoseSample Pose(double t_s, double x_m, double y_m = 0.0) {
  wt::PoseSample p;
  p.t_s = t_s;
  p.position_m = Eigen::Vector3d(x_m, y_m, 0.2);
  return p;
}
constexpr double kNow = 1.7e9;  // the receiver's wall clock, s
}  // namespace

TEST_CASE("Positions beyond 1e4 m or not finite are out of bounds, the rest of an arena is in") {
  CHECK(wt::PositionWithinBounds({0, 0, 0}));
  CHECK(wt::PositionWithinBounds({-1e4, 1e4, 3.0}));
  CHECK_FALSE(wt::PositionWithinBounds({1e4 + 1.0, 0, 0}));
  CHECK_FALSE(wt::PositionWithinBounds({0, 0, -1e154}));
  CHECK_FALSE(wt::PositionWithinBounds({std::numeric_limits<double>::quiet_NaN(), 0, 0}));
  CHECK_FALSE(wt::PositionWithinBounds({0, std::numeric_limits<double>::infinity(), 0}));
}

TEST_CASE("A robot driving at 2 m/s sampled at 200 Hz passes the pose gate at every pose") {
  wt::PoseGate gate;
  for (int i = 0; i < 2000; ++i) {
    const double t = kNow - 20.0 + i * 0.005;
    REQUIRE(gate.Check(Pose(t, 2.0 * i * 0.005), kNow) == wt::PoseVerdict::kAccepted);
  }
}

TEST_CASE("One pose 100 m away is refused and the next real pose is accepted") {
  wt::PoseGate gate;
  REQUIRE(gate.Check(Pose(kNow - 1.00, 1.00), kNow) == wt::PoseVerdict::kAccepted);
  REQUIRE(gate.Check(Pose(kNow - 0.99, 1.01), kNow) == wt::PoseVerdict::kAccepted);
  // 100 m in 10 ms is 10 km/s.
  CHECK(gate.Check(Pose(kNow - 0.98, 101.0), kNow) == wt::PoseVerdict::kTooFast);
  CHECK(gate.last_accepted()->position_m.x() == 1.01);
  // Compared with the last accepted pose (20 ms, 2 cm), not with the refused one.
  CHECK(gate.Check(Pose(kNow - 0.97, 1.03), kNow) == wt::PoseVerdict::kAccepted);
}

TEST_CASE("A pose stamped an hour ahead of the receiver is refused and never becomes the reference") {
  wt::PoseGate gate;
  REQUIRE(gate.Check(Pose(kNow - 0.02, 1.00), kNow) == wt::PoseVerdict::kAccepted);
  CHECK(gate.Check(Pose(kNow + 3600.0, 1.00), kNow) == wt::PoseVerdict::kAheadOfClock);
  CHECK(gate.last_accepted()->t_s == kNow - 0.02);
  // A clock a little ahead (4 s, within the default 5 s) is tolerated.
  CHECK(gate.Check(Pose(kNow + 4.0, 1.00), kNow) == wt::PoseVerdict::kAccepted);
}

TEST_CASE("A real 20 m relocalisation jump is accepted once 20 m at 10 m/s could have been driven") {
  wt::PoseGate gate;
  REQUIRE(gate.Check(Pose(kNow - 10.0, 0.0), kNow) == wt::PoseVerdict::kAccepted);
  // Every pose after the jump is 20 m from the reference: refused until 2 s (+ jitter) have passed.
  CHECK(gate.Check(Pose(kNow - 9.0, 20.0), kNow) == wt::PoseVerdict::kTooFast);
  CHECK(gate.Check(Pose(kNow - 8.1, 20.0), kNow) == wt::PoseVerdict::kTooFast);
  CHECK(gate.Check(Pose(kNow - 7.99, 20.0), kNow) == wt::PoseVerdict::kAccepted);
  CHECK(gate.Check(Pose(kNow - 7.98, 20.01), kNow) == wt::PoseVerdict::kAccepted);
}
