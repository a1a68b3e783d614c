// Protocol test without DDS: four wsr-radio-node processes (one requester, three responders) on the
// loopback air, each from the shipped config/robots/loopback-{a,b,c,d}.yaml with only the run's keys
// changed, running the RadioSession that wsr-csi-capture runs. Checks that ids never collide, that
// every neighbour's forward (requester's log, neighbour's MAC) and reverse (neighbour's log,
// requester's MAC) records pair by id, that the .dat logs read back byte-exact, that bearings from
// them match the geometry of the plane-wave channel, and what the air's faults and the length-only
// kernel rule do. It builds without DDS, so the sanitizer stage runs it too.

#include <catch2/catch.hpp>

#include "free_ports.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "loopback_team.hpp"
#include "wsr/channel/pairing.hpp"
#include "wsr/core/clock.hpp"

namespace {

using loopback_team::kNames;
using loopback_team::Result;
using loopback_team::Team;

#ifdef WSR_SLOW_BUILD
// Every process must be up and bound before t0 + the requester's start delay: a request sent to a port
// nobody has bound yet is dropped (counted as 'unreachable'). Sanitizer builds start several times slower.
constexpr double kLeadS = 3.0;
#else
constexpr double kLeadS = 0.4;
#endif

// One block per process, found free once (BasePort() + 4, + 6, + 12 are this block's sub-blocks).
int BasePort() {
  static const int base = wsr::test::FreeUdpPortBlock(16, 37);
  return base;
}

pid_t Spawn(const std::string& config, double duration_s, const std::string& log) {
  std::fflush(stdout);  // else the child's freopen writes this process's buffered output again
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    const std::string duration = std::to_string(duration_s);
    ::execl(WSR_RADIO_NODE, WSR_RADIO_NODE, "--config", config.c_str(), "--duration-s", duration.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Every process without the token (it needs DDS); the air as the run asks.
Team Configure(const std::string& tag, const std::function<void(Team&)>& edit) {
  return loopback_team::WriteConfigs("protocol-" + tag, kLeadS, BasePort(), [&](Team& t) {
    t.config["A"]["csi_capture"]["requester"]["token"]["enabled"] = false;
    if (edit) edit(t);
  });
}

// The air's keys, the same in every process.
void SetAir(Team& t, const std::function<void(YAML::Node)>& set) {
  for (const std::string& n : kNames) set(t.config[n]["csi_capture"]["loopback_radio"]);
}

struct RunOptions {
  double duration_s = 10.0;             // the requester's run from t0; responders stay 0.5 s longer
  double sigterm_responder_at_s = 0.0;  // > 0: SIGTERM robot D then (from t0)
};

Result RunTeam(Team& t, const RunOptions& o) {
  for (const std::string& n : kNames) {
    const double duration_s = o.duration_s + (n == "A" ? 0.0 : 0.5);
    t.pid[n] = Spawn(loopback_team::ConfigPath(t, n), duration_s, t.dir + "/stderr_" + n + ".txt");
  }
  if (o.sigterm_responder_at_s > 0) {
    std::this_thread::sleep_until(std::chrono::system_clock::time_point(std::chrono::nanoseconds(t.t0_ns)) +
                                  std::chrono::milliseconds(static_cast<int>(o.sigterm_responder_at_s * 1000)));
    ::kill(t.pid["D"], SIGTERM);
  }
  for (const std::string& n : kNames) {
    int status = 0;
    ::waitpid(t.pid[n], &status, 0);
    const auto err = loopback_team::ReadAll(t.dir + "/stderr_" + n + ".txt");
    INFO("robot " << n << " stderr: " << std::string(err.begin(), err.end()));
    REQUIRE(WIFEXITED(status));
    REQUIRE(WEXITSTATUS(status) == 0);
  }
  Result r = loopback_team::Load(t);
  for (const std::string& n : kNames) {
    const auto& air = r.summary.at(n)["air"];
    std::printf(
        "  robot %s: %zu records, %llu frames received, %llu dropped by a full socket buffer, "
        "%llu sent to an unbound port\n",
        n.c_str(), r.dat.at(n).records.size(), static_cast<unsigned long long>(air["frames_delivered"].get<uint64_t>()),
        static_cast<unsigned long long>(air["socket_drops"].get<uint64_t>()),
        static_cast<unsigned long long>(air["unreachable"].get<uint64_t>()));
  }
  return r;
}

// The requester stops 1 s before its end: that last second only collects late replies (a process
// starved of CPU on a loaded machine can fall a few hundred ms behind). Requests start at t0 + 0.3 s.
void StopRequestsBeforeEnd(Team& t, double duration_s) {
  t.config["A"]["csi_capture"]["requester"]["stop_after_s"] = duration_s - 1.0 - 0.3;
}

}  // namespace

TEST_CASE("protocol: 4 robots, WSR kernel, 10 s, no loss") {
  // The shipped air: the plane-wave channel, whose bearing ground truth is exact (the simulator's
  // spherical, reflecting channel is used by the other runs; its accuracy is the simulator's own test).
  Team team = Configure("wsr", [](Team& t) { StopRequestsBeforeEnd(t, 10.0); });
  const Result r = RunTeam(team, {10.0, 0.0});
  const auto sent = loopback_team::SentRequests(r.dir, "A");
  std::printf("WSR kernel, 10 s: %zu requests sent (ids %u..%u), %llu slots skipped\n", sent.size(),
              sent.empty() ? 0u : sent.front().id, sent.empty() ? 0u : sent.back().id,
              static_cast<unsigned long long>(r.summary.at("A")["requests"]["skipped_slots"].get<uint64_t>()));
  REQUIRE(sent.size() > 1000);
  CHECK(sent.front().id == 2);
  loopback_team::CheckAllUp(r);
  loopback_team::CheckIds(r, "A", sent, {"B", "C", "D"});
  for (const std::string& n : kNames) loopback_team::CheckDatByteExact(r, n);
  const auto& per = r.summary.at("A")["requests"]["per_neighbour"];
  for (const char* n : {"B", "C", "D"}) {
    INFO("link A-" << n);
    CHECK(loopback_team::PairRate(r, "A", n, per[n].get<std::size_t>()) >= 0.95);
  }
  loopback_team::CheckBearings(r, 3.0);
}

TEST_CASE("protocol: stock kernel, user-space responders, 0xC1 pairing") {
  Team team = Configure("stock", [](Team& t) {
    StopRequestsBeforeEnd(t, 6.0);
    SetAir(t, [](YAML::Node air) { air["channel_model"] = "sim"; });
    for (const std::string& n : kNames) t.config[n]["csi_capture"]["kernel"] = "stock";
    for (const char* n : {"B", "C", "D"}) t.config[n]["csi_capture"]["responder"]["enabled"] = true;
  });
  const Result r = RunTeam(team, {6.0, 0.0});
  const auto sent = loopback_team::SentRequests(r.dir, "A");
  REQUIRE(sent.size() > 500);
  loopback_team::CheckAllUp(r);
  loopback_team::CheckIds(r, "A", sent, {"B", "C", "D"});
  for (const std::string& n : kNames) loopback_team::CheckDatByteExact(r, n);
  // The stock 0xBB records were extended with MAC and id from their 0xC1: WSR records on disk.
  for (const auto& rec : r.dat.at("B").records) CHECK(rec.format == wsr::csi::RecordFormat::kWsr);
  const auto& per = r.summary.at("A")["requests"]["per_neighbour"];
  for (const char* n : {"B", "C", "D"}) {
    INFO("link A-" << n);
    CHECK(loopback_team::PairRate(r, "A", n, per[n].get<std::size_t>()) >= 0.95);
    const auto& resp = r.summary.at(n)["responder"];
    std::printf(
        "  user-space responder %s: %llu replies, latency mean %.1f us, p50 %.0f us, p99 %.0f us, max %.0f us\n", n,
        static_cast<unsigned long long>(resp["replies"].get<uint64_t>()), resp["latency"]["mean_us"].get<double>(),
        resp["latency"]["p50_us"].get<double>(), resp["latency"]["p99_us"].get<double>(),
        resp["latency"]["max_us"].get<double>());
    // Every request addressed to it was answered exactly once (0 % loss on the air).
    CHECK(resp["replies"].get<uint64_t>() == per[n].get<uint64_t>());
  }
  std::printf("  bearings over the simulator's channel (room reflections, spherical waves), for information:\n");
  loopback_team::CheckBearings(r, 0.0);
}

TEST_CASE("protocol: loss, duplication, jitter, foreign frames, SIGTERM of a responder") {
  Team team = Configure("faults", [](Team& t) {
    StopRequestsBeforeEnd(t, 6.0);
    SetAir(t, [](YAML::Node air) {
      air["channel_model"] = "sim";
      air["loss_probability"] = 0.1;
      air["duplicate_probability"] = 0.05;
      air["latency_us"] = 50;  // ± 50 µs: the jitter may not exceed the latency
      air["jitter_us"] = 50;
      air["foreign_rate_hz"] = 40;
      air["strict_kernel"] = true;
    });
  });
  const Result r = RunTeam(team, {6.0, 3.0});
  const auto sent = loopback_team::SentRequests(r.dir, "A");
  REQUIRE(sent.size() > 500);
  loopback_team::CheckIds(r, "A", sent, {"B", "C", "D"});
  for (const std::string& n : kNames) loopback_team::CheckDatByteExact(r, n);  // including D, killed mid-run
  CHECK(r.summary.at("D")["stopped_by_signal"].get<bool>());
  const auto& per = r.summary.at("A")["requests"]["per_neighbour"];
  // Both directions must survive a 10 % loss each: expected rate 0.9² = 0.81.
  CHECK(loopback_team::PairRate(r, "A", "B", per["B"].get<std::size_t>()) > 0.74);
  CHECK(loopback_team::PairRate(r, "A", "C", per["C"].get<std::size_t>()) > 0.74);
  // D answered until its kill at half time.
  const auto d_pairs =
      wsr::channel::PairByPacketId(wsr::channel::FilterByMac(r.dat.at("A").records, loopback_team::Mac(r, "D")),
                                   wsr::channel::FilterByMac(r.dat.at("D").records, loopback_team::Mac(r, "A")));
  CHECK(d_pairs.pairs.size() > 100);
  // After the kill A's requests to D hit a closed port: counted, not silently lost.
  CHECK(r.summary.at("A")["air"]["unreachable"].get<uint64_t>() > 0);
  for (const std::string& n : kNames) {
    const auto& air = r.summary.at(n)["air"];
    CHECK(air["kernel_replies_to_foreign"].get<uint64_t>() == 0);  // the strict rule ignores them
    CHECK(air["frames_lost"].get<uint64_t>() > 0);
    CHECK(air["frames_duplicated"].get<uint64_t>() > 0);
  }
  // Foreign frames with a good FCS are logged (the driver labels them) but never pair.
  const auto foreign = wsr::channel::FilterByMac(r.dat.at("B").records, *wsr::csi::ParseMac("02:46:4f:52:45:49"));
  CHECK(!foreign.empty());
  // Bad-FCS frames produce a CSI labelled with the previous frame, dropped as a (MAC, id) repeat.
  CHECK(r.summary.at("B")["pairer"]["csi_repeat"].get<uint64_t>() > 0);
}

TEST_CASE("protocol: the length-only kernel rule answers foreign frames of its length") {
  Team team = Configure("faithful", [](Team& t) {
    StopRequestsBeforeEnd(t, 2.0);
    SetAir(t, [](YAML::Node air) {
      air["channel_model"] = "sim";
      air["foreign_rate_hz"] = 50;
    });
  });
  const Result r = RunTeam(team, {2.0, 0.0});
  uint64_t foreign_replies = 0;
  for (const char* n : {"B", "C", "D"}) {
    foreign_replies += r.summary.at(n)["air"]["kernel_replies_to_foreign"].get<uint64_t>();
  }
  CHECK(foreign_replies > 0);  // the real driver's length-only rule, reproduced (docs/capture.md)
}

TEST_CASE("protocol: packet ids continue across a requester restart") {
  // A alone, twice, with the same id state (BasePort() + 4: not the other runs' ports).
  Team team = loopback_team::WriteConfigs("protocol-restart", 0.0, BasePort() + 4, [](Team& t) {
    YAML::Node q = t.config["A"]["csi_capture"]["requester"];
    q["token"]["enabled"] = false;
    q["start_delay_s"] = 0.05;
    q["packet_id_state_file"] = t.dir + "/ids.state";
    t.config["A"]["csi_capture"]["loopback_radio"]["t0_unix_ms"] = 0;  // now, in each run
  });
  std::vector<uint32_t> first, last;
  for (int run = 0; run < 2; ++run) {
    if (run == 1) {
      // A different logger setup, the same id state.
      team.config["A"]["csi_capture"]["logger"]["rotate_bytes"] = 1000;
      std::ofstream(loopback_team::ConfigPath(team, "A")) << team.config["A"] << "\n";
    }
    const pid_t pid =
        Spawn(loopback_team::ConfigPath(team, "A"), 1.0, team.dir + "/stderr_" + std::to_string(run) + ".txt");
    int status = 0;
    ::waitpid(pid, &status, 0);
    REQUIRE(WIFEXITED(status));
    REQUIRE(WEXITSTATUS(status) == 0);
    std::ifstream in(team.dir + "/summary_A.json");
    const auto s = nlohmann::json::parse(in);
    first.push_back(s["requests"]["first_id"]);
    last.push_back(s["requests"]["last_id"]);
  }
  CHECK(first[0] == 2);
  CHECK(first[1] > last[0]);
}

TEST_CASE("protocol: a restarted robot appends to its .dat, a SIGKILL in between, the first run's records kept") {
  // A and B, three runs over the same logs: clean, SIGKILL once B's log has grown, clean.
  Team team = loopback_team::WriteConfigs("protocol-append", 0.0, BasePort() + 12, [](Team& t) {
    t.config["A"]["csi_capture"]["requester"]["token"]["enabled"] = false;
    t.config["A"]["csi_capture"]["requester"]["start_delay_s"] = 0.05;
    for (const char* n : {"A", "B"}) t.config[n]["csi_capture"]["loopback_radio"]["t0_unix_ms"] = 0;
  });
  const auto dat = [&](const std::string& n) { return loopback_team::ReadAll(team.dir + "/csi_" + n + ".dat"); };
  const auto sidecar_lines = [&](const std::string& n) {
    const auto text = loopback_team::ReadAll(team.dir + "/csi_" + n + ".jsonl");
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  };
  std::map<std::string, std::vector<uint8_t>> first;
  std::size_t first_lines_b = 0;
  for (int run = 0; run < 3; ++run) {
    const std::string tag = std::to_string(run);
    std::map<std::string, pid_t> pid;
    for (const char* n : {"A", "B"}) {
      pid[n] =
          Spawn(loopback_team::ConfigPath(team, n), run == 1 ? 30.0 : 1.5, team.dir + "/stderr_" + n + tag + ".txt");
    }
    if (run == 1) {
      // Kill both while B is logging: poll for 200 more lines in B's sidecar (30 s deadline).
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
      while (sidecar_lines("B") < first_lines_b + 200 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      for (const char* n : {"A", "B"}) ::kill(pid[n], SIGKILL);
    }
    for (const char* n : {"A", "B"}) {
      int status = 0;
      ::waitpid(pid[n], &status, 0);
      const auto err = loopback_team::ReadAll(team.dir + "/stderr_" + n + tag + ".txt");
      INFO("run " << run << ", robot " << n << " stderr: " << std::string(err.begin(), err.end()));
      if (run == 1) {
        REQUIRE(WIFSIGNALED(status));
      } else {
        REQUIRE(WIFEXITED(status));
        REQUIRE(WEXITSTATUS(status) == 0);
      }
      if (run == 0) first[n] = dat(n);
    }
    if (run == 0) first_lines_b = sidecar_lines("B");
  }
  for (const char* n : {"A", "B"}) {
    INFO("log of " << n);
    const std::vector<uint8_t> bytes = dat(n);
    REQUIRE(first[n].size() > 0);
    REQUIRE(bytes.size() > first[n].size());
    CHECK(std::equal(first[n].begin(), first[n].end(), bytes.begin()));  // run 0's records, untouched
    const auto parsed = wsr::csi::ParseDat(bytes.data(), bytes.size());
    CHECK(parsed.issues.empty());
    // Every record line of the sidecar names a record of the .dat, in order (offsets continue). The
    // kill may fall between a record's write and its sidecar line: at most that one has no line.
    std::set<std::size_t> offsets;
    for (const auto& span : parsed.spans) offsets.insert(span.offset);
    std::ifstream in(team.dir + "/csi_" + std::string(n) + ".jsonl");
    std::string line;
    std::size_t k = 0;
    std::size_t last = 0;
    while (std::getline(in, line)) {
      const auto j = nlohmann::json::parse(line);
      if (j.value("event", "") != "record") continue;
      const std::size_t offset = j.at("offset").get<std::size_t>();
      CHECK(offsets.count(offset) == 1);
      CHECK((k == 0 || offset > last));
      last = offset;
      ++k;
    }
    CHECK(k + 1 >= parsed.spans.size());
    CHECK(k <= parsed.spans.size());
  }
}

TEST_CASE("protocol: wsr-radio-node refuses the token and sources that are no radio, exit code 2") {
  Team team = loopback_team::WriteConfigs("protocol-refused", 0.0, BasePort() + 6, {});
  struct Bad {
    const char* robot;
    std::function<void(YAML::Node&)> edit;
    const char* expect;
  };
  const std::vector<Bad> cases = {
      {"A", [](YAML::Node&) {}, "csi_capture.requester.token.enabled: the requester token needs DDS"},
      {"B",
       [](YAML::Node& c) {
         c["csi_capture"]["source"] = "dat_replay";
         c["csi_capture"]["dat_replay"]["file"] = "none.dat";
       },
       "csi_capture.source: wsr-radio-node runs the radio"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    YAML::Node c = YAML::Clone(team.config[cases[i].robot]);
    cases[i].edit(c);
    const std::string path = team.dir + "/bad" + std::to_string(i) + ".yaml";
    std::ofstream(path) << c << "\n";
    const std::string log = team.dir + "/bad" + std::to_string(i) + ".txt";
    const pid_t pid = Spawn(path, 1.0, log);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const auto text = loopback_team::ReadAll(log);
    const std::string out(text.begin(), text.end());
    INFO("case " << i << ": " << out);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 2);
    CHECK(out.find(path) != std::string::npos);
    CHECK(out.find(cases[i].expect) != std::string::npos);
  }
}
