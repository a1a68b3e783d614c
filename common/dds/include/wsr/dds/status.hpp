#pragma once
// The status heartbeat every service publishes on rt/wsr/status: state, counters, service-specific
// counters. Counters are atomics so that any thread may bump them.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "wsr/core/clock.hpp"
#include "wsr/dds/codes.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr_idl/wsr_interfacesPubSubTypes.h"

namespace wsr::dds {

struct ServiceCounters {
  std::atomic<uint64_t> received{0};
  std::atomic<uint64_t> published{0};
  std::atomic<uint64_t> dropped{0};   // malformed / out of range
  std::atomic<uint64_t> rejected{0};  // valid but refused
  std::atomic<uint64_t> errors{0};
};

class StatusReporter {
 public:
  StatusReporter(Participant& participant, std::string robot, std::string service);
  ServiceCounters& counters() { return counters_; }
  // Sets a named service-specific counter (shown by `wsr status`).
  void SetCounter(const std::string& name, uint64_t value);
  // Publishes what 'reader' lost with every status: "queue_overflow" and "samples_lost" summed over the
  // watched readers, and "queue_overflow:<topic>" per reader once it lost any. The reader must outlive
  // the reporter's last publish (the services declare readers after the reporter and publish their
  // final status from Run()).
  void Watch(const ReaderLosses& reader);
  // Publishes now when the state changed, or when 'period' passed since the last heartbeat.
  void Tick(ServiceState state, const std::string& detail, std::chrono::milliseconds period);
  void PublishNow(ServiceState state, const std::string& detail);

 private:
  std::unique_ptr<Writer<wsr_msgs::msg::ServiceStatus>> writer_;
  std::string robot_;
  std::string service_;
  ServiceCounters counters_;
  std::mutex mutex_;
  std::map<std::string, uint64_t> extra_;
  std::vector<const ReaderLosses*> watched_;
  int64_t start_ns_ = MonotonicNs();
  int64_t last_ns_ = 0;
  bool have_last_ = false;
  ServiceState last_state_ = ServiceState::kStarting;
};

}  // namespace wsr::dds
