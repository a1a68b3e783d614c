// Inputs trusted only as far as they deserve (issue 11): a running pairing-service and aoa-engine, each its
// own process, fed by real Fast DDS participants of this test over loopback. What they must refuse, count
// and survive: samples far larger than their type can be, poses stamped in the future or beyond physics,
// one participant flooding the engine's pending requests, invalid requests, and a window delivered twice.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "test_data.hpp"
#include "test_domain.hpp"
#include "wsr/channel/pairing.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/csi/csi_record.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/topics.hpp"

namespace {

int TestDomain() { return wsr::test::ClaimTestDomain(); }

// The services under test: this build's, or another build's given by $WSR_TEST_SERVICES_DIR (to run these
// tests against an older build: they must fail there).
std::string Service(const std::string& name) {
  const char* dir = std::getenv("WSR_TEST_SERVICES_DIR");
  const std::string root = dir ? std::string(dir) : std::string(WSR_BINARY_DIR) + "/services";
  return root + "/" + name + "/wsr-" + name;
}

pid_t Spawn(const std::vector<std::string>& argv, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    std::_Exit(127);
  }
  return pid;
}

// Stops the child on every way out of a test (a failed REQUIRE included).
struct Child {
  pid_t pid;
  ~Child() {
    ::kill(pid, SIGTERM);
    int status = 0;
    ::waitpid(pid, &status, 0);
  }
};

// A field of /proc/<pid>/status in kB ("VmHWM", "VmRSS").
long ProcKb(pid_t pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::stol(line.substr(field.size() + 1));
  }
  return -1;
}

// A robot config with one neighbour and the given extra section text.
std::string WriteConfig(const std::string& dir, int domain, const std::string& sections) {
  const std::string path = dir + "/rx.yaml";
  std::ofstream c(path);
  c << "robot:\n  name: rx\n  mac: \"00:21:6A:53:89:D2\"\n  neighbours:\n    - name: tx2\n      mac: "
       "\"00:21:6A:3F:17:5A\"\n"
    << "dds:\n  domain_id: " << domain << "\n"
    << sections;
  return path;
}

std::string TempDir(const std::string& tag) {
  const std::string dir = "/tmp/wsr-bounds-" + tag + "-" + std::to_string(::getpid());
  REQUIRE(std::system(("mkdir -p " + dir).c_str()) == 0);
  return dir;
}

// The newest heartbeat of (robot rx, 'service'): its counters by name, plus dropped/rejected/received.
struct Heartbeat {
  bool seen = false;
  std::map<std::string, uint64_t> counters;
};

class StatusWatch {
 public:
  StatusWatch(wsr::dds::Participant& p, std::string service)
      : service_(std::move(service)),
        reader_(p.CreateReader<wsr_msgs::msg::ServiceStatus, wsr_msgs::msg::ServiceStatusPubSubType>(
            wsr::dds::kStatusTopic, wsr::dds::TopicKind::kStatus, 1000, &notifier_)) {}
  // Polls until 'done' holds for the newest heartbeat or 'timeout' passes; returns that heartbeat.
  template <typename Done>
  Heartbeat WaitFor(Done done, std::chrono::seconds timeout) {
    const auto start = std::chrono::steady_clock::now();
    while (!(last_.seen && done(last_)) && std::chrono::steady_clock::now() - start < timeout) {
      notifier_.Wait(std::chrono::milliseconds(100));
      for (auto& [s, rx] : reader_->queue().TakeAll()) {
        (void)rx;
        if (s.robot() != "rx" || s.service() != service_) continue;
        last_.seen = true;
        last_.counters["received"] = s.received();
        last_.counters["dropped"] = s.dropped();
        last_.counters["rejected"] = s.rejected();
        for (const auto& c : s.counters()) last_.counters[c.name()] = c.value();
      }
    }
    return last_;
  }

 private:
  std::string service_;
  wsr::dds::Notifier notifier_;
  std::unique_ptr<wsr::dds::Reader<wsr_msgs::msg::ServiceStatus>> reader_;
  Heartbeat last_;
};

// A counter of a heartbeat, 0 when the service does not send it.
uint64_t Count(const Heartbeat& h, const std::string& name) {
  const auto it = h.counters.find(name);
  return it == h.counters.end() ? 0 : it->second;
}

wsr::dds::ParticipantOptions Options(int domain, const std::string& name) {
  wsr::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = name;
  return o;
}

}  // namespace

