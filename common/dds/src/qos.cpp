#include "wsr/dds/qos.hpp"

#include <vector>

#include "wsr_idl/type_hashes.hpp"

namespace wsr::dds {
namespace {

using eprosima::fastdds::dds::DataReaderQos;
using eprosima::fastdds::dds::DataWriterQos;

struct Choice {
  bool reliable;
  bool transient_local;
  int depth;
  bool large;  // samples of hundreds of KB: no heartbeat piggyback (docs/dds.md, pitfall 9)
};

// The per-topic table that docs/dds.md and deploy/dds/*.xml restate.
Choice ChoiceFor(TopicKind kind) {
  switch (kind) {
    case TopicKind::kCsi:
      return {true, false, 4096, false};
    case TopicKind::kPose:
      return {true, false, 256, false};
    case TopicKind::kOdometry:
      return {false, false, 100, false};
    case TopicKind::kLinkWindow:
      return {true, true, 16, true};
    case TopicKind::kBearingRequest:
      return {true, true, 64, false};
    case TopicKind::kBearing:
      return {true, true, 64, false};
    case TopicKind::kAoaProfile:
      return {true, false, 4, true};
    case TopicKind::kLocalization:
      return {true, true, 8, false};
    case TopicKind::kPoseEstimate:
      return {true, true, 8, false};
    case TopicKind::kStatus:
      return {true, true, 4, false};
    case TopicKind::kStatusFeed:
      // Reader only. Each pairing-service follows every service's status (n services x n robots): reliable,
      // each pair kept a 100 ms HEARTBEAT/ACKNACK exchange and a durable reader its VOLATILE companion, which
      // on a starved 20-robot host overflowed the sockets (docs/dds.md, "Discovery at scale"). A lost
      // heartbeat is replaced a second later.
      return {false, false, 4, false};
    case TopicKind::kRequesterToken:
      return {true, true, 4, false};
    case TopicKind::kMarkers:
      return {true, true, 1, false};
  }
  return {true, false, 10, false};
}

template <typename Qos>
void ApplyCommon(Qos& qos, const Choice& c) {
  qos.reliability().kind = c.reliable ? eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS
                                      : eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = c.transient_local ? eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS
                                            : eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = c.depth;
  // Unkeyed topics have one instance; the limits must admit the depth.
  qos.resource_limits().max_instances = 1;
  qos.resource_limits().max_samples_per_instance = c.depth;
  qos.resource_limits().max_samples = c.depth;
  qos.resource_limits().allocated_samples = c.depth < 64 ? c.depth : 64;
}

void SetUserDataIfEmpty(eprosima::fastdds::dds::UserDataQosPolicy& user_data, const std::string& value) {
  if (!user_data.empty() || value.empty()) return;
  user_data.setValue(std::vector<eprosima::fastrtps::rtps::octet>(value.begin(), value.end()));
}

}  // namespace

const char* ProfileName(TopicKind kind) {
  switch (kind) {
    case TopicKind::kCsi:
      return "wsr.csi";
    case TopicKind::kPose:
      return "wsr.pose";
    case TopicKind::kOdometry:
      return "wsr.odometry";
    case TopicKind::kStatusFeed:
      return "wsr.status_feed";
    case TopicKind::kLinkWindow:
      return "wsr.link_window";
    case TopicKind::kBearingRequest:
      return "wsr.bearing_request";
    case TopicKind::kBearing:
      return "wsr.bearing";
    case TopicKind::kAoaProfile:
      return "wsr.aoa_profile";
    case TopicKind::kLocalization:
      return "wsr.localization";
    case TopicKind::kPoseEstimate:
      return "wsr.pose_estimate";
    case TopicKind::kStatus:
      return "wsr.status";
    case TopicKind::kRequesterToken:
      return "wsr.requester_token";
    case TopicKind::kMarkers:
      return "wsr.markers";
  }
  return "wsr.unknown";
}

DataWriterQos DefaultWriterQos(TopicKind kind) {
  const Choice c = ChoiceFor(kind);
  DataWriterQos qos;
  ApplyCommon(qos, c);
  // A best-effort topic still gets a reliable writer: it matches readers of either kind.
  qos.reliability().kind = eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  qos.reliable_writer_qos().disable_heartbeat_piggyback = c.large;
  // Faster repair of lost fragments than the 3 s default heartbeat.
  qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100000000);
  // Each sample's own size, freed once it leaves the history: in the default (preallocated) modes every
  // payload would be at least the type's bound (CheckedPubSubType), 32 MB for a link window.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  return qos;
}

DataReaderQos DefaultReaderQos(TopicKind kind) {
  const Choice c = ChoiceFor(kind);
  DataReaderQos qos;
  ApplyCommon(qos, c);
  // Readers preallocate payloads of the type's bound (Participant::CreateReader): for the large kinds only
  // one up front (the pool grows to the depth as needed), not 16 x 32 MB of address space.
  if (c.large) qos.resource_limits().allocated_samples = 1;
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
  return qos;
}

std::string TypeHashUserData(const std::string& dds_type_name) {
  for (const auto& entry : wsr_idl::kTypeHashes) {
    if (dds_type_name == entry.dds_type_name) return std::string("typehash=") + entry.rihs01 + ";";
  }
  return "";
}

void SetTypeHashUserData(DataWriterQos& qos, const std::string& dds_type_name) {
  SetUserDataIfEmpty(qos.user_data(), TypeHashUserData(dds_type_name));
}

void SetTypeHashUserData(DataReaderQos& qos, const std::string& dds_type_name) {
  SetUserDataIfEmpty(qos.user_data(), TypeHashUserData(dds_type_name));
}

}  // namespace wsr::dds
