#pragma once
// Ground-truth motion of one robot: a start pose and a chain of waits, lines and arcs/helices
// driven at constant speed. Heading follows the horizontal tangent (a ground robot; the drone of
// the 3D scenario yaws with its path too) and is kept through waits.

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "wsr/sim/scenario.hpp"

namespace wsr::sim {

struct MotionState {
  Eigen::Vector3d position_m{0, 0, 0};
  double heading_rad = 0.0;  // CCW from +x, continuous (not wrapped)
  double distance_m = 0.0;   // path length travelled since t = 0
  bool moving = false;
};

class MotionPath {
 public:
  explicit MotionPath(const TrajectorySpec& spec);
  // State at simulation time 't_s' (clamped: before 0 = start, after the end = final pose).
  MotionState At(double t_s) const;
  double EndTimeS() const { return pieces_.empty() ? 0.0 : pieces_.back().t1_s; }
  bool Stationary() const;
  // [start, end] of every drive (a line or arc of non-zero length), in time order; consecutive drives
  // without a wait between them are one.
  std::vector<std::pair<double, double>> DriveIntervalsS() const;

 private:
  struct Piece {
    MotionSegment segment;
    double t0_s = 0.0, t1_s = 0.0;
    MotionState start;
  };
  MotionState Evaluate(const Piece& piece, double t_s) const;
  TrajectorySpec spec_;
  std::vector<Piece> pieces_;
};

}  // namespace wsr::sim