TEST_CASE("Four 32 MB CSI frames are refused by a running pairing-service whose memory stays within a few MB") {
  const int domain = TestDomain();
  const std::string dir = TempDir("big");
  const std::string config = WriteConfig(dir, domain, "pairing_service:\n  status_period_s: 0.2\n");
  wsr::dds::Participant participant(Options(domain, "wsr/test/big"));
  StatusWatch status(participant, "pairing-service");
  Child pairing{Spawn({Service("pairing-service"), "--config", config}, dir + "/pairing-service.log")};
  // History depth 1 (the markers' QoS on the CSI topic): each big sample replaces the one before in this
  // writer, so the reader is told of the ones it never took and the small frame at the end gets through.
  auto big = participant.CreateWriter<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      wsr::dds::CsiTopic("rx"), wsr::dds::TopicKind::kMarkers);
  REQUIRE(big->WaitForReaders(1, std::chrono::seconds(30)));
  REQUIRE(status.WaitFor([](const Heartbeat&) { return true; }, std::chrono::seconds(30)).seen);
  // Settled: the process's own start-up (participant, readers, first heartbeats) is behind it.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const long hwm_before_kb = ProcKb(pairing.pid, "VmHWM");
  const long rss_before_kb = ProcKb(pairing.pid, "VmRSS");
  REQUIRE(hwm_before_kb > 0);

  // One small frame first (malformed: no record decodes from 7 bytes, so it is counted as dropped): the
  // reader then knows this writer's sequence, and counts the numbers it never gets.
  auto small = [](uint32_t seq) {
    wsr_msgs::msg::CsiFrame f;
    f.robot("rx");
    f.frame_seq(seq);
    f.payload(std::vector<uint8_t>(7, 1));
    return f;
  };
  REQUIRE(big->Write(small(0)));
  REQUIRE(status.WaitFor([](const Heartbeat& h) { return Count(h, "dropped") >= 1; }, std::chrono::seconds(30)).seen);
  constexpr int kBigFrames = 4;
  constexpr std::size_t kBigBytes = 32u << 20;
  for (int i = 0; i < kBigFrames; ++i) {
    wsr_msgs::msg::CsiFrame f;
    f.robot("rx");
    f.frame_seq(static_cast<uint32_t>(i));
    // Non-zero bytes: a reader that took the sample would have every page of it resident.
    f.payload(std::vector<uint8_t>(kBigBytes, static_cast<uint8_t>(0x5a + i)));
    REQUIRE(big->Write(f));
  }
  // Then another small one: it arrives once the reader gave up on the big ones.
  REQUIRE(big->Write(small(99)));
  const Heartbeat hb =
      status.WaitFor([](const Heartbeat& h) { return Count(h, "dropped") >= 2; }, std::chrono::seconds(60));
  const long hwm_after_kb = ProcKb(pairing.pid, "VmHWM");
  const long rss_after_kb = ProcKb(pairing.pid, "VmRSS");
  INFO("VmHWM before " << hwm_before_kb << " kB, after " << hwm_after_kb << " kB; VmRSS before " << rss_before_kb
                       << " kB, after " << rss_after_kb << " kB; samples_missed " << Count(hb, "samples_missed")
                       << ", samples_lost " << Count(hb, "samples_lost") << "; received " << Count(hb, "received"));
  WARN("32 MB frames: VmHWM " << hwm_before_kb << " -> " << hwm_after_kb << " kB, VmRSS " << rss_before_kb << " -> "
                              << rss_after_kb << " kB");
  // Only the small frames reached the service, and were counted as malformed.
  CHECK(Count(hb, "dropped") == 2);
  CHECK(Count(hb, "received") == 2);
  // The big ones are counted as never taken from this writer's sequence.
  CHECK(Count(hb, "samples_missed") == kBigFrames);
  // A reader that took even one of them would have 32 MB of it resident (plus its deserialized copy);
  // 8 MB is margin for the fragments in flight and the process's own noise.
  CHECK(hwm_after_kb - hwm_before_kb < 8 * 1024);
  std::system(("rm -rf " + dir).c_str());
}

TEST_CASE("A pose stamped in the future, one beyond 1e4 m and one jump are refused and counted, real poses go on",
          "[sanitize]") {
  const int domain = TestDomain();
  const std::string dir = TempDir("poses");
  const std::string config = WriteConfig(dir, domain, "pairing_service:\n  status_period_s: 0.2\n");
  wsr::dds::Participant participant(Options(domain, "wsr/test/poses"));
  StatusWatch status(participant, "pairing-service");
  Child pairing{Spawn({Service("pairing-service"), "--config", config}, dir + "/pairing-service.log")};
  auto poses = participant.CreateWriter<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(
      wsr::dds::PoseTopic("rx"), wsr::dds::TopicKind::kPose);
  REQUIRE(poses->WaitForReaders(1, std::chrono::seconds(30)));
  auto pose = [](double t_s, double x_m) {
    wsr::trajectory::PoseSample p;
    p.t_s = t_s;
    p.position_m = Eigen::Vector3d(x_m, 0.5, 0.2);
    return wsr::dds::ToPoseMsg(p, "odom");
  };
  // A robot standing still 10 s ago, 100 poses at 100 Hz, with the attacks in between (all written at once:
  // the service's receive clock is later than every real stamp).
  const double t0 = static_cast<double>(wsr::WallClockNs()) * 1e-9 - 10.0;
  constexpr int kReal = 100;
  for (int i = 0; i < kReal; ++i) {
    REQUIRE(poses->Write(pose(t0 + 0.01 * i, 1.0)));
    if (i == 20) REQUIRE(poses->Write(pose(t0 + 1e6, 1.0)));       // 11.6 days ahead
    if (i == 40) REQUIRE(poses->Write(pose(t0 + 0.405, 1e154)));   // beyond the bound (finite)
    if (i == 60) REQUIRE(poses->Write(pose(t0 + 0.605, 1000.0)));  // 1 km in 5 ms
  }
  const Heartbeat hb =
      status.WaitFor([](const Heartbeat& h) { return Count(h, "received") >= kReal + 3; }, std::chrono::seconds(30));
  REQUIRE(hb.seen);
  CHECK(Count(hb, "received") == kReal + 3);
  CHECK(Count(hb, "dropped") == 1);  // 1e154 m: beyond the bound, named by the conversion
  CHECK(Count(hb, "poses_ahead_of_clock") == 1);
  CHECK(Count(hb, "poses_too_fast") == 1);
  CHECK(Count(hb, "rejected") == 2);
  // Every real pose reached the window assembler in order: none was taken as out of order behind a forged one.
  CHECK(Count(hb, "poses") == kReal);
  CHECK(Count(hb, "buffer_overflow") == 0);
  std::system(("rm -rf " + dir).c_str());
}

