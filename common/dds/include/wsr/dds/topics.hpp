#pragma once
// DDS topic names. ROS 2 maps the ROS topic /wsr/x to the DDS topic rt/wsr/x, so every name here starts
// with "rt/": a ROS 2 node subscribes to /wsr/bearing, /wsr/<robot>/pose, ... directly.
// Per-robot topics carry the robot name as a path element; shared topics carry it in a field.

#include <string>

#include "wsr/core/names.hpp"

namespace wsr::dds {

inline constexpr const char* kBearingRequestTopic = "rt/wsr/bearing_request";
inline constexpr const char* kBearingTopic = "rt/wsr/bearing";
inline constexpr const char* kAoaProfileTopic = "rt/wsr/aoa_profile";
inline constexpr const char* kLocalizationTopic = "rt/wsr/localization";
inline constexpr const char* kStatusTopic = "rt/wsr/status";
inline constexpr const char* kRequesterTokenTopic = "rt/wsr/requester_token";  // csi-capture requesters

inline std::string CsiTopic(const std::string& robot) { return "rt/wsr/" + robot + "/csi"; }
inline std::string PoseTopic(const std::string& robot) { return "rt/wsr/" + robot + "/pose"; }
inline std::string LinkWindowTopic(const std::string& robot) { return "rt/wsr/" + robot + "/link_window"; }
inline std::string PoseEstimateTopic(const std::string& robot) { return "rt/wsr/" + robot + "/pose_estimate"; }
inline std::string MarkersTopic(const std::string& robot) { return "rt/wsr/" + robot + "/markers"; }

// The naming rule lives in the core (wsr/core/names.hpp): the config loaders need it without DDS.
using ::wsr::IsValidRobotName;

}  // namespace wsr::dds
