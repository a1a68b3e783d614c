#pragma once
// The type support every participant of ours registers: the fastddsgen PubSubType with a deserialize()
// that cannot throw. The generated one returns false only for a sample too short for its type; a sample
// with a malformed value (a bool byte other than 0 or 1, a non-zero first encapsulation byte) makes Fast
// CDR throw BadParamException out of it, through DataReader::take_next_sample() in Fast DDS's listener
// thread, which ends the process: any participant on the domain could stop a service with one datagram
// (found by fuzz/dds_conversions_fuzzer.cpp). Here such a sample is dropped like a short one.

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace wsr::dds {

template <typename PubSub>
class CheckedPubSubType : public PubSub {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSub::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace wsr::dds