TEST_CASE("A CSI record stamped 11 days ahead of the pairing-service's clock is refused and counted", "[sanitize]") {
  const int domain = TestDomain();
  const std::string dir = TempDir("csi");
  const std::string config = WriteConfig(dir, domain, "pairing_service:\n  status_period_s: 0.2\n");
  wsr::dds::Participant participant(Options(domain, "wsr/test/csi"));
  StatusWatch status(participant, "pairing-service");
  Child pairing{Spawn({Service("pairing-service"), "--config", config}, dir + "/pairing-service.log")};
  auto csi = participant.CreateWriter<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      wsr::dds::CsiTopic("rx"), wsr::dds::TopicKind::kCsi);
  REQUIRE(csi->WaitForReaders(1, std::chrono::seconds(30)));
  // A WSR record from tx2 as rx's capture would publish it, stamped 'host_s' on rx's host clock.
  auto frame = [](int64_t host_s, uint32_t id) {
    wsr::csi::CsiRecord r;
    r.format = wsr::csi::RecordFormat::kWsr;
    r.nrx = 3;
    r.ntx = 1;
    r.antenna_sel = 0b100100;
    r.noise_dbm = -92;
    r.host_time_sec = static_cast<uint32_t>(host_s);
    r.mac = {0x00, 0x21, 0x6A, 0x3F, 0x17, 0x5A};
    r.packet_id = id;
    r.iq.assign(2 * 30 * 3, 5);
    wsr::capture::ConnectorMessage m;
    m.code = wsr::csi::kBfeeCode;
    m.body = wsr::csi::EncodeRecordBody(r);
    std::string error;
    const auto f = wsr::dds::ToCsiFrameMsg(m, "rx", "base_link", id, wsr::dds::SourceKind::kNetlink, &error);
    REQUIRE(f);
    return *f;
  };
  const int64_t now_s = wsr::WallClockNs() / 1000000000;
  REQUIRE(csi->Write(frame(now_s + 1000000, 1)));
  REQUIRE(csi->Write(frame(now_s - 1, 2)));
  const Heartbeat hb =
      status.WaitFor([](const Heartbeat& h) { return Count(h, "received") >= 2; }, std::chrono::seconds(30));
  CHECK(Count(hb, "received") == 2);
  CHECK(Count(hb, "frames_ahead_of_clock") == 1);
  CHECK(Count(hb, "rejected") == 1);
  CHECK(Count(hb, "dropped") == 0);
  CHECK(Count(hb, "own_frames") + Count(hb, "foreign_frames") == 1);  // the frame from now was taken
  std::system(("rm -rf " + dir).c_str());
}

namespace {
struct Answer {
  int32_t status;
  std::string message;
};
// Every bearing answered to 'requester', collected until 'count' arrived or 'timeout'.
std::map<uint32_t, Answer> Collect(wsr::dds::Reader<wsr_msgs::msg::Bearing>& reader, wsr::dds::Notifier& notifier,
                                   std::map<std::string, std::map<uint32_t, Answer>>& by_requester,
                                   const std::string& requester, std::size_t count, std::chrono::seconds timeout) {
  const auto start = std::chrono::steady_clock::now();
  while (by_requester[requester].size() < count && std::chrono::steady_clock::now() - start < timeout) {
    notifier.Wait(std::chrono::milliseconds(100));
    for (auto& [b, rx] : reader.queue().TakeAll()) {
      (void)rx;
      by_requester[b.requester()][b.request_id()] = {b.status(), b.status_message()};
    }
  }
  return by_requester[requester];
}

// A window of 100 pairs from a robot that stands still at (1, 2, 0) m for 3 s: the engine computes it
// (NO_MOTION), which is all the tests below count.
wsr::pairing::LinkWindow StillWindow(uint32_t id, double start_s) {
  wsr::pairing::LinkWindow w;
  w.robot = "rx";
  w.neighbour = "tx2";
  w.window_id = id;
  w.window_start_s = start_s;
  w.window_end_s = start_s + 3.0;
  w.last_packet_received_ns = wsr::WallClockNs();
  w.packets_forward = w.packets_reverse = 100;
  for (double t_s : {start_s, start_s + 3.0}) {
    wsr::trajectory::PoseSample pose;
    pose.t_s = t_s;
    pose.position_m = Eigen::Vector3d(1, 2, 0);
    w.trajectory.push_back(pose);
  }
  for (int i = 0; i < 100; ++i) {
    wsr::pipeline::PairedPacket p;
    p.t_s = start_s + 0.03 * i;
    p.product.fill({1.0, 0.0});
    p.position_m = Eigen::Vector3d(1, 2, 0);
    w.packets.push_back(p);
  }
  return w;
}

wsr_msgs::msg::BearingRequest Request(const std::string& requester, uint32_t id, double timeout_s) {
  wsr_msgs::msg::BearingRequest r;
  r.header().stamp(wsr::dds::WallClockNow());
  r.request_id(id);
  r.requester(requester);
  r.robot("rx");
  r.neighbour("tx2");
  r.timeout_s(timeout_s);
  return r;
}

// An aoa-engine (no auto-publish, 0.2 s heartbeats) with this test's participant as its only peer: the
// engine's answers and status, and writers of link windows and requests, matched.
struct EngineUnderTest {
  explicit EngineUnderTest(const std::string& tag)
      : domain(TestDomain()),
        dir(TempDir(tag)),
        participant(Options(domain, "wsr/test/" + tag)),
        answers(participant.CreateReader<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
            wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing, 1000, &notifier)),
        status(participant, "aoa-engine"),
        engine{Spawn({Service("aoa-engine"), "--config",
                      WriteConfig(dir, domain, "aoa_engine:\n  auto_publish: false\n  status_period_s: 0.2\n")},
                     dir + "/aoa-engine.log")},
        windows(participant.CreateWriter<wsr_msgs::msg::LinkWindow, wsr_msgs::msg::LinkWindowPubSubType>(
            wsr::dds::LinkWindowTopic("rx"), wsr::dds::TopicKind::kLinkWindow)),
        ask(participant.CreateWriter<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
            wsr::dds::kBearingRequestTopic, wsr::dds::TopicKind::kBearingRequest)) {
    REQUIRE(windows->WaitForReaders(1, std::chrono::seconds(30)));
    REQUIRE(ask->WaitForReaders(2, std::chrono::seconds(30)));
  }
  ~EngineUnderTest() { std::system(("rm -rf " + dir).c_str()); }

  int domain;
  std::string dir;
  wsr::dds::Participant participant;
  wsr::dds::Notifier notifier;
  std::unique_ptr<wsr::dds::Reader<wsr_msgs::msg::Bearing>> answers;
  StatusWatch status;
  Child engine;
  std::unique_ptr<wsr::dds::Writer<wsr_msgs::msg::LinkWindow>> windows;
  std::unique_ptr<wsr::dds::Writer<wsr_msgs::msg::BearingRequest>> ask;
};
}  // namespace

