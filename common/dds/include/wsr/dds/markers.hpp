#pragma once
// What a robot's bearings and localization look like in RViz: visualization_msgs/MarkerArray (ROS 2's
// layout) on rt/wsr/<robot>/markers, published by the localizer. Each bearing is drawn in its own frame
// from the point it is measured from, so RViz places it with tf whether or not the robot is localized.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "wsr_idl/wsr_interfaces.h"

namespace wsr::dds {

struct MarkerBearing {
  std::string neighbour;
  std::string frame_id;      // the bearing's frame (its header.frame_id)
  Eigen::Vector3d origin_m;  // where it is measured from, in frame_id
  double azimuth_rad = 0.0;
  double elevation_rad = 0.0;
  double profile_variance = 1.0;
  bool accepted = false;                 // accepted by the engine and under the localizer's threshold
  std::vector<double> peak_azimuth_rad;  // the other multipath peaks (the first is the bearing)
  std::vector<double> peak_magnitude;    // relative to the maximum, (0, 1]
};

struct MarkerScene {
  std::string robot;
  double stamp_s = 0.0;
  std::vector<MarkerBearing> bearings;  // the latest window's, one per neighbour
  bool localized = false;
  std::string map_frame_id = "map";  // the localization's frame
  Eigen::Vector2d position_m{0, 0};
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Identity();
};

// Arrow length for a bearing: longer the more confident (1 − variance), from kMinArrowM to kMaxArrowM.
inline constexpr double kMinArrowM = 0.3;
inline constexpr double kMaxArrowM = 2.0;
double ArrowLengthM(double profile_variance);

// Namespaces "wsr/<robot>/bearings", ".../peaks", ".../position", ".../covariance", each cleared first
// (DELETEALL for the namespace) so that nothing from an older window stays on screen. The covariance
// ellipse is the 2-sigma (~86 %) contour of the 2x2 covariance.
visualization_msgs::msg::MarkerArray ToMarkerArrayMsg(const MarkerScene& scene);

}  // namespace wsr::dds
