#pragma once
// The wait of the paced sources (dat_replay, simulated): their ReplayClock says when a message is due
// on the wall clock; this sleeps until then, but never longer than the caller's timeout.

#include <time.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <thread>

#include "wsr/core/clock.hpp"

namespace wsr::csi_capture {

// True once CLOCK_REALTIME has reached 'due_wall_ns' (sleeping until then when it is at most 'timeout'
// away); false after sleeping 'timeout' when it is further away.
inline bool WaitUntilWallNs(int64_t due_wall_ns, std::chrono::milliseconds timeout) {
  const int64_t wait_ns = due_wall_ns - WallClockNs();
  if (wait_ns <= 0) return true;
  if (wait_ns > std::chrono::nanoseconds(timeout).count()) {
    std::this_thread::sleep_for(timeout);
    return false;
  }
  const timespec due = ToTimespec(due_wall_ns);
  while (::clock_nanosleep(CLOCK_REALTIME, TIMER_ABSTIME, &due, nullptr) == EINTR) {
  }
  return true;
}

}  // namespace wsr::csi_capture