TEST_CASE("One participant flooding the aoa-engine hits its own cap while another participant is still answered",
          "[sanitize]") {
  const int domain = TestDomain();
  const std::string dir = TempDir("flood");
  // The shipped limits: 256 pending requests in all, 32 per participant (the defaults).
  const std::string config = WriteConfig(dir, domain, "aoa_engine:\n  auto_publish: false\n  status_period_s: 0.2\n");
  wsr::dds::Participant flooder(Options(domain, "wsr/test/flooder"));
  wsr::dds::Participant other(Options(domain, "wsr/test/other"));
  wsr::dds::Notifier notifier;
  auto answers = other.CreateReader<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing, 100000, &notifier);
  StatusWatch status(other, "aoa-engine");
  Child engine{Spawn({Service("aoa-engine"), "--config", config}, dir + "/aoa-engine.log")};
  auto flood = flooder.CreateWriter<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
      wsr::dds::kBearingRequestTopic, wsr::dds::TopicKind::kBearingRequest);
  auto ask = other.CreateWriter<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
      wsr::dds::kBearingRequestTopic, wsr::dds::TopicKind::kBearingRequest);
  // The engine's history reader and its VOLATILE companion.
  REQUIRE(flood->WaitForReaders(2, std::chrono::seconds(30)));
  REQUIRE(ask->WaitForReaders(2, std::chrono::seconds(30)));

  // More requests than the engine holds in all, each with another requester name (the cap is the
  // participant's, whatever the field says), in bursts the writer's history (64) keeps until acknowledged.
  constexpr uint32_t kFlood = 300;
  for (uint32_t i = 0; i < kFlood; ++i) {
    REQUIRE(flood->Write(Request("flood-" + std::to_string(i), 1000 + i, 600.0)));
    if (i % 32 == 31) REQUIRE(flood->WaitForAcks(std::chrono::seconds(10)));
  }
  REQUIRE(flood->WaitForAcks(std::chrono::seconds(10)));
  const Heartbeat hb =
      status.WaitFor([&](const Heartbeat& h) { return Count(h, "pending_requests") + Count(h, "rejected") >= kFlood; },
                     std::chrono::seconds(30));
  CHECK(Count(hb, "pending_requests") == 32);
  CHECK(Count(hb, "requests_over_participant_cap") == kFlood - 32);

  // The other participant's request is held, and answered at its deadline (no window exists: NO_WINDOW).
  REQUIRE(ask->Write(Request("other", 7, 1.0)));
  std::map<std::string, std::map<uint32_t, Answer>> got;
  const auto mine = Collect(*answers, notifier, got, "other", 1, std::chrono::seconds(30));
  REQUIRE(mine.count(7) == 1);
  INFO(mine.at(7).message);
  CHECK(mine.at(7).status == wsr_msgs::msg::Bearing_Constants::STATUS_NO_WINDOW);
  // The flooder's refusals (those that reached us: a burst of answers may outrun the bearing writer's
  // history) say why, by code and key.
  std::size_t refusals = 0;
  for (const auto& [name, by_id] : got) {
    if (name.rfind("flood-", 0) != 0) continue;
    for (const auto& [id, a] : by_id) {
      INFO(name << " " << id << ": " << a.status << " " << a.message);
      CHECK(a.status == wsr_msgs::msg::Bearing_Constants::STATUS_TOO_MANY_REQUESTS);
      CHECK(a.message.find("max_pending_per_participant 32") != std::string::npos);
      ++refusals;
    }
  }
  CHECK(refusals > 0);
  std::system(("rm -rf " + dir).c_str());
}

