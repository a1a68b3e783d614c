// Protocol tests through the real service: four wsr-csi-capture processes (source loopback_radio),
// each started from the shipped config/robots/loopback-{a,b,c,d}.yaml with only the run-specific
// keys changed (t0, ports, DDS domain, output paths), on a test-unique DDS domain with the
// loopback-only profile deploy/dds/loopback.xml. The test itself subscribes to every robot's
// rt/wsr/<robot>/csi and checks:
//  * ids: strictly increasing per requester (its sidecar), no id on two links, the responders'
//    logs hold only ids that were sent;
//  * pairing: every neighbour's forward (requester's log, neighbour's MAC) and reverse (neighbour's
//    log, requester's MAC) records pair by id for >= 95 % of the requests sent (0 % loss configured);
//  * byte-exact logs: every .dat is exactly the concatenation of its records re-framed, and the
//    record bodies are, in order, exactly the payloads the service published over DDS;
//  * bearings from the logs match the geometry of the plane-wave channel (the neighbours'
//    directions from the requester's start);
//  * with two requesters: the token keeps their request intervals apart, hands over, and a
//    requester killed while holding loses the channel after its lease;
//  * with three (each also answering the others): round-robin turns, the holder killed mid-turn,
//    one claim winner by the token's rule, the survivors alternating, never overlapping.
// The team and the checks on its logs are shared with the protocol test (loopback_team.hpp).

#include <catch2/catch.hpp>

#include "free_ports.hpp"
#include "test_domain.hpp"

#include <arpa/inet.h>
#include <linux/capability.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "loopback_team.hpp"
#include "sources/capabilities.hpp"
#include "wsr/capture/mpdu.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/topics.hpp"
#include "wsr_idl/wsr_interfacesPubSubTypes.h"

