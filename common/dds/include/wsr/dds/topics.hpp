#pragma once
// DDS topic names. ROS 2 maps the ROS topic /wsr/x to the DDS topic rt/wsr/x, so every name here starts
// with "rt/": a ROS 2 node subscribes to /wsr/<robot>/bearing, /wsr/<robot>/pose, ... directly.
// What a robot publishes is on per-robot topics (the robot name a path element), so that DDS Security's
// access control can let each robot write only its own (docs/security.md); the shared topics carry the
// robot in a field: requests (any requester, any robot), service status and the requester token.

#include <string>

#include "wsr/core/names.hpp"

namespace wsr::dds {

inline constexpr const char* kBearingRequestTopic = "rt/wsr/bearing_request";
inline constexpr const char* kStatusTopic = "rt/wsr/status";
inline constexpr const char* kRequesterTokenTopic = "rt/wsr/requester_token";  // csi-capture requesters

// Every frame the robot's radio captured, whoever sent it (recorders, ROS 2 tools, its own pairing-service).
inline std::string CsiTopic(const std::string& robot) { return "rt/wsr/" + robot + "/csi"; }
// The same robot's frames of one peer's packets only: what that peer's pairing-service pairs with (the
// reverse frames), so a robot receives the CSI of its own links, not the whole team's (docs/dds.md,
// "Per-link CSI"). 'peer' is a robot name: the topic exists for every robot in robot.neighbours.
inline std::string LinkCsiTopic(const std::string& robot, const std::string& peer) {
  return CsiTopic(robot) + "/" + peer;
}
inline std::string PoseTopic(const std::string& robot) { return "rt/wsr/" + robot + "/pose"; }
inline std::string LinkWindowTopic(const std::string& robot) { return "rt/wsr/" + robot + "/link_window"; }
inline std::string PoseEstimateTopic(const std::string& robot) { return "rt/wsr/" + robot + "/pose_estimate"; }
inline std::string MarkersTopic(const std::string& robot) { return "rt/wsr/" + robot + "/markers"; }
inline std::string BearingTopic(const std::string& robot) { return "rt/wsr/" + robot + "/bearing"; }
inline std::string AoaProfileTopic(const std::string& robot) { return "rt/wsr/" + robot + "/aoa_profile"; }
inline std::string LocalizationTopic(const std::string& robot) { return "rt/wsr/" + robot + "/localization"; }

// The naming rule lives in the core (wsr/core/names.hpp): the config loaders need it without DDS.
using ::wsr::IsValidRobotName;

}  // namespace wsr::dds
