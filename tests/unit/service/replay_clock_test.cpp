#include "wsr/service/replay_clock.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "wsr/core/clock.hpp"

namespace {

using wsr::service::ReplayClock;

constexpr int64_t kStartNs = 1'700'000'000'000'000'000;  // some wall time
constexpr double kReferenceS = 1624839918.625;           // a dataset host time

TEST_CASE("Replay clock: data time t is due (t - reference) / speed after the start") {
  const ReplayClock clock(kReferenceS, 2.0, kStartNs);
  CHECK(clock.DueWallNs(kReferenceS) == kStartNs);
  // 3 s of data at x2 take 1.5 s of wall time.
  CHECK(clock.DueWallNs(kReferenceS + 3.0) == kStartNs + 1'500'000'000);
  // Samples before the reference are due at the start, never before it.
  CHECK(clock.DueWallNs(kReferenceS - 10.0) == kStartNs);
}

TEST_CASE("Replay clock: the data time reached is the inverse of the due time") {
  const ReplayClock clock(kReferenceS, 0.5, kStartNs);
  for (double dt : {0.0, 0.001, 1.0, 37.25}) {
    const int64_t due = clock.DueWallNs(kReferenceS + dt);
    CHECK(clock.DataTimeAt(due) == Approx(kReferenceS + dt).margin(1e-6));
  }
  CHECK(clock.DataTimeAt(kStartNs - 1) == kReferenceS);
}

TEST_CASE("Replay clock: speed 0 is unpaced, but not before the start") {
  const ReplayClock clock(kReferenceS, 0.0, kStartNs);
  CHECK_FALSE(clock.paced());
  CHECK(clock.DueWallNs(kReferenceS + 1e6) == kStartNs);
  CHECK(clock.DataTimeAt(kStartNs - 1) == kReferenceS);
  CHECK(std::isinf(clock.DataTimeAt(kStartNs)));
}

TEST_CASE("Host clocks: wall and monotonic advance, timespec round-trips") {
  const int64_t a = wsr::MonotonicNs();
  const int64_t b = wsr::MonotonicNs();
  CHECK(b >= a);
  // The wall clock is after 2020-01-01 on any machine that runs this.
  CHECK(wsr::WallClockNs() > 1'577'836'800'000'000'000);
  const timespec ts = wsr::ToTimespec(-1);
  CHECK(ts.tv_sec == -1);
  CHECK(ts.tv_nsec == 999'999'999);
}

}  // namespace