namespace {

using json = nlohmann::json;
using loopback_team::kNames;
using loopback_team::PairRate;
using loopback_team::ReadAll;
using loopback_team::Sent;
using loopback_team::SentRequests;
using loopback_team::Team;

constexpr uint32_t kSecondRange = 1'000'000'000;  // the second requester's first id
constexpr int kSlotUs = 2000;                     // requester slot period in these runs

// Domain and ports unique to this process (ctest runs tests in parallel).
int Domain() { return wsr::test::ClaimTestDomain(); }
int BasePort() {
  static const int base = wsr::test::FreeUdpPortBlock(8, 53);
  return base;
}

// The shipped configs on this test's DDS domain (loopback-only profile), each service waiting for the
// test's reader, the requester at 'kSlotUs'.
Team WriteConfigs(const std::string& tag, double lead_s, const std::function<void(Team&)>& edit) {
  return loopback_team::WriteConfigs("service-" + tag, lead_s, BasePort(), [&](Team& t) {
    for (const std::string& n : kNames) {
      YAML::Node c = t.config[n];
      c["dds"]["domain_id"] = Domain();
      c["dds"]["profiles_file"] = std::string(WSR_SOURCE_DIR) + "/deploy/dds/loopback.xml";
      c["csi_capture"]["wait_for_readers"] = 1;  // this test's reader: nothing published before it matched is lost
      // 500 requests/s (the shipped 1 kHz halved): every responder logs and publishes every request
      // and every overheard reply, and the test shares two cores with other builds.
      if (c["csi_capture"]["requester"]) c["csi_capture"]["requester"]["slot_period_us"] = kSlotUs;
    }
    if (edit) edit(t);
  });
}

pid_t Spawn(const std::string& config, const std::string& log) {
  std::fflush(stdout);  // else the child's freopen writes this process's buffered output again
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    std::freopen(log.c_str(), "a", stdout);
    ::execl(WSR_CSI_CAPTURE, WSR_CSI_CAPTURE, "--config", config.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// A requester-token sample as the test's reader received it (wall clock at reception).
struct TokenSeen {
  wsr::capture::TokenMessage m;
  int64_t received_ns;
};

// The test's own DDS participant: one reader per robot's CSI topic, and one of the requester token.
struct CsiTap {
  wsr::dds::Participant participant;
  std::map<std::string, std::unique_ptr<wsr::dds::Reader<wsr_msgs::msg::CsiFrame>>> readers;
  std::unique_ptr<wsr::dds::Reader<wsr_msgs::msg::RequesterToken>> token_reader;
  std::map<std::string, std::vector<wsr_msgs::msg::CsiFrame>> frames;
  std::vector<TokenSeen> tokens;
  static wsr::dds::ParticipantOptions Options() {
    wsr::dds::ParticipantOptions o;
    o.domain_id = Domain();
    o.name = "capture-service-test";
    o.profiles_file = std::string(WSR_SOURCE_DIR) + "/deploy/dds/loopback.xml";
    return o;
  }
  CsiTap() : participant(Options()) {
    for (const std::string& n : kNames) {
      readers[n] = participant.CreateReader<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
          wsr::dds::CsiTopic(n), wsr::dds::TopicKind::kCsi, 1 << 20, nullptr);
    }
    token_reader = participant.CreateReader<wsr_msgs::msg::RequesterToken, wsr_msgs::msg::RequesterTokenPubSubType>(
        wsr::dds::kRequesterTokenTopic, wsr::dds::TopicKind::kRequesterToken, 1 << 16, nullptr);
  }
  void Drain() {
    for (auto& [n, r] : readers) {
      for (auto& [f, t] : r->queue().TakeAll()) frames[n].push_back(std::move(f));
    }
    for (auto& [msg, t] : token_reader->queue().TakeAll()) {
      std::string error;
      if (const auto m = wsr::dds::FromTokenMsg(msg, &error)) tokens.push_back({*m, t});
    }
  }
};

// What the team left, and the CSI frames the test received over DDS.
struct Result : loopback_team::Result {
  std::map<std::string, std::vector<wsr_msgs::msg::CsiFrame>> frames;
  std::vector<TokenSeen> tokens;  // every requester-token sample, in order of reception
};

// Runs the team until t0 + run_s, then SIGTERM; 'during' may act meanwhile (returns robots it killed).
Result Run(Team& t, double run_s, const std::function<std::set<std::string>(Team&)>& during = {}) {
  CsiTap tap;
  for (const std::string& n : kNames) t.pid[n] = Spawn(loopback_team::ConfigPath(t, n), t.dir + "/log_" + n + ".txt");
  // Each service binds its air port before it creates its CSI writer: once all four writers matched,
  // every robot can hear the first request (a datagram to an unbound port vanishes uncounted).
  for (const std::string& n : kNames) {
    while (tap.readers[n]->MatchedWriters() < 1 && wsr::WallClockNs() < t.t0_ns) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    INFO("robot " << n << " was not up before t0; raise the lead time (log: " << t.dir << "/log_" << n << ".txt)");
    REQUIRE(tap.readers[n]->MatchedWriters() >= 1);
  }
  std::set<std::string> killed;
  if (during) killed = during(t);
  while (wsr::WallClockNs() < t.t0_ns + static_cast<int64_t>(run_s * 1e9)) {
    tap.Drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // A service stops at SIGTERM after the message at hand: a process that fell behind on a loaded
  // machine would lose its backlog. Every logged record is published, so wait until no robot's
  // stream has grown for 300 ms (at most 5 s more).
  {
    const auto total = [&] {
      std::size_t n = 0;
      for (const auto& [name, f] : tap.frames) n += f.size();
      return n;
    };
    std::size_t last = total();
    auto quiet_since = std::chrono::steady_clock::now();
    const auto cap = quiet_since + std::chrono::seconds(5);
    while (std::chrono::steady_clock::now() < cap &&
           std::chrono::steady_clock::now() - quiet_since < std::chrono::milliseconds(300)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      tap.Drain();
      if (total() != last) {
        last = total();
        quiet_since = std::chrono::steady_clock::now();
      }
    }
  }
  for (const std::string& n : kNames) {
    if (!killed.count(n)) ::kill(t.pid[n], SIGTERM);
  }
  for (const std::string& n : kNames) {
    int status = 0;
    ::waitpid(t.pid[n], &status, 0);
    INFO("robot " << n << " log: " << t.dir << "/log_" << n << ".txt");
    if (killed.count(n)) {
      CHECK(WIFSIGNALED(status));
    } else {
      REQUIRE(WIFEXITED(status));
      REQUIRE(WEXITSTATUS(status) == 0);
    }
  }
  // Frames still in flight when the services stopped.
  for (int i = 0; i < 10; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    tap.Drain();
  }
  Result r;
  static_cast<loopback_team::Result&>(r) = loopback_team::Load(t, killed);
  r.frames = tap.frames;
  r.tokens = tap.tokens;
  return r;
}

// Time of the requester's latest request_sent (0 = none yet), from the tail of its sidecar only:
// parsing the whole file every few ms would be too slow to catch it transmitting.
int64_t LastRequestNs(const std::string& dir, const std::string& requester) {
  std::ifstream in(dir + "/csi_" + requester + ".jsonl", std::ios::binary | std::ios::ate);
  if (!in) return 0;
  const std::streamoff size = in.tellg();
  const std::streamoff from = size > 8192 ? size - 8192 : 0;
  in.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.read(&tail[0], static_cast<std::streamsize>(tail.size()));
  for (std::size_t end = tail.size(); end > 0;) {
    const std::size_t start = tail.rfind('\n', end - 1);
    const std::string line =
        tail.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1));
    if (line.find("\"request_sent\"") != std::string::npos) {
      const auto j = json::parse(line, nullptr, false);
      if (!j.is_discarded()) return j.at("real_ns").get<int64_t>();
    }
    if (start == std::string::npos) break;
    end = start;
  }
  return 0;
}

// A turn on the channel as the requests show it: a run of consecutive requests (all requesters'
// merged in time) of one requester.
struct Turn {
  std::string requester;
  int64_t first_ns = 0, last_ns = 0;
  std::size_t requests = 0;
};
std::vector<Turn> Turns(const std::map<std::string, std::vector<Sent>>& sent) {
  std::vector<std::pair<int64_t, std::string>> all;
  for (const auto& [name, list] : sent) {
    for (const Sent& s : list) all.emplace_back(s.realtime_ns, name);
  }
  std::sort(all.begin(), all.end());
  std::vector<Turn> turns;
  for (const auto& [t, name] : all) {
    if (turns.empty() || turns.back().requester != name) turns.push_back({name, t, t, 0});
    turns.back().last_ns = t;
    ++turns.back().requests;
  }
  return turns;
}
// Silence between two turns: the previous holder's last request to the next one's first.
double GapMs(const Turn& before, const Turn& after) {
  return 1e-6 * static_cast<double>(after.first_ns - before.last_ns);
}
// A request occupies [t, t + 1 ms) (request, turnaround and reply take ~0.3 ms): turns closer than
// 'gap_min_s' overlap on the air. Two free-running 2 ms schedules would put about half of their
// neighbouring requests closer.
std::size_t Overlaps(const std::vector<Turn>& turns, double gap_min_s) {
  std::size_t n = 0;
  for (std::size_t i = 1; i < turns.size(); ++i) n += GapMs(turns[i - 1], turns[i]) < gap_min_s * 1e3;
  return n;
}
// "min a ms, median b ms, max c ms" of handover gaps.
std::string GapFigures(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  char buf[96];
  std::snprintf(buf, sizeof(buf), "min %.2f ms, median %.2f ms, max %.2f ms", ms.empty() ? 0.0 : ms.front(),
                ms.empty() ? 0.0 : ms[ms.size() / 2], ms.empty() ? 0.0 : ms.back());
  return buf;
}

// The .dat bodies, exactly as framed on disk: [BE16 L][code][body].
std::vector<std::vector<uint8_t>> RawBodies(const std::vector<uint8_t>& bytes) {
  std::vector<std::vector<uint8_t>> out;
  std::size_t i = 0;
  while (i + 3 <= bytes.size()) {
    const std::size_t len = (static_cast<std::size_t>(bytes[i]) << 8) | bytes[i + 1];
    if (len < 1 || i + 2 + len > bytes.size()) break;
    if (bytes[i + 2] == 0xBB)
      out.emplace_back(bytes.begin() + static_cast<long>(i + 3), bytes.begin() + static_cast<long>(i + 2 + len));
    i += 2 + len;
  }
  return out;
}

void CheckByteExact(const Result& r, const std::string& n, bool check_dds) {
  loopback_team::CheckDatByteExact(r, n);
  INFO("log of " << n);
  if (!check_dds) return;
  const auto& bytes = r.dat_bytes.at(n);
  // What the service published is what it logged, record for record.
  const auto bodies = RawBodies(bytes);
  const auto& frames = r.frames.at(n);
  CHECK(frames.size() == bodies.size());
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < std::min(frames.size(), bodies.size()); ++i) {
    if (frames[i].payload() != bodies[i] || frames[i].frame_seq() != i) ++mismatches;
  }
  CHECK(mismatches == 0);
  std::printf("  %s: %zu records logged, %zu frames received over DDS, %zu differ\n", n.c_str(), bodies.size(),
              frames.size(), mismatches);
}

}  // namespace

