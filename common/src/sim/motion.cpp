#include "wsr/sim/motion.hpp"

#include <algorithm>
#include <cmath>

#include "wsr/core/angles.hpp"

namespace wsr::sim {

namespace {

double PieceLengthM(const MotionSegment& s) {
  switch (s.kind) {
    case MotionSegment::Kind::kWait:
      return 0.0;
    case MotionSegment::Kind::kLine:
      return std::hypot(s.length_m, s.climb_m);
    case MotionSegment::Kind::kArc:
      return std::hypot(s.radius_m * std::abs(DegToRad(s.sweep_deg)), s.climb_m);
  }
  return 0.0;
}

}  // namespace

MotionPath::MotionPath(const TrajectorySpec& spec) : spec_(spec) {
  MotionState state;
  state.position_m = spec.start_m;
  state.heading_rad = DegToRad(spec.start_heading_deg);
  double t = 0.0;
  for (const MotionSegment& seg : spec.segments) {
    Piece piece;
    piece.segment = seg;
    piece.t0_s = t;
    const double duration =
        seg.kind == MotionSegment::Kind::kWait ? seg.duration_s : PieceLengthM(seg) / std::max(spec.speed_mps, 1e-9);
    piece.t1_s = t + duration;
    piece.start = state;
    pieces_.push_back(piece);
    state = Evaluate(pieces_.back(), piece.t1_s);
    state.moving = false;
    t = piece.t1_s;
  }
}

bool MotionPath::Stationary() const {
  return std::none_of(pieces_.begin(), pieces_.end(), [](const Piece& p) {
    return p.segment.kind != MotionSegment::Kind::kWait && PieceLengthM(p.segment) > 0.0;
  });
}

std::vector<std::pair<double, double>> MotionPath::DriveIntervalsS() const {
  std::vector<std::pair<double, double>> out;
  for (const Piece& p : pieces_) {
    if (p.segment.kind == MotionSegment::Kind::kWait || PieceLengthM(p.segment) <= 0.0) continue;
    if (!out.empty() && out.back().second >= p.t0_s) {
      out.back().second = p.t1_s;
    } else {
      out.emplace_back(p.t0_s, p.t1_s);
    }
  }
  return out;
}

MotionState MotionPath::Evaluate(const Piece& piece, double t_s) const {
  MotionState s = piece.start;
  const MotionSegment& seg = piece.segment;
  const double span = piece.t1_s - piece.t0_s;
  const double frac = span > 0.0 ? std::clamp((t_s - piece.t0_s) / span, 0.0, 1.0) : 1.0;
  s.distance_m = piece.start.distance_m + frac * PieceLengthM(seg);
  s.moving = seg.kind != MotionSegment::Kind::kWait && frac > 0.0 && frac < 1.0;
  const double h0 = piece.start.heading_rad;
  switch (seg.kind) {
    case MotionSegment::Kind::kWait:
      break;
    case MotionSegment::Kind::kLine:
      s.position_m +=
          Eigen::Vector3d(frac * seg.length_m * std::cos(h0), frac * seg.length_m * std::sin(h0), frac * seg.climb_m);
      break;
    case MotionSegment::Kind::kArc: {
      // Centre to the left of the heading for CCW sweeps, to the right for CW.
      const double sweep = DegToRad(seg.sweep_deg);
      const double side = sweep >= 0.0 ? 1.0 : -1.0;
      const Eigen::Vector2d p0 = piece.start.position_m.head<2>();
      const Eigen::Vector2d centre = p0 + side * seg.radius_m * Eigen::Vector2d(-std::sin(h0), std::cos(h0));
      const double a0 = std::atan2(p0.y() - centre.y(), p0.x() - centre.x());
      const double a = a0 + frac * sweep;
      s.position_m.x() = centre.x() + seg.radius_m * std::cos(a);
      s.position_m.y() = centre.y() + seg.radius_m * std::sin(a);
      s.position_m.z() = piece.start.position_m.z() + frac * seg.climb_m;
      s.heading_rad = h0 + frac * sweep;
      break;
    }
  }
  return s;
}

MotionState MotionPath::At(double t_s) const {
  if (pieces_.empty()) {
    MotionState s;
    s.position_m = spec_.start_m;
    s.heading_rad = DegToRad(spec_.start_heading_deg);
    return s;
  }
  if (t_s <= pieces_.front().t0_s) return pieces_.front().start;
  // Pieces are few (tens at most): a linear scan is fine and keeps this allocation-free.
  for (const Piece& p : pieces_) {
    if (t_s < p.t1_s) return Evaluate(p, t_s);
  }
  MotionState end = Evaluate(pieces_.back(), pieces_.back().t1_s);
  end.moving = false;
  return end;
}

}  // namespace wsr::sim
