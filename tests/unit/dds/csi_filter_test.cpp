// The per-link CSI filter (common/dds csi_filter.hpp) on payloads serialized by the generated type
// support, the reference for the CDR layout it reads: it finds exactly the peer_mac that was written,
// keeps only that transmitter's frames, never reads past a truncated payload, and its factory refuses
// what it cannot filter by name.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "wsr/dds/csi_filter.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr_idl/wsr_interfacesPubSubTypes.h"

namespace {

namespace wd = wsr::dds;
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

eprosima::fastrtps::rtps::SerializedPayload_t Serialize(const wsr_msgs::msg::CsiFrame& f) {
  wsr_msgs::msg::CsiFramePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      type.getSerializedSizeProvider(const_cast<wsr_msgs::msg::CsiFrame*>(&f))());
  REQUIRE(type.serialize(const_cast<wsr_msgs::msg::CsiFrame*>(&f), &payload));
  return payload;
}

wsr_msgs::msg::CsiFrame Frame(const std::string& peer_mac, const std::string& frame_id = "rx/base_link") {
  wsr_msgs::msg::CsiFrame f;
  f.header().frame_id(frame_id);
  f.header().stamp().sec(1624839918);
  f.robot("rx");
  f.frame_seq(77);
  f.source_kind(2);
  f.format(1);  // odd-sized fields before the string: its alignment is the generated code's
  f.peer_mac(peer_mac);
  f.packet_id(4242);
  f.payload(std::vector<uint8_t>(213, 0x5A));
  return f;
}

fdds::IContentFilter* Create(const char* cls, const char* type, const char* expression,
                             const std::vector<const char*>& params, ReturnCode_t* rc) {
  fdds::LoanableSequence<const char*> seq(static_cast<fdds::LoanableSequence<const char*>::size_type>(params.size()));
  seq.length(static_cast<fdds::LoanableSequence<const char*>::size_type>(params.size()));
  for (std::size_t i = 0; i < params.size(); ++i)
    seq[static_cast<fdds::LoanableSequence<const char*>::size_type>(i)] = params[i];
  fdds::IContentFilter* filter = nullptr;
  *rc = wd::CsiPeerFilterFactoryInstance().create_content_filter(cls, type, nullptr, expression, seq, filter);
  return filter;
}

constexpr const char* kType = "wsr_msgs::msg::dds_::CsiFrame_";

}  // namespace

TEST_CASE("The peer_mac read from a serialized CsiFrame is the one written, whatever precedes it") {
  for (const std::string& frame_id : std::vector<std::string>{"", "b", "rx/base_link", std::string(300, 'x')}) {
    for (const std::string& mac : std::vector<std::string>{"", "00:21:6A:3F:17:5A", "not a mac"}) {
      // The view points into the payload: it must outlive the check (ASan found a temporary here).
      const auto payload = Serialize(Frame(mac, frame_id));
      const auto peer = wd::PeerMacOfCsiPayload(payload);
      REQUIRE(peer);
      CHECK(*peer == mac);
    }
  }
}

TEST_CASE("A truncated or garbage CsiFrame payload yields no peer_mac and never reads past its end") {
  const auto whole = Serialize(Frame("00:21:6A:3F:17:5A"));
  // Cut before the end of peer_mac: every shorter prefix is refused (Fast CDR checks each length).
  const auto full = wd::PeerMacOfCsiPayload(whole);
  REQUIRE(full);
  std::size_t first_ok = whole.length;
  for (uint32_t n = 0; n <= whole.length; ++n) {
    eprosima::fastrtps::rtps::SerializedPayload_t cut(n);
    std::copy(whole.data, whole.data + n, cut.data);
    cut.length = n;
    const auto peer = wd::PeerMacOfCsiPayload(cut);
    if (peer) {
      CHECK(*peer == *full);
      first_ok = std::min<std::size_t>(first_ok, n);
    }
  }
  // Encapsulation 4 + stamp 8 + frame_id (4 + 13 chars with NUL) + pad 3 + robot (4 + 3) + pad 1
  // + frame_seq 4 + 2 uint8 + pad 2 + peer_mac (4 + 18) = 70 bytes.
  CHECK(first_ok == 70);
  eprosima::fastrtps::rtps::SerializedPayload_t garbage(64);
  std::fill(garbage.data, garbage.data + 64, 0xFF);  // string lengths of 4 GB
  garbage.length = 64;
  CHECK_FALSE(wd::PeerMacOfCsiPayload(garbage));
}

