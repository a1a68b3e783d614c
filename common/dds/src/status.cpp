#include "wsr/dds/status.hpp"

#include <unistd.h>

#include "wsr/dds/conversions.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::dds {

StatusReporter::StatusReporter(Participant& participant, std::string robot, std::string service)
    : writer_(participant.CreateWriter<wsr_msgs::msg::ServiceStatus, wsr_msgs::msg::ServiceStatusPubSubType>(
          kStatusTopic, TopicKind::kStatus)),
      robot_(std::move(robot)),
      service_(std::move(service)) {}

void StatusReporter::SetCounter(const std::string& name, uint64_t value) {
  std::lock_guard<std::mutex> lock(mutex_);
  extra_[name] = value;
}

void StatusReporter::Watch(const ReaderLosses& reader) {
  std::lock_guard<std::mutex> lock(mutex_);
  watched_.push_back(&reader);
}

void StatusReporter::Tick(ServiceState state, const std::string& detail, std::chrono::milliseconds period) {
  const int64_t since_ns = MonotonicNs() - last_ns_;
  if (!have_last_ || state != last_state_ || since_ns >= std::chrono::nanoseconds(period).count()) {
    PublishNow(state, detail);
  }
}

void StatusReporter::PublishNow(ServiceState state, const std::string& detail) {
  wsr_msgs::msg::ServiceStatus s;
  s.header().stamp(WallClockNow());
  s.header().frame_id(robot_);
  s.robot(robot_);
  s.service(service_);
  s.pid(static_cast<uint32_t>(::getpid()));
  s.state(static_cast<uint8_t>(state));
  s.detail(detail);
  const int64_t now_ns = MonotonicNs();
  s.uptime_s(static_cast<double>(now_ns - start_ns_) * 1e-9);
  s.received(counters_.received.load());
  s.published(counters_.published.load());
  s.dropped(counters_.dropped.load());
  s.rejected(counters_.rejected.load());
  s.errors(counters_.errors.load());
  s.wire_version(wsr_msgs::msg::ServiceStatus_Constants::WIRE_VERSION);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!watched_.empty()) {
      uint64_t overflow = 0, lost = 0, missed = 0;
      for (const ReaderLosses* r : watched_) {
        const uint64_t o = r->queue_overflow();
        overflow += o;
        lost += r->samples_lost();
        missed += r->samples_missed();
        if (o > 0) extra_["queue_overflow:" + r->topic()] = o;
      }
      extra_["queue_overflow"] = overflow;
      extra_["samples_lost"] = lost;
      extra_["samples_missed"] = missed;
    }
    for (const auto& [name, value] : extra_) {
      wsr_msgs::msg::Counter c;
      c.name(name);
      c.value(value);
      s.counters().push_back(c);
    }
  }
  writer_->Write(s);
  last_ns_ = now_ns;
  have_last_ = true;
  last_state_ = state;
}

}  // namespace wsr::dds
