#pragma once
// The type support every participant of ours registers: the fastddsgen PubSubType with
//  - a deserialize() that cannot throw. The generated one returns false only for a sample too short for its
//    type; a sample with a malformed value (a bool byte other than 0 or 1, a non-zero first encapsulation
//    byte) makes Fast CDR throw BadParamException out of it, through DataReader::take_next_sample() in Fast
//    DDS's listener thread, which ends the process: any participant on the domain could stop a service with
//    one datagram (found by fuzz/dds_conversions_fuzzer.cpp). Here such a sample is dropped like a short one.
//  - a bound on the serialized sample (MaxSampleBytes): the type's m_typeSize, which Fast DDS makes the size
//    of every payload of a reader in PREALLOCATED_MEMORY_MODE (Participant::CreateReader sets it). A larger
//    sample, fragmented or not, then finds no buffer large enough and is discarded by the RTPS reader before
//    anything of its size is allocated (docs/dds.md, pitfall 17). deserialize() checks the bound again for a
//    reader that runs in another memory mode.

#include <atomic>
#include <cstdint>
#include <string>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace wsr::dds {

// The largest sample (CDR bytes, 4-byte encapsulation included) our readers take of a type, by its
// registered name; each bound, and why, is in docs/dds.md "Sample size bounds".
inline uint32_t MaxSampleBytes(const std::string& dds_type_name) {
  constexpr uint32_t kKiB = 1024, kMiB = 1024 * 1024;
  struct Bound {
    const char* name;
    uint32_t bytes;
  };
  static constexpr Bound kBounds[] = {
      {"wsr_msgs::msg::dds_::CsiFrame_", 8 * kKiB},  // a record body is at most 4096 B (csi::kMaxRecordLength)
      {"geometry_msgs::msg::dds_::PoseStamped_", 4 * kKiB},
      {"nav_msgs::msg::dds_::Odometry_", 4 * kKiB},
      {"wsr_msgs::msg::dds_::LinkWindow_", 32 * kMiB},  // 50000 pairs x 512 B + 100000 poses x 32 B
      {"wsr_msgs::msg::dds_::BearingRequest_", 4 * kKiB},
      {"wsr_msgs::msg::dds_::Bearing_", 64 * kKiB},
      {"wsr_msgs::msg::dds_::AoaProfile_", 128 * kMiB},  // 7200 x 3600 float32 bins
      {"wsr_msgs::msg::dds_::Localization_", 64 * kKiB},
      {"geometry_msgs::msg::dds_::PoseWithCovarianceStamped_", 4 * kKiB},
      {"wsr_msgs::msg::dds_::ServiceStatus_", 64 * kKiB},
      {"wsr_msgs::msg::dds_::RequesterToken_", 4 * kKiB},
      {"visualization_msgs::msg::dds_::MarkerArray_", 16 * kMiB},
  };
  for (const Bound& b : kBounds) {
    if (dds_type_name == b.name) return b.bytes;
  }
  return 1 * kMiB;
}

template <typename PubSub>
class CheckedPubSubType : public PubSub {
 public:
  CheckedPubSubType() { this->m_typeSize = MaxSampleBytes(this->getName()); }

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (payload->length > this->m_typeSize) {
      oversized_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    try {
      return PubSub::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
  // Samples refused here for their size (only a reader outside PREALLOCATED_MEMORY_MODE gets them).
  uint64_t oversized() const { return oversized_.load(std::memory_order_relaxed); }

 private:
  std::atomic<uint64_t> oversized_{0};
};

}  // namespace wsr::dds
