#pragma once
// A DomainParticipant with its publisher/subscriber, typed writers and queue-backed readers.
// Readers never do work in the DDS thread: the listener takes samples and pushes them into a bounded
// SampleQueue that the service's worker thread drains (style rule 5).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "wsr/core/clock.hpp"
#include "wsr/core/names.hpp"
#include "wsr/dds/checked_type.hpp"
#include "wsr/dds/qos.hpp"

namespace wsr::dds {

// How a participant is configured. With a profiles file, its participant profile is used (and its
// "wsr.<kind>" endpoint profiles override the built-in QoS); without one, a loopback-only participant
// is built in code (UDPv4 on 127.0.0.1, unicast discovery), never the library defaults, which send
// multicast out of every interface.
struct ParticipantOptions {
  int domain_id = 0;
  std::string name = "wsr";
  std::string profiles_file;  // Fast DDS XML; "" = built-in loopback participant
  std::string participant_profile = "wsr_participant";
  int max_initial_peers_range = 32;  // built-in loopback: processes per host to announce to
  // DDS Security enclave directory (wsr/dds/security.hpp); "" = an open participant. Applied on top of
  // either participant (profiles file or built-in).
  std::string security_enclave;
};

// DDS domain ids: 0..kMaxDomainId (the limit and why: wsr/core/names.hpp).
constexpr int kMaxDomainId = kMaxDdsDomainId;
// The one parser of a domain id given as text (a flag or $WSR_DDS_DOMAIN): "7" → 7; nullopt for
// anything else ("", "abc", "7x", "-1", "300").
std::optional<int> ParseDomainId(const std::string& text);

// A Fast DDS XML profiles file that cannot be read, does not parse, or lacks the participant profile:
// a configuration error (a service exits with 2 for it, and systemd does not restart it).
class ProfilesError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads 'file' into the participant factory and checks that it defines 'participant_profile'. Throws
// ProfilesError naming the file. Loading the same file again is harmless (Fast DDS parses it once).
void LoadProfilesFile(const std::string& file, const std::string& participant_profile);

// Wakes a worker thread when any reader has data. Shared by all readers of one service.
class Notifier {
 public:
  void Notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++events_;
    }
    cv_.notify_all();
  }
  // Waits until Notify() has been called since the last Wait(), or 'timeout'. True if notified.
  bool Wait(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool got = cv_.wait_for(lock, timeout, [&] { return events_ != seen_; });
    seen_ = events_;
    return got;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  uint64_t events_ = 0;
  uint64_t seen_ = 0;
};

// Who wrote a sample: the writing participant's GUID prefix (the RTPS message's source). Not the sample's
// own claims (a `requester` field is whatever the sender typed); without DDS Security a raw RTPS sender can
// still choose it, but one participant cannot pose as many without announcing many.
using SenderId = eprosima::fastrtps::rtps::GuidPrefix_t;

template <typename T>
struct Received {
  T sample;
  int64_t received_ns = 0;  // wall clock when taken from DDS
  SenderId sender;
};

// Bounded FIFO; when full the oldest sample is dropped and counted.
template <typename T>
class SampleQueue {
 public:
  SampleQueue(std::size_t capacity, Notifier* notifier) : capacity_(capacity), notifier_(notifier) {}
  void Push(T&& sample, int64_t received_ns, const SenderId& sender = SenderId()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (queue_.size() >= capacity_) {
        queue_.pop_front();
        ++overflow_;
      }
      queue_.push_back({std::move(sample), received_ns, sender});
    }
    if (notifier_) notifier_->Notify();
  }
  // Moves out everything queued: (sample, wall-clock ns when taken from DDS).
  std::deque<std::pair<T, int64_t>> TakeAll() {
    std::deque<std::pair<T, int64_t>> out;
    for (Received<T>& r : TakeAllWithSenders()) out.emplace_back(std::move(r.sample), r.received_ns);
    return out;
  }
  // The same, with each sample's writer.
  std::deque<Received<T>> TakeAllWithSenders() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::deque<Received<T>> out;
    out.swap(queue_);
    return out;
  }
  uint64_t overflow() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return overflow_;
  }

 private:
  const std::size_t capacity_;
  Notifier* notifier_;
  mutable std::mutex mutex_;
  std::deque<Received<T>> queue_;
  uint64_t overflow_ = 0;
};

class Participant;

