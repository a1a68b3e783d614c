#pragma once
// A bearing as its consumers receive it: one moving robot's bearing to one neighbour over one motion
// window, with where it was measured from (on the wire: wsr_msgs::msg::Bearing, dds::FromBearingMsg).

#include <cstdint>
#include <limits>
#include <string>

#include <Eigen/Core>

namespace wsr::localization {

struct LinkBearing {
  std::string robot;      // the moving robot that measured
  std::string neighbour;  // the robot the bearing points to
  uint32_t window_id = 0;
  double window_start_s = 0.0;  // robot clock: the instant the localization from this window refers to
  bool ok = false;              // a bearing was computed; else 'status_message' says why and no angle is set
  std::string status_message;   // empty when ok
  double azimuth_deg = 0.0;     // CCW from +x of the trajectory frame
  double elevation_deg = 0.0;   // 90° − polar angle
  double profile_variance = 1.0;
  bool accepted = false;  // variance below the engine's threshold
  uint32_t packets_used = 0;
  Eigen::Vector3d start_position_m{0, 0, 0};     // antenna at the motion start (trajectory frame)
  Eigen::Vector3d aperture_centroid_m{0, 0, 0};  // from start_position_m: the plane-wave fit's phase centre
  Eigen::Vector3d origin_position_m{0, 0, 0};    // the point azimuth and range are measured from (frame)
  double range_m = std::numeric_limits<double>::quiet_NaN();  // to the neighbour; NaN: not resolved
  double range_sigma_m = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace wsr::localization
