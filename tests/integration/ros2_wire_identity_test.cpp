// The bytes on the wire are ROS 2's: a sample serialized by our Fast DDS types (fastddsgen on the IDL
// gen_idl.py writes from idl/wsr_msgs and idl/ros2_std) must be exactly what Eclipse Cyclone DDS — another
// implementation, its own code generator (idlc) on rosidl_adapter's translation of the same .msg files —
// reads as a valid sample of the ROS 2 type, consumes to the last byte, and writes back byte for byte.
// A field missing, reordered or of another width on either side breaks one of the three.
// Every field checked by name afterwards shows the values landed where ROS 2 puts them.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

// Fast DDS first: Cyclone's DDSI headers define macros (PID_*) that collide with Fast DDS's names.
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/markers.hpp"
#include "wsr_idl/wsr_interfacesPubSubTypes.h"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>

#include "wsr_interfaces.h"

namespace {

// CDR body of a Fast DDS sample: its serialized payload without the 4-byte encapsulation header.
template <typename PubSub, typename T>
std::vector<unsigned char> FastDdsBody(T& sample) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  REQUIRE(type.serialize(&sample, &payload));
  REQUIRE(payload.length >= 4);
  CHECK(payload.data[1] == 0x01);  // CDR_LE: plain (XCDR1) little-endian CDR, what ROS 2 rmw layers use
  return std::vector<unsigned char>(payload.data + 4, payload.data + payload.length);
}

// Cyclone reads 'body' as a sample of 'desc' (checked against the type first: no read past the end) and
// writes it again. The sample is handed to 'inspect' before it is freed.
template <typename C, typename F>
void CycloneRoundTrip(const dds_topic_descriptor_t& desc, std::vector<unsigned char> body, F inspect) {
  // Cyclone pads the last member to 4 bytes on the wire; Fast DDS sends the exact length. Neither pad
  // byte is data.
  while (body.size() % 4 != 0) body.push_back(0);
  uint32_t used = 0;
  std::vector<unsigned char> checked = body;
  REQUIRE(dds_stream_normalize_data(reinterpret_cast<char*>(checked.data()), &used,
                                    static_cast<uint32_t>(checked.size()), false, 1, desc.m_ops) != nullptr);
  CHECK(used >= body.size() - 3);  // the whole body is one sample of the ROS 2 type

  void* sample = dds_alloc(desc.m_size);
  dds_istream_t in;
  dds_istream_init(&in, static_cast<uint32_t>(body.size()), body.data(), 1);
  dds_stream_read(&in, static_cast<char*>(sample), desc.m_ops);
  dds_istream_fini(&in);
  dds_ostream_t out;
  dds_ostream_init(&out, 0, 1);
  dds_stream_write(&out, static_cast<const char*>(sample), desc.m_ops);
  std::vector<unsigned char> again(out.m_buffer, out.m_buffer + out.m_index);
  dds_ostream_fini(&out);
  while (again.size() % 4 != 0) again.push_back(0);
  CHECK(again == body);
  inspect(*static_cast<const C*>(sample));
  dds_sample_free(sample, &desc, DDS_FREE_ALL);
}

}  // namespace

