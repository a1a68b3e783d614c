// The USER_DATA our endpoints announce their ROS 2 type hash in, and that an XML profile's user data wins.
// Expected: geometry_msgs/msg/PoseStamped's hash as ROS 2 Jazzy publishes it in its generated code.
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "wsr/dds/qos.hpp"

namespace {

constexpr const char* kPoseStampedUserData =
    "typehash=RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8;";

std::string Bytes(const eprosima::fastdds::dds::UserDataQosPolicy& user_data) {
  return std::string(user_data.data_vec().begin(), user_data.data_vec().end());
}

}  // namespace

TEST_CASE("TypeHashUserData is typehash=RIHS01_<hex> for a registered type name, empty for others") {
  CHECK(wsr::dds::TypeHashUserData("geometry_msgs::msg::dds_::PoseStamped_") == kPoseStampedUserData);
  CHECK(wsr::dds::TypeHashUserData("geometry_msgs::msg::PoseStamped").empty());
}

TEST_CASE("SetTypeHashUserData fills empty user data and keeps a profile's") {
  auto writer = wsr::dds::DefaultWriterQos(wsr::dds::TopicKind::kPose);
  wsr::dds::SetTypeHashUserData(writer, "geometry_msgs::msg::dds_::PoseStamped_");
  CHECK(Bytes(writer.user_data()) == kPoseStampedUserData);  // exactly these bytes, no NUL

  auto reader = wsr::dds::DefaultReaderQos(wsr::dds::TopicKind::kPose);
  const std::vector<eprosima::fastrtps::rtps::octet> from_profile = {'k', '=', 'v', ';'};
  reader.user_data().setValue(from_profile);
  wsr::dds::SetTypeHashUserData(reader, "geometry_msgs::msg::dds_::PoseStamped_");
  CHECK(Bytes(reader.user_data()) == "k=v;");
}