TEST_CASE("The CSI peer filter keeps exactly one transmitter's frames, the MAC in any case") {
  ReturnCode_t rc;
  fdds::IContentFilter* filter =
      Create(wd::kCsiPeerFilterClass, kType, wd::kCsiPeerFilterExpression, {"00:21:6a:3f:17:5a"}, &rc);
  REQUIRE(rc == ReturnCode_t::RETCODE_OK);
  REQUIRE(filter != nullptr);
  const fdds::IContentFilter::FilterSampleInfo info;
  const eprosima::fastrtps::rtps::GUID_t reader;
  const uint64_t before = wd::CsiPeerFilterEvaluations();
  CHECK(filter->evaluate(Serialize(Frame("00:21:6A:3F:17:5A")), info, reader));
  CHECK(filter->evaluate(Serialize(Frame("00:21:6a:3f:17:5a")), info, reader));
  CHECK_FALSE(filter->evaluate(Serialize(Frame("00:21:6A:30:D2:3C")), info, reader));
  CHECK_FALSE(filter->evaluate(Serialize(Frame("")), info, reader));  // stock records name no transmitter
  CHECK_FALSE(filter->evaluate(Serialize(Frame("garbage")), info, reader));
  CHECK(wd::CsiPeerFilterEvaluations() - before == 5);
  // A parameter update (expression nullptr) retargets the same instance.
  fdds::LoanableSequence<const char*> seq(1);
  seq.length(1);
  seq[0] = "00:21:6A:30:D2:3C";
  REQUIRE(wd::CsiPeerFilterFactoryInstance().create_content_filter(wd::kCsiPeerFilterClass, kType, nullptr, nullptr,
                                                                   seq, filter) == ReturnCode_t::RETCODE_OK);
  CHECK(filter->evaluate(Serialize(Frame("00:21:6A:30:D2:3C")), info, reader));
  CHECK_FALSE(filter->evaluate(Serialize(Frame("00:21:6A:3F:17:5A")), info, reader));
  CHECK(wd::CsiPeerFilterFactoryInstance().delete_content_filter(wd::kCsiPeerFilterClass, filter) ==
        ReturnCode_t::RETCODE_OK);
}

TEST_CASE("The CSI peer filter factory refuses another class, type, expression or a bad MAC") {
  ReturnCode_t rc;
  CHECK(Create("DDSSQL", kType, wd::kCsiPeerFilterExpression, {"00:21:6A:3F:17:5A"}, &rc) == nullptr);
  CHECK(rc == ReturnCode_t::RETCODE_BAD_PARAMETER);
  CHECK(Create(wd::kCsiPeerFilterClass, "wsr_msgs::msg::dds_::Bearing_", wd::kCsiPeerFilterExpression,
               {"00:21:6A:3F:17:5A"}, &rc) == nullptr);
  CHECK(rc == ReturnCode_t::RETCODE_BAD_PARAMETER);
  CHECK(Create(wd::kCsiPeerFilterClass, kType, "robot = %0", {"00:21:6A:3F:17:5A"}, &rc) == nullptr);
  CHECK(rc == ReturnCode_t::RETCODE_BAD_PARAMETER);
  CHECK(Create(wd::kCsiPeerFilterClass, kType, wd::kCsiPeerFilterExpression, {"00:21:6A:3F:17"}, &rc) == nullptr);
  CHECK(rc == ReturnCode_t::RETCODE_BAD_PARAMETER);
  CHECK(Create(wd::kCsiPeerFilterClass, kType, wd::kCsiPeerFilterExpression, {}, &rc) == nullptr);
  CHECK(rc == ReturnCode_t::RETCODE_BAD_PARAMETER);
  CHECK(Create(wd::kCsiPeerFilterClass, kType, nullptr, {"00:21:6A:3F:17:5A"}, &rc) == nullptr);  // update of nothing
  CHECK(rc == ReturnCode_t::RETCODE_BAD_PARAMETER);
}