TEST_CASE("A readable request with an invalid field is answered BAD_REQUEST naming the field", "[sanitize]") {
  const int domain = TestDomain();
  const std::string dir = TempDir("badreq");
  const std::string config = WriteConfig(dir, domain, "aoa_engine:\n  auto_publish: false\n");
  wsr::dds::Participant participant(Options(domain, "wsr/test/badreq"));
  wsr::dds::Notifier notifier;
  auto answers = participant.CreateReader<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing, 1000, &notifier);
  Child engine{Spawn({Service("aoa-engine"), "--config", config}, dir + "/aoa-engine.log")};
  auto ask = participant.CreateWriter<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
      wsr::dds::kBearingRequestTopic, wsr::dds::TopicKind::kBearingRequest);
  REQUIRE(ask->WaitForReaders(2, std::chrono::seconds(30)));
  struct Case {
    uint32_t id;
    wsr_msgs::msg::BearingRequest request;
    std::string field;
  };
  std::vector<Case> cases;
  cases.push_back({1, Request("bad", 1, 4000.0), "timeout_s"});
  cases.push_back({2, Request("bad", 2, -1.0), "timeout_s"});
  cases.push_back({3, Request("bad", 3, 1.0), "mode"});
  cases.back().request.mode(9);
  cases.push_back({4, Request("bad", 4, 1.0), "neighbour"});
  cases.back().request.neighbour("no such name!");
  cases.push_back({5, Request("bad", 5, 1.0), "window_end"});
  cases.back().request.mode(wsr_msgs::msg::BearingRequest_Constants::MODE_TIME_WINDOW);
  cases.back().request.window_start(wsr::dds::TimeFromNs(2000000000000000000));
  cases.back().request.window_end(wsr::dds::TimeFromNs(1000000000000000000));
  cases.push_back({6, Request("bad", 6, 1.0), "header.stamp"});
  cases.back().request.header().stamp(wsr::dds::TimeFromNs(0));
  for (const Case& c : cases) REQUIRE(ask->Write(c.request));
  std::map<std::string, std::map<uint32_t, Answer>> got;
  const auto answered = Collect(*answers, notifier, got, "bad", cases.size(), std::chrono::seconds(30));
  for (const Case& c : cases) {
    INFO("request " << c.id << " (" << c.field << ")");
    REQUIRE(answered.count(c.id) == 1);
    CHECK(answered.at(c.id).status == wsr_msgs::msg::Bearing_Constants::STATUS_BAD_REQUEST);
    CHECK(answered.at(c.id).message.find(c.field) != std::string::npos);
  }
  std::system(("rm -rf " + dir).c_str());
}

TEST_CASE("A requester that restarts and numbers its requests from 1 again is answered, not taken for a re-delivery",
          "[sanitize]") {
  // Requests are told from re-deliveries (durable history) by who wrote them as well as by the fields: the
  // second process has another participant, so its request 1 is a new request.
  const int domain = TestDomain();
  const std::string dir = TempDir("restart");
  const std::string config = WriteConfig(dir, domain, "aoa_engine:\n  auto_publish: false\n");
  wsr::dds::Participant listener(Options(domain, "wsr/test/listener"));
  wsr::dds::Notifier notifier;
  auto answers = listener.CreateReader<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing, 1000, &notifier);
  Child engine{Spawn({Service("aoa-engine"), "--config", config}, dir + "/aoa-engine.log")};
  int answered = 0;
  for (int run = 0; run < 2; ++run) {
    INFO("run " << run);
    wsr::dds::Participant base(Options(domain, "wsr/test/base-station"));
    auto ask = base.CreateWriter<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
        wsr::dds::kBearingRequestTopic, wsr::dds::TopicKind::kBearingRequest);
    REQUIRE(ask->WaitForReaders(2, std::chrono::seconds(30)));
    REQUIRE(ask->Write(Request("base-station", 1, 0.5)));
    std::map<std::string, std::map<uint32_t, Answer>> got;
    const auto mine = Collect(*answers, notifier, got, "base-station", 1, std::chrono::seconds(20));
    REQUIRE(mine.count(1) == 1);
    CHECK(mine.at(1).status == wsr_msgs::msg::Bearing_Constants::STATUS_NO_WINDOW);
    ++answered;
  }
  CHECK(answered == 2);
  std::system(("rm -rf " + dir).c_str());
}

TEST_CASE("A link window received in the future is refused: it cannot answer the next-motion requests after it",
          "[sanitize]") {
  EngineUnderTest t("window");
  auto& answers = t.answers;
  auto& notifier = t.notifier;
  auto& status = t.status;
  auto& windows = t.windows;
  auto& ask = t.ask;
  wsr::pairing::LinkWindow w;
  w.robot = "rx";
  w.neighbour = "tx2";
  w.window_id = 1;
  w.window_start_s = 1624839912.0;
  w.window_end_s = 1624839915.0;
  // Its last packet "received" 11.6 days from now (the pairing-service's wall clock).
  w.last_packet_received_ns = wsr::WallClockNs() + int64_t{1000000} * 1000000000;
  REQUIRE(windows->Write(wsr::dds::ToLinkWindowMsg(w)));
  const Heartbeat hb =
      status.WaitFor([](const Heartbeat& h) { return Count(h, "rejected") >= 1; }, std::chrono::seconds(30));
  CHECK(Count(hb, "windows_ahead_of_clock") == 1);
  CHECK(Count(hb, "rejected") == 1);
  // A request for the next motion window: none completes before its deadline.
  wsr_msgs::msg::BearingRequest r = Request("next", 1, 1.0);
  r.mode(wsr_msgs::msg::BearingRequest_Constants::MODE_NEXT_MOTION);
  REQUIRE(ask->Write(r));
  std::map<std::string, std::map<uint32_t, Answer>> got;
  const auto answered = Collect(*answers, notifier, got, "next", 1, std::chrono::seconds(30));
  REQUIRE(answered.count(1) == 1);
  INFO(answered.at(1).message);
  CHECK(answered.at(1).status == wsr_msgs::msg::Bearing_Constants::STATUS_NO_WINDOW);
}

