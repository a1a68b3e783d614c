#pragma once
// Paces a recorded or simulated stream against the wall clock: data time t_s is due at
//   start_wall + (t_s - reference_time_s) / speed_factor,
// so a team of processes that share 'start_wall_ns' and 'reference_time_s' replays in step. A speed
// factor of 0 means unpaced (as fast as possible, but not before the start). Time is passed in.

#include <cstdint>

namespace wsr::service {

class ReplayClock {
 public:
  // 'start_wall_ns': CLOCK_REALTIME ns at which data time 'reference_time_s' is due.
  ReplayClock(double reference_time_s, double speed_factor, int64_t start_wall_ns)
      : reference_time_s_(reference_time_s), speed_factor_(speed_factor), start_wall_ns_(start_wall_ns) {}

  bool paced() const { return speed_factor_ > 0.0; }
  double speed_factor() const { return speed_factor_; }
  double reference_time_s() const { return reference_time_s_; }
  int64_t start_wall_ns() const { return start_wall_ns_; }

  // Wall time (ns) at which a sample of data time 't_s' is due; never before the start. Unpaced:
  // the start.
  int64_t DueWallNs(double t_s) const;

  // Data time reached at 'wall_ns' (reference_time_s at the start or before it). Unpaced: +infinity
  // once started, else reference_time_s.
  double DataTimeAt(int64_t wall_ns) const;

 private:
  double reference_time_s_;
  double speed_factor_;
  int64_t start_wall_ns_;
};

}  // namespace wsr::service
