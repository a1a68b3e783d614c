#pragma once
// QoS per topic kind (docs/dds.md explains the choices). Each kind has a built-in default and may be
// overridden by an XML data_writer/data_reader profile named "wsr.<kind>" (deploy/dds/*.xml ship
// exactly the defaults; tests/integration checks that they agree).

#include <string>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace wsr::dds {

enum class TopicKind {
  kCsi,             // sensor stream: every frame matters for pairing (RELIABLE, deep KEEP_LAST)
  kPose,            // sensor stream at 30-200 Hz
  kOdometry,        // input from a ROS 2 robot (reader only, BEST_EFFORT: matches any writer)
  kLinkWindow,      // large (up to ~1 MB) result handed to the engine; late-joining engine gets it
  kBearingRequest,  // small; a restarted engine must still see pending requests
  kBearing,         // results; late joiners see the recent answers
  kAoaProfile,      // large, on request only
  kLocalization,    // latest result matters
  kPoseEstimate,    // latest result matters (ROS PoseWithCovarianceStamped)
  kStatus,          // heartbeats
  kStatusFeed,      // reader only: a service following every status (BEST_EFFORT, VOLATILE: scales with the team)
  kRequesterToken,  // csi-capture channel token: late joiners must learn the holder
  kMarkers,         // RViz MarkerArray: the latest picture matters (a late RViz gets it)
};
const char* ProfileName(TopicKind kind);  // "wsr.csi", ...

eprosima::fastdds::dds::DataWriterQos DefaultWriterQos(TopicKind kind);
eprosima::fastdds::dds::DataReaderQos DefaultReaderQos(TopicKind kind);

// What a ROS 2 (Iron and later) endpoint announces in its USER_DATA: "typehash=RIHS01_<64 hex>;", the
// ROS 2 type hash of the registered DDS type ("wsr_msgs::msg::dds_::Bearing_"), no terminating NUL;
// "" for a type that is not one of idl/'s messages. ROS 2 warns about endpoints without it.
std::string TypeHashUserData(const std::string& dds_type_name);
// Puts TypeHashUserData into the QoS, unless it already carries user data (an XML profile's).
void SetTypeHashUserData(eprosima::fastdds::dds::DataWriterQos& qos, const std::string& dds_type_name);
void SetTypeHashUserData(eprosima::fastdds::dds::DataReaderQos& qos, const std::string& dds_type_name);

}  // namespace wsr::dds