TEST_CASE("A Bearing is byte-identical to ROS 2's wsr_msgs/msg/Bearing in Cyclone DDS") {
  wsr_msgs::msg::Bearing b;
  b.header().stamp(wsr::dds::ToTimeMsg(1624839922.25));
  b.header().frame_id("odom");
  b.request_id(77);
  b.requester("ros2-node");
  b.robot("rx");
  b.neighbour("tx3");
  b.window_id(4000000001u);
  b.window_start(wsr::dds::ToTimeMsg(1624839918.66));
  b.window_end(wsr::dds::ToTimeMsg(1624839931.2));
  b.status(wsr_msgs::msg::Bearing_Constants::STATUS_OK);
  b.azimuth_rad(-0.7155849933176751);
  b.elevation_rad(0.17453292519943295);
  b.profile_variance(0.375);
  b.accepted(true);
  for (int i = 0; i < 3; ++i) {
    wsr_msgs::msg::BearingPeak p;
    p.azimuth_rad(0.5 * i);
    p.elevation_rad(-0.1 * i);
    p.magnitude(1.0 - 0.25 * i);
    b.top_peaks().push_back(p);
  }
  b.packets_forward(910);
  b.packets_used(3);
  b.compute_time_ms(12.5);
  b.start_position().x(0.5);
  b.aperture_centroid().z(-0.125);
  b.origin(wsr_msgs::msg::Bearing_Constants::ORIGIN_START);
  b.range_m(4.25);
  b.range_sigma_m(std::numeric_limits<double>::quiet_NaN());
  CycloneRoundTrip<wsr_msgs_msg_dds__Bearing_>(wsr_msgs_msg_dds__Bearing__desc,
                                               FastDdsBody<wsr_msgs::msg::BearingPubSubType>(b),
                                               [&](const wsr_msgs_msg_dds__Bearing_& c) {
                                                 CHECK(c.header.stamp.sec == b.header().stamp().sec());
                                                 CHECK(c.header.stamp.nanosec == b.header().stamp().nanosec());
                                                 CHECK(std::string(c.header.frame_id) == "odom");
                                                 CHECK(c.request_id == 77u);
                                                 CHECK(std::string(c.requester) == "ros2-node");
                                                 CHECK(std::string(c.neighbour) == "tx3");
                                                 CHECK(c.window_id == 4000000001u);
                                                 CHECK(c.azimuth_rad == b.azimuth_rad());
                                                 CHECK(c.elevation_rad == b.elevation_rad());
                                                 CHECK(c.accepted);
                                                 REQUIRE(c.top_peaks._length == 3u);
                                                 CHECK(c.top_peaks._buffer[2].azimuth_rad == 1.0);
                                                 CHECK(c.top_peaks._buffer[2].magnitude == 0.5);
                                                 CHECK(c.packets_forward == 910u);
                                                 CHECK(c.compute_time_ms == 12.5);
                                                 CHECK(c.aperture_centroid.z == -0.125);
                                                 CHECK(c.origin == wsr_msgs_msg_dds__Bearing_Constants_ORIGIN_START);
                                                 CHECK(c.range_m == 4.25);
                                                 CHECK(std::isnan(c.range_sigma_m));
                                               });
}

TEST_CASE("A CsiFrame with its payload is byte-identical to ROS 2's wsr_msgs/msg/CsiFrame") {
  wsr_msgs::msg::CsiFrame f;
  f.header().frame_id("base_link");
  f.robot("tx2");
  f.frame_seq(12345);
  f.source_kind(wsr_msgs::msg::CsiFrame_Constants::SOURCE_DAT_REPLAY);
  f.format(wsr_msgs::msg::CsiFrame_Constants::FORMAT_WSR_EXTENDED);
  f.peer_mac("00:21:6A:3F:17:5A");
  f.packet_id(0xdeadbeef);
  f.host_monotonic_ns(-5);
  f.bfee_count(513);
  f.nrx(3);
  f.rssi_c_db(200);
  f.noise_dbm(-127);
  f.permutation({3, 1, 2});
  f.rate_flags(0x4101);
  for (int i = 0; i < 213; ++i) f.payload().push_back(static_cast<uint8_t>(i * 7));
  CycloneRoundTrip<wsr_msgs_msg_dds__CsiFrame_>(wsr_msgs_msg_dds__CsiFrame__desc,
                                                FastDdsBody<wsr_msgs::msg::CsiFramePubSubType>(f),
                                                [&](const wsr_msgs_msg_dds__CsiFrame_& c) {
                                                  CHECK(std::string(c.peer_mac) == "00:21:6A:3F:17:5A");
                                                  CHECK(c.packet_id == 0xdeadbeefu);
                                                  CHECK(c.host_monotonic_ns == -5);
                                                  CHECK(c.bfee_count == 513);
                                                  CHECK(c.rssi_c_db == 200);
                                                  CHECK(c.noise_dbm == -127);
                                                  CHECK(c.permutation[0] == 3);
                                                  CHECK(c.permutation[2] == 2);
                                                  CHECK(c.rate_flags == 0x4101);
                                                  REQUIRE(c.payload._length == 213u);
                                                  CHECK(c.payload._buffer[212] == static_cast<uint8_t>(212 * 7));
                                                });
}

