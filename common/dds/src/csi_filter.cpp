#include "wsr/dds/csi_filter.hpp"

#include <atomic>
#include <cctype>
#include <cstring>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include "wsr/csi/csi_record.hpp"

namespace wsr::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

constexpr const char* kCsiFrameTypeName = "wsr_msgs::msg::dds_::CsiFrame_";
std::atomic<uint64_t> g_evaluations{0};

class CsiPeerFilter final : public fdds::IContentFilter {
 public:
  explicit CsiPeerFilter(const csi::MacAddress& mac) : mac_text_(csi::FormatMac(mac)) {}
  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo&, const GUID_t&) const override {
    g_evaluations.fetch_add(1, std::memory_order_relaxed);
    // The canonical text in any case, as FromCsiFrameMsg accepts it; a frame with no or another
    // transmitter (stock records: "") is not ours. No allocation: this runs per frame and filtered reader.
    const std::optional<std::string_view> peer = PeerMacOfCsiPayload(payload);
    if (!peer || peer->size() != mac_text_.size()) return false;
    for (std::size_t i = 0; i < mac_text_.size(); ++i) {
      if (std::toupper(static_cast<unsigned char>((*peer)[i])) != mac_text_[i]) return false;
    }
    return true;
  }
  void set_mac(const csi::MacAddress& mac) { mac_text_ = csi::FormatMac(mac); }

 private:
  std::string mac_text_;  // csi::FormatMac: upper case
};

// A CDR string (uint32 length with its terminating NUL, then the bytes) as a view into the buffer;
// nullopt when its length runs past the end.
std::optional<std::string_view> ReadStringView(eprosima::fastcdr::Cdr& cdr) {
  uint32_t length = 0;
  cdr >> length;
  char* start = cdr.getCurrentPosition();
  if (length == 0) return std::string_view(start, 0);
  // A non-owning buffer cannot grow: false past the end. The last byte is read, not jumped: after a 4-byte
  // read Fast CDR 1.0 skips the alignment of the next 4-byte field, which a jump does not reset.
  if (!cdr.jump(length - 1)) return std::nullopt;
  char last = 0;
  cdr >> last;
  return std::string_view(start, last == '\0' ? length - 1 : length);
}

}  // namespace

std::optional<std::string_view> PeerMacOfCsiPayload(const eprosima::fastrtps::rtps::SerializedPayload_t& payload) {
  if (payload.data == nullptr || payload.length < 4) return std::nullopt;
  // The fields before peer_mac, in the generated serializer's order (wsr_msgs/CsiFrame.msg):
  // header {stamp {int32 sec, uint32 nanosec}, string frame_id}, string robot, uint32 frame_seq,
  // uint8 source_kind, uint8 format. Fast CDR checks every fixed-size read against the bytes left.
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.length);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    int32_t sec = 0;
    uint32_t nanosec = 0, frame_seq = 0;
    uint8_t source_kind = 0, format = 0;
    cdr >> sec >> nanosec;
    if (!ReadStringView(cdr) || !ReadStringView(cdr)) return std::nullopt;  // frame_id, robot
    cdr >> frame_seq >> source_kind >> format;
    return ReadStringView(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return std::nullopt;
  }
}

ReturnCode_t CsiPeerFilterFactory::create_content_filter(const char* filter_class_name, const char* type_name,
                                                         const fdds::TopicDataType*, const char* filter_expression,
                                                         const ParameterSeq& filter_parameters,
                                                         fdds::IContentFilter*& filter_instance) {
  if (filter_class_name == nullptr || std::strcmp(filter_class_name, kCsiPeerFilterClass) != 0 ||
      type_name == nullptr || std::strcmp(type_name, kCsiFrameTypeName) != 0) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  // nullptr expression: an update of the parameters of an existing filter.
  if (filter_expression == nullptr ? filter_instance == nullptr
                                   : std::strcmp(filter_expression, kCsiPeerFilterExpression) != 0) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  if (filter_parameters.length() != 1 || filter_parameters[0] == nullptr) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  const std::optional<csi::MacAddress> mac = csi::ParseMac(filter_parameters[0]);
  if (!mac) return ReturnCode_t::RETCODE_BAD_PARAMETER;
  if (filter_instance != nullptr) {
    static_cast<CsiPeerFilter*>(filter_instance)->set_mac(*mac);
  } else {
    filter_instance = new CsiPeerFilter(*mac);
  }
  return ReturnCode_t::RETCODE_OK;
}

ReturnCode_t CsiPeerFilterFactory::delete_content_filter(const char* filter_class_name,
                                                         fdds::IContentFilter* filter_instance) {
  if (filter_class_name == nullptr || std::strcmp(filter_class_name, kCsiPeerFilterClass) != 0) {
    return ReturnCode_t::RETCODE_BAD_PARAMETER;
  }
  delete static_cast<CsiPeerFilter*>(filter_instance);
  return ReturnCode_t::RETCODE_OK;
}

uint64_t CsiPeerFilterEvaluations() { return g_evaluations.load(std::memory_order_relaxed); }

CsiPeerFilterFactory& CsiPeerFilterFactoryInstance() {
  static CsiPeerFilterFactory factory;
  return factory;
}

}  // namespace wsr::dds
