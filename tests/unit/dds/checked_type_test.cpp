// The type support our participants register drops a malformed sample instead of throwing out of the
// reader (wsr/dds/checked_type.hpp; found by fuzz/dds_conversions_fuzzer.cpp).
#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include <fastcdr/exceptions/BadParamException.h>

#include "wsr/dds/checked_type.hpp"
#include "wsr_idl/wsr_interfacesPubSubTypes.h"

namespace {

using wsr_msgs::msg::Bearing;
using wsr_msgs::msg::BearingPubSubType;

std::vector<uint8_t> Serialize(Bearing& m) {
  BearingPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  REQUIRE(type.serialize(&m, &payload));
  return {payload.data, payload.data + payload.length};
}

template <typename Type>
bool Deserialize(Type& type, const std::vector<uint8_t>& bytes, Bearing* out) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  return type.deserialize(&payload, out);
}

// A Bearing whose `accepted` byte is 2: the one byte in which the samples with accepted false and true differ.
std::vector<uint8_t> BadBoolBearing() {
  Bearing m;
  m.robot("rx");
  m.neighbour("tx2");
  m.accepted(false);
  std::vector<uint8_t> bytes = Serialize(m);
  m.accepted(true);
  const std::vector<uint8_t> accepted = Serialize(m);
  REQUIRE(accepted.size() == bytes.size());
  std::size_t differ = 0, at = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    if (bytes[i] != accepted[i]) ++differ, at = i;
  }
  REQUIRE(differ == 1);
  bytes[at] = 2;
  return bytes;
}

}  // namespace

TEST_CASE("A sample with a bool byte other than 0 or 1 is dropped, not thrown out of the reader") {
  const std::vector<uint8_t> bytes = BadBoolBearing();
  Bearing out;
  BearingPubSubType generated;
  CHECK_THROWS_AS(Deserialize(generated, bytes, &out), eprosima::fastcdr::exception::BadParamException);
  wsr::dds::CheckedPubSubType<BearingPubSubType> checked;
  CHECK_FALSE(Deserialize(checked, bytes, &out));
}

TEST_CASE("A sample with a non-zero first encapsulation byte is dropped, a good one still arrives") {
  Bearing m;
  m.robot("rx");
  m.azimuth_rad(0.25);
  std::vector<uint8_t> bytes = Serialize(m);
  wsr::dds::CheckedPubSubType<BearingPubSubType> checked;
  Bearing out;
  REQUIRE(Deserialize(checked, bytes, &out));
  CHECK(out.robot() == "rx");
  CHECK(out.azimuth_rad() == 0.25);
  bytes[0] = 1;
  CHECK_FALSE(Deserialize(checked, bytes, &out));
}

TEST_CASE("A sample larger than its type's bound is refused and counted, the largest real CSI frame is not") {
  // The largest CSI frame a capture can publish: a record body of csi::kMaxRecordLength (4096) bytes.
  wsr_msgs::msg::CsiFrame frame;
  frame.robot("rx");
  frame.header().frame_id("base_link");
  frame.peer_mac("00:21:6A:3F:17:5A");
  frame.payload(std::vector<uint8_t>(4096, 7));
  wsr::dds::CheckedPubSubType<wsr_msgs::msg::CsiFramePubSubType> checked;
  CHECK(checked.m_typeSize == wsr::dds::MaxSampleBytes("wsr_msgs::msg::dds_::CsiFrame_"));
  auto round_trip = [&](wsr_msgs::msg::CsiFrame& f) {
    wsr_msgs::msg::CsiFramePubSubType plain;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(plain.getSerializedSizeProvider(&f)());
    REQUIRE(plain.serialize(&f, &payload));
    wsr_msgs::msg::CsiFrame out;
    return std::make_pair(payload.length, checked.deserialize(&payload, &out));
  };
  const auto [largest_bytes, largest_ok] = round_trip(frame);
  CHECK(largest_bytes <= checked.m_typeSize);
  CHECK(largest_ok);
  CHECK(checked.oversized() == 0);
  // 32 MB, as the attack sent four of.
  frame.payload(std::vector<uint8_t>(32u << 20, 7));
  const auto [big_bytes, big_ok] = round_trip(frame);
  CHECK(big_bytes > checked.m_typeSize);
  CHECK_FALSE(big_ok);
  CHECK(checked.oversized() == 1);
}