#ifdef WSR_SLOW_BUILD
constexpr double kLeadS = 6.0;      // sanitizer builds start processes several times slower
constexpr double kRateFloor = 0.1;  // and skip more slots: fraction of the nominal 1 kHz required
#else
constexpr double kLeadS = 2.5;
constexpr double kRateFloor = 0.3;
#endif

TEST_CASE("csi-capture service: 4 robots on the loopback radio, 10 s, no loss") {
  const double lead_s = kLeadS, requesting_s = 9.0;
  Team team = WriteConfigs("four", lead_s, [&](Team& t) {
    // Requests for 9 s from t0 + 0.3 s; the last 0.7 s only collect late replies.
    t.config["A"]["csi_capture"]["requester"]["stop_after_s"] = requesting_s;
  });
  const Result r = Run(team, 10.0);
  const auto sent = SentRequests(r.dir, "A");
  std::printf("service, WSR kernel: %zu requests (ids %u..%u), %llu slots skipped\n", sent.size(),
              sent.empty() ? 0u : sent.front().id, sent.empty() ? 0u : sent.back().id,
              static_cast<unsigned long long>(r.summary.at("A")["requests"]["skipped_slots"].get<uint64_t>()));
  REQUIRE(sent.size() > 9.0e6 / kSlotUs * kRateFloor);  // 9 s of slots, less what a loaded machine skips
  CHECK(sent.front().id == 2);
  CHECK(r.summary.at("A")["token"]["acquired_by_claim"].get<int>() == 1);  // alone on the channel
  loopback_team::CheckAllUp(r);
  loopback_team::CheckIds(r, "A", sent, {"B", "C", "D"});
  for (const std::string& n : kNames) CheckByteExact(r, n, true);
  const auto& per = r.summary.at("A")["requests"]["per_neighbour"];
  for (const char* n : {"B", "C", "D"}) {
    INFO("link A-" << n);
    CHECK(PairRate(r, "A", n, per[n].get<std::size_t>()) >= 0.95);
  }
  loopback_team::CheckBearings(r, 3.0);
}