TEST_CASE("A link window delivered again after its bearing was computed is not computed again but a reused id is",
          "[sanitize]") {
  // The engine releases a window's pairs once its bearing is computed (docs/performance.md, soak), so a
  // re-delivery (a late joiner's durable history) must still be told from another window by its start and
  // its pair count as they arrived, not by the pairs it holds now.
  const int domain = TestDomain();
  const std::string dir = TempDir("redelivery");
  const std::string config = WriteConfig(dir, domain, "aoa_engine:\n  auto_publish: true\n  status_period_s: 0.2\n");
  wsr::dds::Participant participant(Options(domain, "wsr/test/redelivery"));
  StatusWatch status(participant, "aoa-engine");
  Child engine{Spawn({Service("aoa-engine"), "--config", config}, dir + "/aoa-engine.log")};
  auto windows = participant.CreateWriter<wsr_msgs::msg::LinkWindow, wsr_msgs::msg::LinkWindowPubSubType>(
      wsr::dds::LinkWindowTopic("rx"), wsr::dds::TopicKind::kLinkWindow);
  REQUIRE(windows->WaitForReaders(1, std::chrono::seconds(30)));
  auto send_and_wait = [&](const wsr::pairing::LinkWindow& w, uint64_t received) {
    REQUIRE(windows->Write(wsr::dds::ToLinkWindowMsg(w)));
    REQUIRE(windows->WaitForAcks(std::chrono::seconds(10)));
    return status.WaitFor([&](const Heartbeat& h) { return Count(h, "received") >= received; },
                          std::chrono::seconds(30));
  };
  const wsr::pairing::LinkWindow first = StillWindow(1, 1624839912.0);
  Heartbeat hb = send_and_wait(first, 1);
  CHECK(Count(hb, "bearings_computed") == 1);
  // The same window again: recognised, neither replaced nor computed.
  hb = send_and_wait(first, 2);
  CHECK(Count(hb, "bearings_computed") == 1);
  CHECK(Count(hb, "window_id_reused") == 0);
  // Id 1 again with another start (a pairing-service whose clock went back): replaced and computed.
  hb = send_and_wait(StillWindow(1, 1624839930.0), 3);
  CHECK(Count(hb, "window_id_reused") == 1);
  CHECK(Count(hb, "bearings_computed") == 2);
  CHECK(Count(hb, "dropped") + Count(hb, "rejected") == 0);
  std::system(("rm -rf " + dir).c_str());
}

TEST_CASE("Two requesters asking for one window get one computation, each answer with its own id and requester",
          "[sanitize]") {
  // The engine builds a window's Bearing once and keeps only that (not the aperture it came from); each
  // request's copy must carry that request's id and requester and the same measurement.
  EngineUnderTest t("two-requesters");
  auto& answers = t.answers;
  auto& notifier = t.notifier;
  auto& status = t.status;
  auto& windows = t.windows;
  auto& ask = t.ask;
  const wsr::pairing::LinkWindow w = StillWindow(7, 1624839912.0);
  REQUIRE(windows->Write(wsr::dds::ToLinkWindowMsg(w)));
  REQUIRE(windows->WaitForAcks(std::chrono::seconds(10)));
  REQUIRE(status.WaitFor([](const Heartbeat& h) { return Count(h, "received") >= 1; }, std::chrono::seconds(30)).seen);
  REQUIRE(ask->Write(Request("alpha", 11, 5.0)));
  REQUIRE(ask->Write(Request("beta", 22, 5.0)));
  std::map<std::string, wsr_msgs::msg::Bearing> got;
  const auto start = std::chrono::steady_clock::now();
  while (got.size() < 2 && std::chrono::steady_clock::now() - start < std::chrono::seconds(30)) {
    notifier.Wait(std::chrono::milliseconds(100));
    for (auto& [b, rx] : answers->queue().TakeAll()) {
      (void)rx;
      got[b.requester()] = b;
    }
  }
  REQUIRE(got.count("alpha") == 1);
  REQUIRE(got.count("beta") == 1);
  const wsr_msgs::msg::Bearing& a = got.at("alpha");
  const wsr_msgs::msg::Bearing& b = got.at("beta");
  CHECK(a.request_id() == 11);
  CHECK(b.request_id() == 22);
  CHECK(a.status() == wsr_msgs::msg::Bearing_Constants::STATUS_NO_MOTION);
  CHECK(b.status() == a.status());
  CHECK(a.window_id() == 7);
  CHECK(b.window_id() == 7);
  CHECK(b.status_message() == a.status_message());
  CHECK(b.packets_forward() == 100);
  CHECK(b.compute_time_ms() == a.compute_time_ms());  // the same computation, not two
  const Heartbeat hb =
      status.WaitFor([](const Heartbeat& h) { return Count(h, "bearings_computed") >= 1; }, std::chrono::seconds(30));
  CHECK(Count(hb, "bearings_computed") == 1);
}

