#pragma once
// Per-link CSI: a content filter that passes only the frames of one transmitter.
//
// Robot j's CSI topic carries every frame j captured, from every robot on the channel; robot i's
// pairing-service needs only the reverse frames of its own packets (peer_mac = i's MAC). Readers of a
// neighbour's stream therefore subscribe through a ContentFilteredTopic of class kCsiPeerFilterClass,
// whose factory every participant of ours registers. The readers evaluate it (the CSI writers do not
// filter: Fast DDS 2.9.1 stalls a writer that filters for many readers, docs/dds.md pitfall 20), so a frame
// of another link is dropped inside Fast DDS before it is deserialized or queued. docs/dds.md, "Per-link CSI".

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <fastdds/dds/topic/IContentFilter.hpp>
#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace wsr::dds {

inline constexpr const char* kCsiPeerFilterClass = "WSR_CSI_PEER_MAC";
inline constexpr const char* kCsiPeerFilterExpression = "peer_mac = %0";  // %0: "00:21:6A:3F:17:5A"

// The peer_mac field of a serialized wsr_msgs/CsiFrame (CDR, encapsulation first), read in place without
// deserializing the payload (a view into it); nullopt when the bytes are not a CsiFrame prefix (short, bad
// lengths).
std::optional<std::string_view> PeerMacOfCsiPayload(const eprosima::fastrtps::rtps::SerializedPayload_t& payload);

// Creates filters for kCsiPeerFilterClass on the CsiFrame type: the expression must be
// kCsiPeerFilterExpression, its one parameter a MAC address (any case). Stateless: one instance serves
// every participant of the process (CsiPeerFilterFactoryInstance).
// Filter evaluations in this process, for the status counters: once per frame and filtered reader.
uint64_t CsiPeerFilterEvaluations();

class CsiPeerFilterFactory : public eprosima::fastdds::dds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char* filter_class_name, const char* type_name,
                                     const eprosima::fastdds::dds::TopicDataType* data_type,
                                     const char* filter_expression, const ParameterSeq& filter_parameters,
                                     eprosima::fastdds::dds::IContentFilter*& filter_instance) override;
  ReturnCode_t delete_content_filter(const char* filter_class_name,
                                     eprosima::fastdds::dds::IContentFilter* filter_instance) override;
};
CsiPeerFilterFactory& CsiPeerFilterFactoryInstance();

}  // namespace wsr::dds