TEST_CASE("csi-capture service: two requesters share the channel through the token") {
  const double lead_s = kLeadS;
  const double gap_min_s = 1e-3;  // a request + turnaround + reply takes ~0.3 ms
  Team team = WriteConfigs("token", lead_s, [&](Team& t) {
    // D becomes a second requester (same requester section as A's, its own id state and a disjoint
    // id range); both visit the pure responders B and C; turns of 1 s.
    YAML::Node req = YAML::Clone(t.config["A"]["csi_capture"]["requester"]);
    req["packet_id_state_file"] = t.dir + "/packet_id_D.state";
    req["first_packet_id"] = kSecondRange;
    t.config["D"]["csi_capture"]["requester"] = req;
    for (const char* n : {"A", "D"}) {
      YAML::Node q = t.config[n]["csi_capture"]["requester"];
      q["token"]["turn_s"] = 1.0;
      YAML::Node list;
      for (const char* nb : {"B", "C"}) {
        YAML::Node e;
        e["name"] = nb;
        list.push_back(e);
      }
      q["neighbours"] = list;
    }
  });
  int64_t kill_ns = 0;
  const Result r = Run(team, 9.0, [&](Team& t) {
    // From t0 + 5 s, kill A (SIGKILL: no release) while it transmits, 0.2-0.6 s after D's last request:
    // A's turn began after that request, so it is inside its 1 s turn and has not handed over (a kill
    // just after a handover would let D go on at once, not after the lease).
    std::this_thread::sleep_until(std::chrono::system_clock::time_point(std::chrono::nanoseconds(t.t0_ns)) +
                                  std::chrono::seconds(5));
    const int64_t give_up = wsr::WallClockNs() + 3'000'000'000;
    int64_t d_last = 0;  // the latest seen: a sidecar's tail loses it soon after the turn
    while (wsr::WallClockNs() < give_up) {
      const int64_t last = LastRequestNs(t.dir, "A");
      d_last = std::max(d_last, LastRequestNs(t.dir, "D"));
      const int64_t now = wsr::WallClockNs();
      if (last > d_last && now - last < 20'000'000 && now - d_last >= 200'000'000 && now - d_last < 600'000'000) {
        ::kill(t.pid["A"], SIGKILL);
        kill_ns = wsr::WallClockNs();
        return std::set<std::string>{"A"};
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return std::set<std::string>{};
  });
  REQUIRE(kill_ns > 0);  // A was seen transmitting and killed
  const auto a = SentRequests(r.dir, "A");
  const auto d = SentRequests(r.dir, "D");
  // About 2.5 s of turns each before the kill; the check is that both transmitted at all.
  REQUIRE(a.size() > 100);
  REQUIRE(d.size() > 100);
  // Each requester's ids only grow, and the two ranges never meet (no id on two requesters).
  for (const auto* list : {&a, &d}) {
    for (std::size_t i = 1; i < list->size(); ++i) CHECK((*list)[i].id > (*list)[i - 1].id);
  }
  CHECK(a.front().id == 2);
  CHECK(d.front().id == kSecondRange);
  CHECK(a.back().id < d.front().id);
  for (const std::string& n : kNames) CheckByteExact(r, n, n != "A");  // A's DDS stream ended with a kill

  // Consecutive requests of different requesters must be 1 ms apart (Overlaps).
  const auto turns = Turns({{"A", a}, {"D", d}});
  const std::size_t overlaps = Overlaps(turns, gap_min_s);
  std::vector<double> handover_ms;
  for (std::size_t i = 1; i < turns.size(); ++i) {  // all but the kill's gap
    if (turns[i - 1].last_ns < a.back().realtime_ns) handover_ms.push_back(GapMs(turns[i - 1], turns[i]));
  }
  std::printf("two requesters: A %zu requests, D %zu, %zu switches, %zu overlapping; handover gap %s\n", a.size(),
              d.size(), turns.size() - 1, overlaps, GapFigures(handover_ms).c_str());
  CHECK(overlaps == 0);
  // ~5 s of 1 s turns before the kill: at least 3 handovers, and not many more (no ping-pong).
  CHECK(handover_ms.size() >= 3);
  CHECK(handover_ms.size() <= 7);
  // A handover takes a DDS delivery + the 2 ms guard (median ~5 ms here, more on a loaded machine);
  // one that failed would wait for the lease (500 ms) and a claim (150 ms).
  for (double g : handover_ms) CHECK(g < 450.0);
  const auto& dt = r.summary.at("D")["token"];
  CHECK(dt["acquired_by_handover"].get<int>() >= 2);
  CHECK(dt["handovers_sent"].get<int>() >= 1);

  // After the kill: D waits for A's lease (500 ms from A's last heartbeat, sent <= 50 ms before its
  // last request) and its 150 ms claim, then transmits again.
  const int64_t a_last = a.back().realtime_ns;
  int64_t d_next = 0;
  for (const Sent& s : d) {
    if (s.realtime_ns > a_last) {
      d_next = s.realtime_ns;
      break;
    }
  }
  REQUIRE(d_next > 0);
  const double takeover_s = 1e-9 * static_cast<double>(d_next - a_last);
  std::printf("  A killed while holding; D transmits %.3f s after A's last request (lease 0.5 s + claim 0.15 s)\n",
              takeover_s);
  CHECK(takeover_s >= 0.55);
  CHECK(takeover_s < 1.5);
  CHECK(dt["expiries_seen"].get<int>() >= 1);
  CHECK(dt["acquired_by_claim"].get<int>() >= 1);
  // Every request of each requester inside its turns was answered (0 % loss): pairing >= 95 %.
  std::map<std::string, std::size_t> to;
  for (const Sent& s : d) ++to[s.neighbour];
  for (const char* n : {"B", "C"}) {
    INFO("link D-" << n);
    CHECK(PairRate(r, "D", n, to[n], {d.front().id, d.back().id}) >= 0.95);
  }
  // A was killed: its requests up to the kill still pair (both logs survive a SIGKILL).
  to.clear();
  for (const Sent& s : a) ++to[s.neighbour];
  for (const char* n : {"B", "C"}) {
    INFO("link A-" << n);
    CHECK(PairRate(r, "A", n, to[n], {a.front().id, a.back().id}) >= 0.95);
  }
}

TEST_CASE("csi-capture service: three requesters share the channel, the holder is killed mid-turn") {
  const double gap_min_s = 1e-3;                                // a request + turnaround + reply takes ~0.3 ms
  const std::vector<std::string> requesters = {"A", "C", "D"};  // handovers go round-robin in name order
  const std::map<std::string, uint32_t> first_id = {{"A", 2}, {"C", kSecondRange / 2}, {"D", kSecondRange}};
  Team team = WriteConfigs("token3", kLeadS, [&](Team& t) {
    // C and D become requesters too (A's requester section, their own id state and disjoint id ranges),
    // turns of 1 s. Each visits every other robot on the air (the default list): B, and the two other
    // requesters, whose emulated WSR kernels answer while they do not hold the token.
    for (const char* n : {"C", "D"}) {
      YAML::Node req = YAML::Clone(t.config["A"]["csi_capture"]["requester"]);
      req["packet_id_state_file"] = t.dir + "/packet_id_" + n + ".state";
      req["first_packet_id"] = first_id.at(n);
      t.config[n]["csi_capture"]["requester"] = req;
    }
    for (const std::string& n : requesters) t.config[n]["csi_capture"]["requester"]["token"]["turn_s"] = 1.0;
  });
  // The bounds below follow from the token timing as configured (the shipped lease 0.5 s, heartbeat
  // 50 ms, claim wait 0.15 s, peer timeout 1 s; turns of 1 s).
  const YAML::Node tok = team.config.at("A")["csi_capture"]["requester"]["token"];
  const double lease_s = tok["lease_ms"].as<double>() / 1e3, heartbeat_s = tok["heartbeat_ms"].as<double>() / 1e3;
  const double claim_s = tok["claim_wait_ms"].as<double>() / 1e3, turn_s = tok["turn_s"].as<double>();
  const double peer_timeout_s = tok["peer_timeout_ms"].as<double>() / 1e3;
  // The new holder's first turn ends >= lease - heartbeat + claim + turn after the dead one was last
  // heard: by then the dead one is no candidate for a handover (else that handover would cost a lease).
  REQUIRE(peer_timeout_s + 0.1 < lease_s - heartbeat_s + claim_s + turn_s);

  std::string killed;
  int64_t kill_ns = 0;
  const Result r = Run(team, 11.0, [&](Team& t) {
    // From t0 + 4 s (first slot at t0 + 0.3 s, 1 s turns: all three have had turns), SIGKILL (no
    // release) the requester transmitting now, 'from'-0.6 s after the previous holder's last request:
    // its turn began after that request, so it is less than 0.6 s into its 1 s turn and has not handed
    // over. 'from' (0.2-0.5 s) varies with the pid in steps prime to the 50 ms heartbeat period, so
    // runs kill at different phases of the holder's heartbeats (takeover 0.6-0.65 s).
    const int64_t from_ns = 200'000'000 + 43'000'000 * (::getpid() % 8);
    std::this_thread::sleep_until(std::chrono::system_clock::time_point(std::chrono::nanoseconds(t.t0_ns)) +
                                  std::chrono::seconds(4));
    const int64_t give_up = t.t0_ns + 7'000'000'000;
    // The latest request seen of each: a sidecar's tail loses it soon after the turn (received frames follow).
    std::map<std::string, int64_t> last;
    while (wsr::WallClockNs() < give_up) {
      for (const std::string& n : requesters) last[n] = std::max(last[n], LastRequestNs(t.dir, n));
      const auto holder =
          std::max_element(last.begin(), last.end(), [](const auto& x, const auto& y) { return x.second < y.second; });
      int64_t previous = 0;  // the previous holder's last request
      for (const auto& [n, ns] : last) {
        if (n != holder->first) previous = std::max(previous, ns);
      }
      const bool all_had_turns = std::all_of(last.begin(), last.end(), [](const auto& x) { return x.second > 0; });
      const int64_t now = wsr::WallClockNs();
      if (all_had_turns && now - holder->second < 20'000'000 && now - previous >= from_ns &&
          now - previous < 600'000'000) {
        ::kill(t.pid[holder->first], SIGKILL);
        kill_ns = wsr::WallClockNs();
        killed = holder->first;
        return std::set<std::string>{killed};
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return std::set<std::string>{};
  });
  REQUIRE(kill_ns > 0);  // a holder was seen transmitting and killed
  std::map<std::string, std::vector<Sent>> sent;
  std::vector<std::string> survivors;
  for (const std::string& n : requesters) {
    sent[n] = SentRequests(r.dir, n);
    REQUIRE(!sent[n].empty());
    if (n != killed) survivors.push_back(n);
  }
  // Each requester's ids only grow, from its own first id, and the ranges never meet.
  for (const std::string& n : requesters) {
    INFO("requester " << n);
    CHECK(sent[n].front().id == first_id.at(n));
    for (std::size_t i = 1; i < sent[n].size(); ++i) CHECK(sent[n][i].id > sent[n][i - 1].id);
  }
  CHECK(sent["A"].back().id < first_id.at("C"));
  CHECK(sent["C"].back().id < first_id.at("D"));
  for (const std::string& n : kNames) CheckByteExact(r, n, n != killed);  // the killed one's DDS stream ended early

  // (1) No two requests of different requesters closer than the guard, before or after the kill.
  const auto turns = Turns(sent);
  const std::size_t overlaps = Overlaps(turns, gap_min_s);
  const int64_t dead_last = sent[killed].back().realtime_ns;
  std::size_t k = 0;  // the killed holder's last turn
  while (k < turns.size() && !(turns[k].requester == killed && turns[k].last_ns == dead_last)) ++k;
  REQUIRE(k + 1 < turns.size());  // someone transmitted after it
  std::vector<double> before_ms, after_ms;
  for (std::size_t i = 1; i <= k; ++i) before_ms.push_back(GapMs(turns[i - 1], turns[i]));
  for (std::size_t i = k + 2; i < turns.size(); ++i) after_ms.push_back(GapMs(turns[i - 1], turns[i]));
  const std::string winner = turns[k + 1].requester;
  const double takeover_s = 1e-3 * GapMs(turns[k], turns[k + 1]);
  std::map<std::string, std::size_t> before_kill;
  for (std::size_t i = 0; i <= k; ++i) before_kill[turns[i].requester] += turns[i].requests;
  std::printf(
      "three requesters: A %zu requests, C %zu, D %zu; %zu turns, %zu overlapping; %s killed %.1f ms after its "
      "last request, %.3f s into its turn; before the kill %zu handovers, gap %s\n",
      sent["A"].size(), sent["C"].size(), sent["D"].size(), turns.size(), overlaps, killed.c_str(),
      1e-6 * static_cast<double>(kill_ns - dead_last), 1e-9 * static_cast<double>(dead_last - turns[k].first_ns),
      before_ms.size(), GapFigures(before_ms).c_str());
  std::printf(
      "  %s transmits %.3f s after %s's last request (lease %.2f s + claim %.2f s); then %zu handovers, gap %s\n",
      winner.c_str(), takeover_s, killed.c_str(), lease_s, claim_s, after_ms.size(), GapFigures(after_ms).c_str());
  CHECK(overlaps == 0);

  // (2) Before the kill all three took turns, in the round-robin order (the next name after the
  // holder's, wrapping), each turn ending by a handover: one that failed would wait for a lease and a
  // claim (>= 0.55 s, below). The killed turn began >= t0 + 3.4 s, so the three turns before it began
  // after the first slot (t0 + 0.3 s): each requester had a whole turn, less what a loaded machine skips.
  for (const std::string& n : requesters) {
    INFO("requests of " << n << " before the kill");
    CHECK(static_cast<double>(before_kill[n]) > turn_s * 1e6 / kSlotUs * kRateFloor);
  }
  const auto next_of = [&](const std::string& n) {
    const auto it = std::upper_bound(requesters.begin(), requesters.end(), n);
    return it == requesters.end() ? requesters.front() : *it;
  };
  for (std::size_t i = 1; i <= k; ++i) {
    INFO("turn " << i << " of " << turns[i].requester << " after " << turns[i - 1].requester);
    CHECK(turns[i].requester == next_of(turns[i - 1].requester));
  }
  CHECK(before_ms.size() >= 2);  // the three visited each other
  for (double g : before_ms) CHECK(g < 450.0);
  // Every turn lasts turn_s from its acquisition: not more handovers than whole turns fit, plus one.
  CHECK(static_cast<double>(before_ms.size()) <=
        1e-9 * static_cast<double>(dead_last - turns[0].first_ns) / turn_s + 1.0);

  // (3) Takeover: a survivor's view of the dead holder's lease ends >= lease after its last heartbeat,
  // which it sent <= 1 heartbeat before its last request; then the claim wait. 50 ms of slack for
  // the time between a token poll and the stamp of the request after it (as in the two-requester test).
  // Upper bound: lease + claim, a second claim wait if a late claim of a smaller name wins, and a
  // loaded machine's slow loops.
  CHECK(takeover_s >= lease_s - heartbeat_s + claim_s - 0.05);
  CHECK(takeover_s < lease_s + 2 * claim_s + 1.2);
  // Then the survivors alternate by handovers: the dead one's peer timeout has passed before the new
  // holder's turn ends (REQUIRE above), so no handover goes to it. The run leaves >= 11 - 7 - 2 = 2 s
  // after the takeover: >= 1 handover.
  CHECK(after_ms.size() >= 1);
  for (double g : after_ms) CHECK(g < 450.0);
  for (std::size_t i = k + 1; i < turns.size(); ++i) CHECK(turns[i].requester != killed);

  // (4) On the token topic as the test received it: the dead one's last sample names itself the
  // holder (seq s); the claims of seq s + 1 come from survivors only; equal claims go to the smaller
  // name, and claim_wait exists so that every claim is heard before the claimant transmits: the
  // smallest claimant is the one that took over, both survivors end up naming it, and it (not a
  // second holder) hands seq s + 1 on, by handover, to the other survivor.
  const TokenSeen* dead_sample = nullptr;
  for (const TokenSeen& s : r.tokens) {
    if (s.m.sender == killed) dead_sample = &s;
  }
  REQUIRE(dead_sample != nullptr);
  CHECK(dead_sample->m.holder == killed);
  const uint64_t s_dead = dead_sample->m.seq;
  std::set<std::string> claimants;
  std::map<std::string, std::string> named;  // survivor -> holder of seq s + 1 in its last such sample
  const TokenSeen* handover = nullptr;       // the first sample of seq s + 2
  for (const TokenSeen& s : r.tokens) {
    if (s.m.seq == s_dead + 1) {
      CHECK(s.m.origin == wsr::capture::TokenOrigin::kClaim);
      if (s.m.holder == s.m.sender) claimants.insert(s.m.sender);
      named[s.m.sender] = s.m.holder;
    }
    if (s.m.seq == s_dead + 2 && !handover) handover = &s;
  }
  std::string claim_list;
  for (const auto& c : claimants) claim_list += c + " ";
  std::printf("  token: %s held seq %llu; claims of seq %llu by %s; %zu samples seen\n", killed.c_str(),
              static_cast<unsigned long long>(s_dead), static_cast<unsigned long long>(s_dead + 1), claim_list.c_str(),
              r.tokens.size());
  REQUIRE(!claimants.empty());
  CHECK(claimants.count(killed) == 0);
  CHECK(*claimants.begin() == winner);
  for (const std::string& n : survivors) {
    INFO("survivor " << n << "'s last view of seq s + 1");
    CHECK(named[n] == winner);
  }
  REQUIRE(handover != nullptr);
  CHECK(handover->m.origin == wsr::capture::TokenOrigin::kHandover);
  CHECK(handover->m.sender == winner);
  CHECK(handover->m.holder != winner);
  CHECK(handover->m.holder != killed);
  // The same in the survivors' summaries: the winner saw the lease expire and acquired by claim; a
  // survivor whose claim lost to the winner's counted it.
  const auto& wt = r.summary.at(winner)["token"];
  CHECK(wt["expiries_seen"].get<int>() >= 1);
  CHECK(wt["acquired_by_claim"].get<int>() >= 1);
  for (const std::string& n : survivors) {
    if (n != winner && claimants.count(n)) CHECK(r.summary.at(n)["token"]["claims_lost"].get<int>() >= 1);
    CHECK(r.summary.at(n)["token"]["acquired_by_handover"].get<int>() >= 1);
  }

  // (5) Every request inside the turns was answered (0 % loss): pairing >= 95 % per link, inside the
  // requester's own id range; a link to the killed robot counts only the requests sent before the kill.
  for (const std::string& n : requesters) {
    std::map<std::string, std::pair<std::size_t, uint32_t>> to;  // neighbour -> (requests, last id)
    for (const Sent& s : sent[n]) {
      if (s.neighbour == killed && s.realtime_ns >= kill_ns) continue;
      ++to[s.neighbour].first;
      to[s.neighbour].second = s.id;
    }
    for (const std::string& nb : kNames) {
      if (nb == n) continue;
      INFO("link " << n << "-" << nb);
      CHECK(PairRate(r, n, nb, to[nb].first, {first_id.at(n), to[nb].second}) >= 0.95);
    }
  }
}

TEST_CASE("csi-capture service: stock kernel, user-space responders, 0xC1 pairing") {
  Team team = WriteConfigs("stock", kLeadS, [&](Team& t) {
    for (const std::string& n : kNames) t.config[n]["csi_capture"]["kernel"] = "stock";
    for (const char* n : {"B", "C", "D"}) t.config[n]["csi_capture"]["responder"]["enabled"] = true;
    t.config["A"]["csi_capture"]["requester"]["stop_after_s"] = 4.5;
  });
  const Result r = Run(team, 5.5);
  const auto sent = SentRequests(r.dir, "A");
  REQUIRE(sent.size() > 4.5e6 / kSlotUs * kRateFloor);  // 4.5 s of slots, less what a loaded machine skips
  loopback_team::CheckAllUp(r);
  loopback_team::CheckIds(r, "A", sent, {"B", "C", "D"});
  for (const std::string& n : kNames) CheckByteExact(r, n, true);
  // The stock 0xBB records were extended with MAC and id from their 0xC1: WSR records on disk.
  for (const auto& rec : r.dat.at("B").records) CHECK(rec.format == wsr::csi::RecordFormat::kWsr);
  const auto& per = r.summary.at("A")["requests"]["per_neighbour"];
  for (const char* n : {"B", "C", "D"}) {
    INFO("link A-" << n);
    CHECK(PairRate(r, "A", n, per[n].get<std::size_t>()) >= 0.95);
    const auto& resp = r.summary.at(n)["responder"];
    std::printf(
        "  user-space responder %s: %llu replies, latency mean %.1f us, p50 %.0f us, p99 %.0f us, max %.0f us\n", n,
        static_cast<unsigned long long>(resp["replies"].get<uint64_t>()), resp["latency"]["mean_us"].get<double>(),
        resp["latency"]["p50_us"].get<double>(), resp["latency"]["p99_us"].get<double>(),
        resp["latency"]["max_us"].get<double>());
    // Every request addressed to it was answered exactly once (0 % loss on the air).
    CHECK(resp["replies"].get<uint64_t>() == per[n].get<uint64_t>());
  }
}

TEST_CASE("csi-capture service: radio config errors name the file and the key, exit code 2", "[sanitize]") {
  struct Bad {
    const char* robot;
    std::function<void(YAML::Node&)> edit;
    const char* expect;
  };
  const std::vector<Bad> cases = {
      {"B", [](YAML::Node& c) { c["csi_capture"]["ack_len"] = 58; }, "csi_capture.ack_len: 58 must be odd"},
      {"B", [](YAML::Node& c) { c["csi_capture"]["responder"]["enabled"] = true; }, "csi_capture.responder.enabled"},
      {"A", [](YAML::Node& c) { c["csi_capture"]["requester"]["token"]["heartbeat_ms"] = 400; },
       "heartbeat_ms must be at most a third of token.lease_ms"},
      {"A", [](YAML::Node& c) { c["csi_capture"]["requester"]["slot_period_us"] = 50; },
       "csi_capture.requester.slot_period_us"},
      {"C", [](YAML::Node& c) { c["robot"]["name"] = "E"; }, "csi_capture.loopback_radio.robots: this robot ('E')"},
      {"C", [](YAML::Node& c) { c["csi_capture"]["loopback_radio"]["channel_model"] = "ray"; },
       "csi_capture.loopback_radio.channel_model: 'ray' is not one of: plane, sim"},
      {"A", [](YAML::Node& c) { c["csi_capture"]["requester"]["neighbours"][0]["name"] = "Z"; },
       "'Z' is not on the loopback air"},
  };
  Team team = WriteConfigs("bad", 0.0, {});
  for (std::size_t i = 0; i < cases.size(); ++i) {
    YAML::Node c = YAML::Clone(team.config[cases[i].robot]);
    cases[i].edit(c);
    const std::string path = team.dir + "/bad" + std::to_string(i) + ".yaml";
    std::ofstream(path) << c << "\n";
    const std::string log = team.dir + "/bad" + std::to_string(i) + ".txt";
    const pid_t pid = Spawn(path, log);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const auto text = ReadAll(log);
    const std::string out(text.begin(), text.end());
    INFO("case " << i << ": " << out);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 2);
    CHECK(out.find(path) != std::string::npos);
    CHECK(out.find(cases[i].expect) != std::string::npos);
  }
}

TEST_CASE("csi-capture service: SCHED_FIFO responder, and the warning naming CAP_SYS_NICE without it", "[sanitize]") {
  Team team = WriteConfigs("fifo", 0.0, [&](Team& t) {
    YAML::Node c = t.config["B"]["csi_capture"];
    c["kernel"] = "stock";
    c["responder"]["enabled"] = true;
    c["responder"]["sched_fifo_priority"] = 10;
  });
  const std::string config = team.dir + "/B.yaml";
  // Starts B alone, waits for its start-up line about the responder, stops it; returns its log.
  const auto run = [&](const std::vector<std::string>& prefix, const std::string& tag) {
    const std::string log = team.dir + "/fifo_" + tag + ".txt";
    std::fflush(stdout);
    const pid_t pid = ::fork();
    if (pid == 0) {
      std::freopen(log.c_str(), "w", stderr);
      std::freopen(log.c_str(), "a", stdout);
      std::vector<std::string> args = prefix;
      args.insert(args.end(), {WSR_CSI_CAPTURE, "--config", config});
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execvp(argv[0], argv.data());
      ::_exit(127);
    }
    std::string text;
    for (int i = 0; i < 300 && text.find("radio: kernel") == std::string::npos; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto b = ReadAll(log);
      text.assign(b.begin(), b.end());
    }
    ::kill(pid, SIGTERM);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const auto b = ReadAll(log);
    text.assign(b.begin(), b.end());
    INFO(text);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);  // refused priority: a warning, the service runs on
    return text;
  };
  const bool have_nice = wsr::csi_capture::CheckEffectiveCapabilities({CAP_SYS_NICE}, "").ok();
  const std::string plain = run({}, "plain");
  if (have_nice) {
    CHECK(plain.find("responder: SCHED_FIFO priority 10") != std::string::npos);
  } else {
    CHECK(plain.find("CAP_SYS_NICE") != std::string::npos);
  }
  // Without CAP_SYS_NICE in the bounding set (setpriv needs CAP_SETPCAP to drop it).
  if (wsr::csi_capture::CheckEffectiveCapabilities({CAP_SETPCAP}, "").ok() && ::access("/usr/bin/setpriv", X_OK) == 0) {
    const std::string dropped =
        run({"/usr/bin/setpriv", "--bounding-set=-sys_nice", "--inh-caps=-sys_nice"}, "dropped");
    CHECK(dropped.find("SCHED_FIFO refused (CAP_SYS_NICE is missing)") != std::string::npos);
    CHECK(dropped.find("AmbientCapabilities") != std::string::npos);
  } else {
    WARN("cannot drop CAP_SYS_NICE here (no CAP_SETPCAP or no setpriv): only the plain run was checked");
  }
}

// The robot path without a card, in a network namespace this test creates: source netlink (the
// connector group is joined; nothing arrives), the requester injecting through
// Mon0PacketSocketInjector on "mon0" — here one end of a veth pair whose other end this test reads
// with an AF_PACKET socket. Every frame on the wire must be the radiotap header + the request MPDU
// without FCS (docs/capture.md, "Request MPDU"), in the order and with the ids the sidecar says were sent.
TEST_CASE("csi-capture service on a robot: netlink source, requests injected on mon0 (veth in a private netns)",
          "[sanitize]") {
  const std::string dir =
      std::string(WSR_BINARY_DIR) + "/test-output/capture-service-mon0-" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  YAML::Node c;
  c["robot"]["name"] = "A";
  c["robot"]["mac"] = "00:16:ea:00:00:0a";
  c["dds"]["domain_id"] = Domain();
  YAML::Node cc = c["csi_capture"];
  cc["source"] = "netlink";
  cc["kernel"] = "wsr";
  cc["ack_len"] = 59;
  cc["summary_file"] = dir + "/summary_A.json";
  cc["netlink"]["group"] = 26;
  YAML::Node q = cc["requester"];
  q["slot_period_us"] = 1000;
  q["start_delay_s"] = 0.2;
  q["packet_id_state_file"] = dir + "/ids.state";
  YAML::Node b, cn;
  b["name"] = "B";
  b["mac"] = "00:16:ea:00:00:0b";
  b["request_length"] = 57;
  cn["name"] = "C";
  cn["mac"] = "00:16:ea:00:00:0c";
  cn["request_length"] = 61;
  q["neighbours"].push_back(b);
  q["neighbours"].push_back(cn);
  cc["logger"]["directory"] = dir;
  cc["mon0"]["interface"] = "mon0";
  std::ofstream(dir + "/A.yaml") << c << "\n";

  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t child = ::fork();
  if (child == 0) {
    // Private network namespace: lo + a veth pair mon0 <-> mon0peer, all gone when we exit.
    if (::unshare(CLONE_NEWNET) != 0) ::_exit(77);
    if (std::system("ip link set lo up && ip link add mon0 type veth peer name mon0peer && "
                    "ip link set mon0 up && ip link set mon0peer up") != 0) {
      ::_exit(78);
    }
    const int fd = ::socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    sockaddr_ll addr{};
    addr.sll_family = AF_PACKET;
    addr.sll_protocol = htons(ETH_P_ALL);
    addr.sll_ifindex = static_cast<int>(::if_nametoindex("mon0peer"));
    if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) ::_exit(79);
    const std::string log = dir + "/log_A.txt";
    const pid_t svc = ::fork();
    if (svc == 0) {
      std::freopen(log.c_str(), "w", stderr);
      std::freopen(log.c_str(), "a", stdout);
      ::execl(WSR_CSI_CAPTURE, WSR_CSI_CAPTURE, "--config", (dir + "/A.yaml").c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::ofstream cap(dir + "/mon0peer.cap", std::ios::binary);
    uint8_t buf[4096];
    // Reads what is on the wire until 'end' (or, with 'until_empty', until nothing is left).
    const auto read_until = [&](std::chrono::steady_clock::time_point end, bool until_empty) {
      while (std::chrono::steady_clock::now() < end) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, until_empty ? 0 : 20) <= 0) {
          if (until_empty) return;
          continue;
        }
        const ssize_t n = ::recv(fd, buf, sizeof(buf), 0);
        if (n <= 0) continue;
        const uint16_t len = static_cast<uint16_t>(n);
        cap.write(reinterpret_cast<const char*>(&len), 2);
        cap.write(reinterpret_cast<const char*>(buf), n);
      }
    };
    read_until(std::chrono::steady_clock::now() + std::chrono::milliseconds(2500), false);
    ::kill(svc, SIGTERM);
    int status = 0;
    ::waitpid(svc, &status, 0);
    // Requests injected between the end of the reading and the service's stop are still queued on
    // the socket (and in the sidecar): read them too, or a loaded machine loses the last ones.
    read_until(std::chrono::steady_clock::now() + std::chrono::seconds(1), true);
    cap.close();
    ::_exit(WIFEXITED(status) ? WEXITSTATUS(status) : 100);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 77 || WEXITSTATUS(status) == 78) {
    WARN("no private network namespace / veth here (needs CAP_SYS_ADMIN): robot-path test not run");
    return;
  }
  const auto logb = ReadAll(dir + "/log_A.txt");
  INFO(std::string(logb.begin(), logb.end()));
  REQUIRE(WEXITSTATUS(status) == 0);

  // The frames on the wire.
  const auto capb = ReadAll(dir + "/mon0peer.cap");
  std::vector<std::vector<uint8_t>> frames;
  for (std::size_t i = 0; i + 2 <= capb.size();) {
    uint16_t len = 0;
    std::memcpy(&len, capb.data() + i, 2);
    frames.emplace_back(capb.begin() + static_cast<long>(i + 2), capb.begin() + static_cast<long>(i + 2 + len));
    i += 2 + len;
  }
  const auto sent = SentRequests(dir, "A");
  std::printf("mon0 (veth): %zu frames captured, %zu requests in the sidecar\n", frames.size(), sent.size());
  REQUIRE(sent.size() > 500);
  // Others may send on a fresh veth (IPv6 router solicitations ...): keep the frames with our radiotap.
  const auto radiotap = wsr::capture::BuildInjectionRadiotap();
  std::vector<std::vector<uint8_t>> ours;
  for (const auto& f : frames) {
    if (f.size() > radiotap.size() && std::equal(radiotap.begin(), radiotap.end(), f.begin())) ours.push_back(f);
  }
  REQUIRE(ours.size() == sent.size());  // every request injected, nothing else with our header
  const auto own = *wsr::csi::ParseMac("00:16:ea:00:00:0a");
  std::size_t bad = 0;
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const std::vector<uint8_t> mpdu(ours[i].begin() + static_cast<long>(radiotap.size()), ours[i].end());
    const uint32_t length = sent[i].neighbour == "B" ? 57 : 61;
    // The request as the receiver would see it, minus the FCS its NIC appends.
    auto expect = wsr::capture::BuildRequestMpdu(own, sent[i].id, length);
    expect.resize(expect.size() - wsr::capture::kFcsBytes);
    if (mpdu != expect) ++bad;
  }
  CHECK(bad == 0);
  CHECK(sent.front().id == 2);
  for (std::size_t i = 1; i < sent.size(); ++i) CHECK(sent[i].id == sent[i - 1].id + 1);
  std::ifstream in(dir + "/summary_A.json");
  const json s = json::parse(in);
  CHECK(s["requests"]["inject_failures"].get<uint64_t>() == 0);
  CHECK(s["source"].get<std::string>().find("netlink connector group 26") != std::string::npos);
}
