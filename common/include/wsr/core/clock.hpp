#pragma once
// The clocks of this host, read in one place. The core's algorithms never read a clock (time is passed
// in); the services, their OS and DDS adaptors and the tools read it through these.

#include <time.h>

#include <cstdint>

namespace wsr {

// Nanoseconds of 'clock' (CLOCK_REALTIME, CLOCK_MONOTONIC, ...).
inline int64_t ClockNs(clockid_t clock) {
  timespec ts{};
  ::clock_gettime(clock, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// Wall clock (CLOCK_REALTIME): stamps on the wire and in logs, comparable between robots only as far
// as their clocks agree.
inline int64_t WallClockNs() { return ClockNs(CLOCK_REALTIME); }

// CLOCK_MONOTONIC: intervals and deadlines inside one process.
inline int64_t MonotonicNs() { return ClockNs(CLOCK_MONOTONIC); }

inline timespec ToTimespec(int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  if (ts.tv_nsec < 0) {
    ts.tv_nsec += 1000000000;
    --ts.tv_sec;
  }
  return ts;
}

}  // namespace wsr
