#pragma once
// Angle helpers. Angles are radians unless the name says _deg.

#include <cmath>

#include "wsr/core/constants.hpp"

namespace wsr {

constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

// Wraps to [-180, 180) with floor-mod, as the published error metric does.
inline double WrapDeg180(double deg) { return deg - 360.0 * std::floor((deg + 180.0) / 360.0); }

// Wraps to (-pi, pi].
inline double WrapRadPi(double rad) {
  double w = std::remainder(rad, 2.0 * kPi);
  return w <= -kPi ? w + 2.0 * kPi : w;
}

// Circular mean of two angles in degrees (the bisector of the smaller arc).
inline double CircularMeanDeg(double a_deg, double b_deg) {
  return WrapDeg180(a_deg + 0.5 * WrapDeg180(b_deg - a_deg));
}

}  // namespace wsr
