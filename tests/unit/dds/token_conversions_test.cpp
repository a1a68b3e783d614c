// Requester-token conversions (wsr/dds/conversions.hpp): every field of the arbiter's sample reaches
// the IDL type and back, the lease travels in whole µs held to the u32 field, and samples no requester
// could have sent are refused with the field named. Expected values follow from the IDL's field
// definitions (idl/wsr_msgs/msg/RequesterToken.msg).
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

#include "wsr/dds/conversions.hpp"

using wsr::capture::TokenMessage;
using wsr::capture::TokenOrigin;

namespace {

TokenMessage Sample() {
  TokenMessage m;
  m.channel = 108;
  m.sender = "D";
  m.sender_wants = true;
  m.seq = 5'000'000'000ULL;  // beyond 32 bits: the field is u64
  m.holder = "A";
  m.origin = TokenOrigin::kHandover;
  m.lease_remaining_ns = 437'250'999;  // 437 250.999 µs
  return m;
}

}  // namespace

TEST_CASE("token conversions: every field survives the wire, the lease in whole microseconds") {
  const int64_t stamp_ns = 1'624'839'918'625'254'000;
  const wsr_msgs::msg::RequesterToken msg = wsr::dds::ToTokenMsg(Sample(), stamp_ns);
  CHECK(msg.header().frame_id() == "D");
  CHECK(wsr::dds::TimeToNs(msg.header().stamp()) == stamp_ns);
  CHECK(msg.channel() == 108);
  CHECK(msg.sender() == "D");
  CHECK(msg.sender_wants());
  CHECK(msg.seq() == 5'000'000'000ULL);
  CHECK(msg.holder() == "A");
  CHECK(msg.origin() == 2);  // 0 FREE, 1 CLAIM, 2 HANDOVER
  CHECK(msg.lease_remaining_us() == 437'250u);

  std::string error;
  const auto back = wsr::dds::FromTokenMsg(msg, &error);
  REQUIRE(back);
  CHECK(error.empty());
  CHECK(back->channel == 108);
  CHECK(back->sender == "D");
  CHECK(back->sender_wants);
  CHECK(back->seq == 5'000'000'000ULL);
  CHECK(back->holder == "A");
  CHECK(back->origin == TokenOrigin::kHandover);
  CHECK(back->lease_remaining_ns == 437'250'000);  // the sub-µs part does not travel
}

TEST_CASE("token conversions: a free token has no holder, and the lease is held to the u32 field") {
  TokenMessage m = Sample();
  m.holder = "";
  m.origin = TokenOrigin::kFree;
  m.lease_remaining_ns = 5'000'000'000'000;  // 5000 s > 2^32 - 1 µs (4294.97 s)
  const auto msg = wsr::dds::ToTokenMsg(m, 0);
  CHECK(msg.holder().empty());
  CHECK(msg.origin() == 0);
  CHECK(msg.lease_remaining_us() == UINT32_MAX);
  m.lease_remaining_ns = -1;  // never negative on the wire
  CHECK(wsr::dds::ToTokenMsg(m, 0).lease_remaining_us() == 0u);
}

TEST_CASE("token conversions: samples no requester could have sent are refused, naming the field") {
  std::string error;
  wsr_msgs::msg::RequesterToken no_sender = wsr::dds::ToTokenMsg(Sample(), 0);
  no_sender.sender("");
  CHECK_FALSE(wsr::dds::FromTokenMsg(no_sender, &error));
  CHECK(error == "sender is empty");

  wsr_msgs::msg::RequesterToken bad_origin = wsr::dds::ToTokenMsg(Sample(), 0);
  bad_origin.origin(3);
  CHECK_FALSE(wsr::dds::FromTokenMsg(bad_origin, &error));
  CHECK(error == "origin 3 is not 0, 1 or 2");
}