// Polls 'reached' every 5 ms until it holds (true), 'timeout' has passed or 'keep_waiting' says to stop
// (false): waiting for endpoints to match, which Fast DDS reports only as a count.
inline bool WaitUntil(const std::function<bool()>& reached, std::chrono::milliseconds timeout,
                      const std::function<bool()>& keep_waiting = {}) {
  const int64_t deadline_ns = MonotonicNs() + std::chrono::nanoseconds(timeout).count();
  while (!reached()) {
    if (MonotonicNs() >= deadline_ns) return false;
    if (keep_waiting && !keep_waiting()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// A typed DataWriter. T is the generated type, PubSub its PubSubType.
template <typename T>
class Writer {
 public:
  Writer(eprosima::fastdds::dds::Publisher* publisher, eprosima::fastdds::dds::DataWriter* writer)
      : publisher_(publisher), writer_(writer) {}
  ~Writer() {
    if (writer_) publisher_->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // False when the middleware refused the sample (it is then counted by the caller).
  bool Write(const T& sample) { return writer_->write(const_cast<T*>(&sample)); }
  int MatchedReaders() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  // Waits until at least 'count' readers matched (docs/dds.md, pitfall 3: VOLATILE samples written before the
  // match are lost). True when reached.
  bool WaitForReaders(int count, std::chrono::milliseconds timeout,
                      const std::function<bool()>& keep_waiting = {}) const {
    return WaitUntil([&] { return MatchedReaders() >= count; }, timeout, keep_waiting);
  }
  // Blocks until every matched reliable reader acknowledged what was written, or 'timeout'.
  bool WaitForAcks(std::chrono::milliseconds timeout) {
    eprosima::fastrtps::Duration_t d(static_cast<double>(timeout.count()) / 1000.0);
    return writer_->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

 private:
  eprosima::fastdds::dds::Publisher* publisher_;
  eprosima::fastdds::dds::DataWriter* writer_;
};

// What a reader lost before the service saw it, for the status counters (StatusReporter::Watch).
class ReaderLosses {
 public:
  virtual ~ReaderLosses() = default;
  virtual const std::string& topic() const = 0;
  virtual uint64_t queue_overflow() const = 0;  // dropped by the bounded queue, oldest first
  virtual uint64_t samples_lost() const = 0;    // reported lost by Fast DDS (gaps, undecodable samples)
  // Samples a writer numbered that never reached the queue: gaps in each writer's sequence numbers after the
  // first sample taken from it. Among them the samples the reader discarded for their size, which Fast DDS
  // reports nowhere (docs/dds.md, pitfall 17), and those a KEEP_LAST writer replaced before delivery.
  virtual uint64_t samples_missed() const = 0;
};

// A typed DataReader whose listener moves every valid sample into a SampleQueue.
//
// A TRANSIENT_LOCAL reader matches only TRANSIENT_LOCAL writers, so a ROS 2 publisher with default QoS
// (VOLATILE) would never reach it. Such a reader therefore gets a VOLATILE companion on the same topic
// that matches every writer: samples of writers the history reader also matched are skipped there (the
// history reader has them), so each writer's samples reach the queue once, late joiners still get the
// history, and any RELIABLE writer is heard.
template <typename T>
class Reader : public eprosima::fastdds::dds::DataReaderListener, public ReaderLosses {
 public:
  Reader(std::string topic, std::size_t capacity, Notifier* notifier)
      : topic_(std::move(topic)), queue_(capacity, notifier) {}
  ~Reader() override {
    if (live_) subscriber_->delete_datareader(live_);
    if (reader_) subscriber_->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // 'live' (may be null): the VOLATILE companion of a TRANSIENT_LOCAL 'reader'.
  void Attach(eprosima::fastdds::dds::Subscriber* subscriber, eprosima::fastdds::dds::DataReader* reader,
              eprosima::fastdds::dds::DataReader* live = nullptr) {
    subscriber_ = subscriber;
    reader_ = reader;
    live_ = live;
  }
  SampleQueue<T>& queue() { return queue_; }
  // Every matched writer: the companion matches all of them, the history reader only the durable ones.
  int MatchedWriters() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    (live_ ? live_ : reader_)->get_subscription_matched_status(status);
    return status.current_count;
  }
  // Samples the middleware itself found unusable (deserialization failures are dropped inside Fast DDS
  // and reported as lost).
  uint64_t lost() const { return lost_.load(); }
  const std::string& topic() const override { return topic_; }
  uint64_t queue_overflow() const override { return queue_.overflow(); }
  uint64_t samples_lost() const override { return lost_.load(); }
  uint64_t samples_missed() const override { return missed_.load(); }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    // Told apart by durability, not by pointer: callbacks start inside create_datareader, before Attach.
    const bool from_live = IsVolatile(reader);
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && !(from_live && HistoryReaderHas(info.publication_handle))) {
        NoteSequence(info.sample_identity);
        queue_.Push(std::move(sample), WallClockNs(), info.sample_identity.writer_guid().guidPrefix);
      }
      sample = T();
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
    if (IsVolatile(reader)) return;  // only the history reader's matches count
    std::lock_guard<std::mutex> lock(durable_writers_mutex_);
    if (status.current_count_change > 0) durable_writers_.insert(status.last_publication_handle);
    if (status.current_count_change < 0) durable_writers_.erase(status.last_publication_handle);
  }
  void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                      const eprosima::fastdds::dds::SampleLostStatus& status) override {
    lost_ = static_cast<uint64_t>(status.total_count);
  }

 private:
  const std::string topic_;
  SampleQueue<T> queue_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  static bool IsVolatile(eprosima::fastdds::dds::DataReader* reader) {
    return reader->get_qos().durability().kind == eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  }
  void NoteSequence(const eprosima::fastrtps::rtps::SampleIdentity& id) {
    const int64_t seq = static_cast<int64_t>(id.sequence_number().to64long());
    std::lock_guard<std::mutex> lock(durable_writers_mutex_);
    auto [it, first] = last_sequence_.emplace(id.writer_guid(), seq);
    if (first) return;
    // Only forward jumps: the history reader and its companion may hand the same writer's samples twice.
    if (seq > it->second + 1) missed_ += static_cast<uint64_t>(seq - it->second - 1);
    if (seq > it->second) it->second = seq;
  }
  bool HistoryReaderHas(const eprosima::fastrtps::rtps::InstanceHandle_t& writer) {
    std::lock_guard<std::mutex> lock(durable_writers_mutex_);
    return durable_writers_.count(writer) > 0;
  }

  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* live_ = nullptr;
  std::atomic<uint64_t> lost_{0};  // written by Fast DDS's listener thread
  std::atomic<uint64_t> missed_{0};
  std::map<eprosima::fastrtps::rtps::GUID_t, int64_t> last_sequence_;  // per writer; under durable_writers_mutex_
  std::mutex durable_writers_mutex_;
  std::set<eprosima::fastrtps::rtps::InstanceHandle_t> durable_writers_;  // matched by the history reader
};

class Participant {
 public:
  // Throws ProfilesError for the profiles file, std::runtime_error naming anything else that failed.
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // PubSub is the fastddsgen PubSubType of T (registered as CheckedPubSubType<PubSub>: a malformed sample
  // is dropped, never thrown). Throws when the topic or endpoint cannot be created.
  template <typename T, typename PubSub>
  std::unique_ptr<Writer<T>> CreateWriter(const std::string& topic, TopicKind kind) {
    auto* topic_ptr = GetTopic(topic, eprosima::fastdds::dds::TypeSupport(new CheckedPubSubType<PubSub>()));
    eprosima::fastdds::dds::DataWriterQos qos = WriterQos(kind);
    SetTypeHashUserData(qos, topic_ptr->get_type_name());
    auto* writer = publisher_->create_datawriter(topic_ptr, qos);
    if (!writer) throw std::runtime_error("cannot create a DataWriter on " + topic);
    return std::make_unique<Writer<T>>(publisher_, writer);
  }
  template <typename T, typename PubSub>
  std::unique_ptr<Reader<T>> CreateReader(const std::string& topic, TopicKind kind, std::size_t capacity,
                                          Notifier* notifier) {
    return MakeReader<T, PubSub>(topic, kind, capacity, notifier);
  }

  // QoS for a kind: the XML profile "wsr.<kind>" when the loaded profiles define it, else the default.
  eprosima::fastdds::dds::DataWriterQos WriterQos(TopicKind kind) const;
  eprosima::fastdds::dds::DataReaderQos ReaderQos(TopicKind kind) const;
  int domain_id() const { return domain_id_; }

 private:
  eprosima::fastdds::dds::Topic* GetTopic(const std::string& name, eprosima::fastdds::dds::TypeSupport type);

  template <typename T, typename PubSub>
  std::unique_ptr<Reader<T>> MakeReader(const std::string& topic, TopicKind kind, std::size_t capacity,
                                        Notifier* notifier) {
    auto* topic_ptr = GetTopic(topic, eprosima::fastdds::dds::TypeSupport(new CheckedPubSubType<PubSub>()));
    auto reader = std::make_unique<Reader<T>>(topic, capacity, notifier);
    eprosima::fastdds::dds::StatusMask mask = eprosima::fastdds::dds::StatusMask::data_available();
    mask << eprosima::fastdds::dds::StatusMask::sample_lost();
    eprosima::fastdds::dds::DataReaderQos qos = ReaderQos(kind);
    SetTypeHashUserData(qos, topic_ptr->get_type_name());  // the VOLATILE companion below copies it
    // Every payload is exactly the type's bound (CheckedPubSubType): a larger sample is discarded before
    // anything of its size is allocated, also when an XML profile chose another mode (docs/dds.md, pitfall 17).
    qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
    const bool durable = qos.durability().kind != eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
    if (durable) mask << eprosima::fastdds::dds::StatusMask::subscription_matched();
    auto* dr = subscriber_->create_datareader(topic_ptr, qos, reader.get(), mask);
    if (!dr) throw std::runtime_error("cannot create a DataReader on " + topic);
    eprosima::fastdds::dds::DataReader* live = nullptr;
    if (durable) {
      qos.durability().kind = eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
      live = subscriber_->create_datareader(topic_ptr, qos, reader.get(), mask);
      if (!live) {
        subscriber_->delete_datareader(dr);
        throw std::runtime_error("cannot create the VOLATILE companion DataReader on " + topic);
      }
    }
    reader->Attach(subscriber_, dr, live);
    return reader;
  }

  int domain_id_ = 0;
  bool have_profiles_ = false;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

// Builds the loopback-only participant QoS described in ParticipantOptions (also used by tests).
eprosima::fastdds::dds::DomainParticipantQos LoopbackParticipantQos(const std::string& name,
                                                                    int max_initial_peers_range);

}  // namespace wsr::dds
