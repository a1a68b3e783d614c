#pragma once
// The wire types our DDS readers take, numbered for the DDS harness's first input byte (the seed writer
// uses the same numbers), and the CDR step both share: bytes to a sample exactly as our Fast DDS readers
// do it (the type support our participants register, wsr/dds/checked_type.hpp, on a SerializedPayload_t)
// and back.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "wsr/dds/checked_type.hpp"
#include "wsr_idl/wsr_interfacesPubSubTypes.h"

namespace wsr::fuzz {

enum class WireType : uint8_t {
  kCsiFrame,
  kPoseStamped,
  kOdometry,
  kLinkWindow,
  kBearingRequest,
  kBearing,
  kServiceStatus,
  kRequesterToken,
  kLocalization,
  kAoaProfile,
};
inline constexpr int kWireTypes = 10;

// False when the bytes are not a sample of the type (what the reader drops).
template <typename PubSub, typename Msg>
bool Deserialize(const uint8_t* data, std::size_t size, Msg* msg) {
  wsr::dds::CheckedPubSubType<PubSub> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(std::max<std::size_t>(size, 1)));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<uint32_t>(size);
  return type.deserialize(&payload, msg);
}

// The CDR bytes (encapsulation header included) a writer sends for 'msg'; empty on failure.
template <typename PubSub, typename Msg>
std::vector<uint8_t> Serialize(Msg& msg) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  if (!type.serialize(&msg, &payload)) return {};
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

}  // namespace wsr::fuzz