TEST_CASE("Localization, the pose estimate and ServiceStatus are byte-identical to ROS 2's") {
  wsr_msgs::msg::Localization l;
  l.header().frame_id("map");
  l.robot("rx");
  l.ok(true);
  l.x_m(-0.84);
  l.covariance_m2({0.04, 0.01, 0.01, 0.09});
  l.rays_used(3);
  l.neighbours_used({"tx2", "tx3", "tx4"});
  CycloneRoundTrip<wsr_msgs_msg_dds__Localization_>(wsr_msgs_msg_dds__Localization__desc,
                                                    FastDdsBody<wsr_msgs::msg::LocalizationPubSubType>(l),
                                                    [&](const wsr_msgs_msg_dds__Localization_& c) {
                                                      CHECK(c.x_m == -0.84);
                                                      CHECK(c.covariance_m2[3] == 0.09);
                                                      CHECK(c.rays_used == 3);
                                                      REQUIRE(c.neighbours_used._length == 3u);
                                                      CHECK(std::string(c.neighbours_used._buffer[2]) == "tx4");
                                                    });

  geometry_msgs::msg::PoseWithCovarianceStamped e;
  e.header().frame_id("map");
  e.pose().pose().position().y(-0.29);
  e.pose().pose().orientation().w(1.0);
  std::array<double, 36> cov{};
  cov[7] = 0.09;
  cov[35] = 1e6;
  e.pose().covariance(cov);
  CycloneRoundTrip<geometry_msgs_msg_dds__PoseWithCovarianceStamped_>(
      geometry_msgs_msg_dds__PoseWithCovarianceStamped__desc,
      FastDdsBody<geometry_msgs::msg::PoseWithCovarianceStampedPubSubType>(e),
      [&](const geometry_msgs_msg_dds__PoseWithCovarianceStamped_& c) {
        CHECK(c.pose.pose.position.y == -0.29);
        CHECK(c.pose.pose.orientation.w == 1.0);
        CHECK(c.pose.covariance[7] == 0.09);
        CHECK(c.pose.covariance[35] == 1e6);
      });

  wsr_msgs::msg::ServiceStatus s;
  s.robot("rx");
  s.service("aoa-engine");
  s.state(wsr_msgs::msg::ServiceStatus_Constants::STATE_RUNNING);
  s.received(1ull << 40);
  wsr_msgs::msg::Counter k;
  k.name("answered_requests");
  k.value(42);
  s.counters().push_back(k);
  s.wire_version(wsr_msgs::msg::ServiceStatus_Constants::WIRE_VERSION);
  CycloneRoundTrip<wsr_msgs_msg_dds__ServiceStatus_>(wsr_msgs_msg_dds__ServiceStatus__desc,
                                                     FastDdsBody<wsr_msgs::msg::ServiceStatusPubSubType>(s),
                                                     [&](const wsr_msgs_msg_dds__ServiceStatus_& c) {
                                                       CHECK(std::string(c.service) == "aoa-engine");
                                                       CHECK(c.received == (1ull << 40));
                                                       REQUIRE(c.counters._length == 1u);
                                                       CHECK(c.counters._buffer[0].value == 42u);
                                                       CHECK(c.wire_version == 2);
                                                     });
}

TEST_CASE("The RViz MarkerArray is byte-identical to ROS 2's visualization_msgs/msg/MarkerArray") {
  wsr::dds::MarkerScene s;
  s.robot = "rx";
  s.stamp_s = 1624839918.5;
  wsr::dds::MarkerBearing b;
  b.neighbour = "tx2";
  b.frame_id = "odom";
  b.origin_m = Eigen::Vector3d(1.0, 2.0, 0.5);
  b.azimuth_rad = 0.5;
  b.profile_variance = 0.25;
  b.accepted = true;
  b.peak_azimuth_rad = {2.0, -1.0};
  b.peak_magnitude = {0.5, 0.4};
  s.bearings = {b};
  s.localized = true;
  s.position_m = Eigen::Vector2d(-0.84, -0.29);
  s.covariance_m2 << 0.04, 0.01, 0.01, 0.09;
  visualization_msgs::msg::MarkerArray a = wsr::dds::ToMarkerArrayMsg(s);
  CycloneRoundTrip<visualization_msgs_msg_dds__MarkerArray_>(
      visualization_msgs_msg_dds__MarkerArray__desc, FastDdsBody<visualization_msgs::msg::MarkerArrayPubSubType>(a),
      [&](const visualization_msgs_msg_dds__MarkerArray_& c) {
        REQUIRE(c.markers._length == a.markers().size());
        for (uint32_t i = 0; i < c.markers._length; ++i) {
          const auto& m = c.markers._buffer[i];
          const auto& f = a.markers()[i];
          INFO("marker " << i);
          CHECK(std::string(m.ns) == f.ns());
          CHECK(m.id == f.id());
          CHECK(m.type == f.type());
          CHECK(m.action == f.action());
          CHECK(std::string(m.header.frame_id) == f.header().frame_id());
          CHECK(m.pose.orientation.w == f.pose().orientation().w());
          CHECK(m.scale.x == f.scale().x());
          CHECK(m.color.a == f.color().a());
          REQUIRE(m.points._length == f.points().size());
          for (uint32_t k = 0; k < m.points._length; ++k) CHECK(m.points._buffer[k].y == f.points()[k].y());
          CHECK(m.texture.data._length == 0u);
          CHECK(m.mesh_use_embedded_materials == f.mesh_use_embedded_materials());
        }
        CHECK(c.markers._buffer[4].type == visualization_msgs_msg_dds__Marker_Constants_ARROW);
      });
}