namespace {

// One real link (the fixture's LOS run, rx ← tx2, mocap poses) as the pairing-service sends it: parts of
// the pairs and poses every 0.5 s of pose time (pairs only once a later pose positions them), then the
// close (the pairs no part had) and the complete window.
struct PartedWindow {
  std::vector<wsr::pairing::LinkWindow> parts;
  wsr::pairing::LinkWindow close;
  wsr::pairing::LinkWindow complete;
};

PartedWindow FixtureLink(uint32_t id) {
  const std::string dir =
      wsr::test::RealRunsDir() + "/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1/";
  const std::string stamp = "2021-06-27_202550";
  const wsr::csi::MacAddress rx_mac{0x00, 0x21, 0x6A, 0x53, 0x89, 0xD2};
  const wsr::csi::MacAddress tx2_mac{0x00, 0x21, 0x6A, 0x3F, 0x17, 0x5A};
  const auto forward =
      wsr::channel::FilterByMac(wsr::csi::ReadDatFile(dir + "csi_rx_" + stamp + ".dat").records, tx2_mac);
  const auto reverse =
      wsr::channel::FilterByMac(wsr::csi::ReadDatFile(dir + "csi_tx2_" + stamp + ".dat").records, rx_mac);
  PartedWindow out;
  wsr::pairing::LinkWindow& w = out.complete;
  w.robot = "rx";
  w.neighbour = "tx2";
  w.window_id = id;
  w.trajectory = wsr::trajectory::ReadTrajectoryFile(dir + "rx_trajectory_" + stamp + "_.csv",
                                                     wsr::trajectory::TrajectoryFormat::kMocap);
  w.window_start_s = w.trajectory.front().t_s;
  w.window_end_s = w.trajectory.back().t_s;
  w.packets_forward = static_cast<uint32_t>(forward.size());
  w.packets_reverse = static_cast<uint32_t>(reverse.size());
  w.packets =
      wsr::pipeline::PairedPackets(wsr::channel::PairByPacketId(forward, reverse), forward, reverse, w.trajectory);
  std::size_t next_pose = 0, next_pair = 0;
  std::vector<char> shipped(w.packets.size(), 0);
  for (double cut = w.window_start_s + 0.5; next_pose < w.trajectory.size(); cut += 0.5) {
    wsr::pairing::LinkWindow part;
    part.kind = wsr::pairing::LinkWindowKind::kPart;
    part.part_index = static_cast<uint32_t>(out.parts.size());
    part.robot = w.robot;
    part.neighbour = w.neighbour;
    part.window_id = id;
    part.window_start_s = w.window_start_s;
    while (next_pose < w.trajectory.size() && w.trajectory[next_pose].t_s <= cut) {
      part.trajectory.push_back(w.trajectory[next_pose++]);
    }
    part.window_end_s = w.trajectory[next_pose - 1].t_s;
    while (next_pair < w.packets.size() && w.packets[next_pair].t_s <= part.window_end_s) {
      if (w.packets[next_pair].t_s >= w.window_start_s) {
        part.packets.push_back(w.packets[next_pair]);
        shipped[next_pair] = 1;
      }
      ++next_pair;
    }
    out.parts.push_back(std::move(part));
  }
  w.part_index = static_cast<uint32_t>(out.parts.size());
  std::vector<wsr::pipeline::PairedPacket> all = std::move(w.packets);
  out.close = w;
  out.close.kind = wsr::pairing::LinkWindowKind::kClose;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (!shipped[k]) out.close.packets.push_back(all[k]);
  }
  w.packets = std::move(all);
  return out;
}

}  // namespace

