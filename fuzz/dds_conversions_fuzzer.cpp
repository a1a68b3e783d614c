// Every wire type our services read, from arbitrary bytes: CDR-deserialized as a Fast DDS reader does,
// then through our From*Msg validation. Input: [type][CDR bytes], type = byte % kWireTypes
// (dds_wire_types.hpp). A sample that does not deserialize is dropped; one that does must convert or be
// rejected with a message, never crash or allocate beyond the input's size, and serialize again.
#include <cmath>
#include <string>

#include "dds_wire_types.hpp"
#include "fuzz_support.hpp"
#include "wsr/dds/conversions.hpp"

namespace {

using wsr::fuzz::Violated;
namespace msgs = wsr_msgs::msg;

// Deserializes, runs 'convert' (which returns whether the sample was accepted) and serializes again.
template <typename PubSub, typename Msg, typename Convert>
void Receive(const uint8_t* data, std::size_t size, Convert convert) {
  Msg msg;
  if (!wsr::fuzz::Deserialize<PubSub>(data, size, &msg)) return;
  std::string error;
  const bool accepted = convert(msg, &error);
  if (!accepted && error.empty()) Violated("a sample was rejected without a message");
  if (wsr::fuzz::Serialize<PubSub>(msg).empty()) Violated("a received sample does not serialize again");
}

void CheckTime(const builtin_interfaces::msg::Time& t) {
  (void)wsr::dds::FromTimeMsg(t);
  (void)wsr::dds::TimeToNs(t);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const auto type = static_cast<wsr::fuzz::WireType>(data[0] % wsr::fuzz::kWireTypes);
  const uint8_t* cdr = data + 1;
  const std::size_t n = size - 1;
  using wsr::fuzz::WireType;
  switch (type) {
    case WireType::kCsiFrame: {
      Receive<msgs::CsiFramePubSubType, msgs::CsiFrame>(cdr, n, [](const msgs::CsiFrame& m, std::string* error) {
        CheckTime(m.header().stamp());
        const wsr::dds::CsiFrameDecode d = wsr::dds::FromCsiFrameMsg(m);
        *error = d.error;
        if (d.record && d.record->iq.size() != static_cast<std::size_t>(2 * 30 * d.record->Streams())) {
          Violated("a decoded frame has the wrong number of I/Q values");
        }
        return d.record.has_value();
      });
      break;
    }
    case WireType::kPoseStamped:
      Receive<geometry_msgs::msg::PoseStampedPubSubType, geometry_msgs::msg::PoseStamped>(
          cdr, n, [](const geometry_msgs::msg::PoseStamped& m, std::string* error) {
            const auto pose = wsr::dds::FromPoseMsg(m, error);
            if (pose && (!std::isfinite(pose->t_s) || !pose->position_m.allFinite())) Violated("non-finite pose");
            return pose.has_value();
          });
      break;
    case WireType::kOdometry:
      Receive<nav_msgs::msg::OdometryPubSubType, nav_msgs::msg::Odometry>(
          cdr, n, [](const nav_msgs::msg::Odometry& m, std::string* error) {
            const auto pose = wsr::dds::FromOdometryMsg(m, error);
            if (pose && (!std::isfinite(pose->t_s) || !pose->position_m.allFinite())) Violated("non-finite pose");
            return pose.has_value();
          });
      break;
    case WireType::kLinkWindow:
      Receive<msgs::LinkWindowPubSubType, msgs::LinkWindow>(cdr, n, [](const msgs::LinkWindow& m, std::string* error) {
        const auto window = wsr::dds::FromLinkWindowMsg(m, error);
        if (window && window->packets.size() != m.packet_time_s().size()) Violated("pairs lost in conversion");
        return window.has_value();
      });
      break;
    case WireType::kBearingRequest:
      Receive<msgs::BearingRequestPubSubType, msgs::BearingRequest>(
          cdr, n, [](const msgs::BearingRequest& m, std::string* error) {
            return wsr::dds::FromBearingRequestMsg(m, error).has_value();
          });
      break;
    case WireType::kBearing:
      Receive<msgs::BearingPubSubType, msgs::Bearing>(cdr, n, [](const msgs::Bearing& m, std::string* error) {
        CheckTime(m.window_start());
        CheckTime(m.last_packet_received());
        return wsr::dds::FromBearingMsg(m, error).has_value();
      });
      break;
    case WireType::kServiceStatus:
      Receive<msgs::ServiceStatusPubSubType, msgs::ServiceStatus>(
          cdr, n, [](const msgs::ServiceStatus& m, std::string* error) {
            return wsr::dds::FromServiceStatusMsg(m, error).has_value();
          });
      break;
    case WireType::kRequesterToken:
      Receive<msgs::RequesterTokenPubSubType, msgs::RequesterToken>(
          cdr, n, [](const msgs::RequesterToken& m, std::string* error) {
            return wsr::dds::FromTokenMsg(m, error).has_value();
          });
      break;
    case WireType::kLocalization:  // read by the CLI as it comes (no conversion)
      Receive<msgs::LocalizationPubSubType, msgs::Localization>(cdr, n, [](const msgs::Localization& m, std::string*) {
        CheckTime(m.header().stamp());
        return true;
      });
      break;
    case WireType::kAoaProfile:
      Receive<msgs::AoaProfilePubSubType, msgs::AoaProfile>(cdr, n, [](const msgs::AoaProfile& m, std::string*) {
        CheckTime(m.header().stamp());
        return true;
      });
      break;
  }
  return 0;
}