TEST_CASE(
    "A window summed from its parts gives the complete window's bearing, from its close or with parts lost "
    "or contradicted",
    "[sanitize]") {
  // The engine sums a wanted link's profile as its parts arrive and checks the sums against the complete
  // window at the close (pipeline::StreamingBearing). The reference is the core on the complete window,
  // every channel (what the sums are): the same cell, the variance to float32 rounding. The close joined
  // to the parts is that window, so it is answered without the complete one (whose copy is then skipped);
  // after a lost part the close waits for the complete window, which adds the lost part's pairs. A part
  // whose pair differs from the complete window's is summed over again (the pairing-service then sends no
  // close: its parts are withdrawn).
  EngineUnderTest t("parts");
  wsr::pipeline::BearingConfig exact;  // the engine's bearing config: the core's defaults
  exact.profile_tolerance = 0.0;
  const PartedWindow reference_window = FixtureLink(1);
  const auto reference =
      wsr::pipeline::EstimateBearing(wsr::pipeline::BuildApertureFromPairs(reference_window.complete.packets,
                                                                           reference_window.complete.trajectory, exact),
                                     exact);
  REQUIRE(reference.status == wsr::pipeline::BearingStatus::kOk);
  REQUIRE(reference_window.parts.size() >= 10);

  // Parts a third and two thirds into the pairs (the motion's middle).
  std::vector<std::size_t> with_pairs;
  for (const auto& part : reference_window.parts) {
    if (part.packets.size() > 10) with_pairs.push_back(part.part_index);
  }
  REQUIRE(with_pairs.size() >= 6);
  const std::size_t lost = with_pairs[with_pairs.size() / 3], contradicting = with_pairs[2 * with_pairs.size() / 3];
  struct Case {
    const char* what;
    uint32_t id;
    bool lose;
    bool contradict;
    bool send_close;
    bool send_complete;
  };
  uint32_t request_id = 100;
  for (const Case& c : {Case{"every part, then the close alone", 11, false, false, true, false},
                        Case{"every part, the close and the complete window", 12, false, false, true, true},
                        Case{"a part lost, the close and the complete window", 13, true, false, true, true},
                        Case{"a part contradicts the complete window", 14, false, true, false, true}}) {
    INFO(c.what);
    PartedWindow w = FixtureLink(c.id);
    // The request waits for the next window, so the link is wanted before its first part.
    wsr_msgs::msg::BearingRequest r = Request("alpha", ++request_id, 60.0);
    r.mode(wsr_msgs::msg::BearingRequest_Constants::MODE_NEXT_MOTION);
    REQUIRE(t.ask->Write(r));
    REQUIRE(
        t.status.WaitFor([](const Heartbeat& h) { return Count(h, "pending_requests") == 1; }, std::chrono::seconds(30))
            .seen);
    for (wsr::pairing::LinkWindow& part : w.parts) {
      if (c.lose && part.part_index == lost) continue;
      if (c.contradict && part.part_index == contradicting) part.packets.front().product[0] *= -1.0;
      REQUIRE(t.windows->Write(wsr::dds::ToLinkWindowMsg(part)));
      REQUIRE(t.windows->WaitForAcks(std::chrono::seconds(10)));
    }
    w.close.last_packet_received_ns = w.complete.last_packet_received_ns = wsr::WallClockNs();
    if (c.send_close) REQUIRE(t.windows->Write(wsr::dds::ToLinkWindowMsg(w.close)));
    if (c.send_complete) REQUIRE(t.windows->Write(wsr::dds::ToLinkWindowMsg(w.complete)));
    std::optional<wsr_msgs::msg::Bearing> got;
    const auto start = std::chrono::steady_clock::now();
    while (!got && std::chrono::steady_clock::now() - start < std::chrono::seconds(30)) {
      t.notifier.Wait(std::chrono::milliseconds(100));
      for (auto& [b, rx] : t.answers->queue().TakeAll()) {
        (void)rx;
        if (b.request_id() == request_id) got = b;
      }
    }
    REQUIRE(got.has_value());
    INFO(got->status_message());
    REQUIRE(got->status() == wsr_msgs::msg::Bearing_Constants::STATUS_OK);
    CHECK(got->window_id() == c.id);
    CHECK(got->azimuth_rad() == wsr::DegToRad(wsr::WrapDeg180(reference.azimuth_deg)));
    CHECK(std::abs(got->profile_variance() - reference.profile_variance) < 1e-5);
  }
  const Heartbeat hb = t.status.WaitFor(
      [](const Heartbeat& h) { return Count(h, "bearings_streamed") >= 4 && Count(h, "complete_copies_skipped") >= 1; },
      std::chrono::seconds(30));
  CHECK(Count(hb, "bearings_streamed") == 4);
  CHECK(Count(hb, "bearings_computed") == 4);
  CHECK(Count(hb, "window_part_gaps") == 1);
  CHECK(Count(hb, "stream_refolds") == 1);
  CHECK(Count(hb, "window_parts") == 4 * reference_window.parts.size() - 1);
  CHECK(Count(hb, "window_closes_joined") == 2);
  CHECK(Count(hb, "window_closes_unjoined") == 1);
  CHECK(Count(hb, "complete_copies_skipped") == 1);
}

TEST_CASE("Parts of ever new windows keep at most two open windows per link in the aoa-engine", "[sanitize]") {
  // A writer may send parts under any window ids. Descending ids never make an older window stale, so
  // only the per-link cap bounds them: the two highest ids stay open, every further new id is dropped at
  // once (abandoned_open_windows = parts − 2).
  EngineUnderTest t("open-windows");
  constexpr uint32_t kParts = 200;
  for (uint32_t i = 0; i < kParts; ++i) {
    wsr::pairing::LinkWindow part;
    part.kind = wsr::pairing::LinkWindowKind::kPart;
    part.robot = "rx";
    part.neighbour = "tx2";
    part.window_id = 1000000 - i;
    part.window_start_s = part.window_end_s = 1624839912.0 + i;
    wsr::trajectory::PoseSample pose;
    pose.t_s = part.window_start_s;
    part.trajectory.push_back(pose);
    REQUIRE(t.windows->Write(wsr::dds::ToLinkWindowMsg(part)));
    if (i % 8 == 7) REQUIRE(t.windows->WaitForAcks(std::chrono::seconds(10)));
  }
  REQUIRE(t.windows->WaitForAcks(std::chrono::seconds(10)));
  // Every part is taken or, if the engine's queue was full, counted as dropped; of those taken (in
  // descending ids) all but two were dropped again as open windows.
  const Heartbeat hb =
      t.status.WaitFor([](const Heartbeat& h) { return Count(h, "window_parts") + Count(h, "dropped") >= kParts; },
                       std::chrono::seconds(30));
  CHECK(Count(hb, "window_parts") + Count(hb, "dropped") == kParts);
  REQUIRE(Count(hb, "window_parts") >= 2);
  CHECK(Count(hb, "abandoned_open_windows") == Count(hb, "window_parts") - 2);
}
