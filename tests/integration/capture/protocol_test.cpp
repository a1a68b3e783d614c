// Protocol test: four wsr-radio-node processes (one requester, three responders) on the loopback
// radio. Checks that ids never collide, that every neighbour's forward (requester's log, filtered by
// the neighbour's MAC) and reverse (neighbour's log, filtered by the requester's MAC) records pair
// by id, that the .dat logs read back byte-exact, and that bearings computed from them match the
// simulated geometry (the loopback channel is a plane wave from each neighbour's position).

#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "radio/air_channel.hpp"
#include "wsr/channel/pairing.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

namespace {

struct Robot {
  std::string name, mac;
  int len;
  double x, y;
  std::string motion;  // extra key=value pairs
};

const std::vector<Robot> kTeam = {
    {"A", "00:16:ea:00:00:0a", 59, 0.0, 0.0, "wait=0.5,radius=0.5,sweep=180,speed=0.2"},
    {"B", "00:16:ea:00:00:0b", 57, 4.0, 1.0, ""},
    {"C", "00:16:ea:00:00:0c", 61, -1.0, 3.5, ""},
    {"D", "00:16:ea:00:00:0d", 63, -3.0, -2.5, ""},
};

int BasePort() { return 20000 + static_cast<int>((::getpid() * 37) % 20000) / 8 * 8; }

std::string MakeDir(const std::string& tag) {
  const std::string dir =
      std::string(WSR_BINARY_DIR) + "/test-output/capture-protocol-" + tag + "-" + std::to_string(::getpid());
  std::system(("rm -rf '" + dir + "' && mkdir -p '" + dir + "'").c_str());
  return dir;
}

std::vector<std::string> RobotArgs(int base_port) {
  std::vector<std::string> a;
  for (std::size_t i = 0; i < kTeam.size(); ++i) {
    const Robot& r = kTeam[i];
    std::string spec = "name=" + r.name + ",mac=" + r.mac + ",len=" + std::to_string(r.len) +
                       ",port=" + std::to_string(base_port + static_cast<int>(i)) + ",x=" + std::to_string(r.x) +
                       ",y=" + std::to_string(r.y) + ",z=0.3,nic_offset_us=" + std::to_string(1000000 * i);
    if (!r.motion.empty()) spec += "," + r.motion;
    a.push_back("--robot");
    a.push_back(spec);
  }
  return a;
}

pid_t Spawn(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    std::vector<char*> argv;
    for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int64_t RealNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct RunOptions {
  std::string tag;
  double duration_s = 10.0;
  std::vector<std::string> air_args;  // given to every process
  std::vector<std::string> requester_args;
  double sigterm_responder_at_s = 0.0;  // > 0: SIGTERM robot D then
};

struct RunResult {
  std::string dir;
  std::map<std::string, nlohmann::json> summary;
  std::map<std::string, std::vector<uint8_t>> dat_bytes;
  std::map<std::string, wsr::DatReadResult> dat;
  int64_t t0_ns = 0;
};

std::vector<uint8_t> ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

RunResult RunTeam(const RunOptions& o) {
  RunResult r;
  r.dir = MakeDir(o.tag);
  const int port = BasePort();
  // Every process must be up and bound before t0 + the requester's start delay: a request sent to a
  // port nobody has bound yet is dropped by the kernel without any counter (that was the ~1 % "loss"
  // of the stock run in the sanitizer build, whose processes start several times slower).
#ifdef WSR_SLOW_BUILD
  r.t0_ns = RealNowNs() + 3'000'000'000;
#else
  r.t0_ns = RealNowNs() + 400'000'000;
#endif
  std::vector<pid_t> pids;
  for (const Robot& robot : kTeam) {
    const bool requester = robot.name == "A";
    std::vector<std::string> args = {WSR_RADIO_NODE,
                                     "--self",
                                     robot.name,
                                     "--role",
                                     requester ? "requester" : "responder",
                                     "--out",
                                     r.dir,
                                     "--t0-ns",
                                     std::to_string(r.t0_ns),
                                     "--duration-s",
                                     std::to_string(o.duration_s + (requester ? 0.0 : 0.5))};
    // The last second only collects late replies: a process starved of CPU on a loaded machine
    // (the test shares two cores) can fall a few hundred ms behind.
    if (requester) args.insert(args.end(), {"--drain-s", "1.0"});
    const auto ra = RobotArgs(port);
    args.insert(args.end(), ra.begin(), ra.end());
    args.insert(args.end(), o.air_args.begin(), o.air_args.end());
    if (requester) args.insert(args.end(), o.requester_args.begin(), o.requester_args.end());
    pids.push_back(Spawn(args, r.dir + "/stderr_" + robot.name + ".txt"));
  }
  if (o.sigterm_responder_at_s > 0) {
    // Relative to t0 (the lead before t0 depends on the build).
    std::this_thread::sleep_until(std::chrono::system_clock::time_point(std::chrono::nanoseconds(r.t0_ns)) +
                                  std::chrono::milliseconds(static_cast<int>(o.sigterm_responder_at_s * 1000)));
    ::kill(pids[3], SIGTERM);
  }
  for (std::size_t i = 0; i < pids.size(); ++i) {
    int status = 0;
    ::waitpid(pids[i], &status, 0);
    INFO("robot " << kTeam[i].name << " stderr: " << ReadAll(r.dir + "/stderr_" + kTeam[i].name + ".txt").size()
                  << " bytes");
    REQUIRE(WIFEXITED(status));
    REQUIRE(WEXITSTATUS(status) == 0);
  }
  for (const Robot& robot : kTeam) {
    std::ifstream in(r.dir + "/summary_" + robot.name + ".json");
    REQUIRE(in);
    r.summary[robot.name] = nlohmann::json::parse(in);
    r.dat_bytes[robot.name] = ReadAll(r.dir + "/csi_" + robot.name + ".dat");
    r.dat[robot.name] = wsr::ParseDat(r.dat_bytes[robot.name].data(), r.dat_bytes[robot.name].size());
    const auto& air = r.summary[robot.name]["air"];
    std::printf(
        "  robot %s: %zu records, %llu frames received, %llu dropped by a full socket buffer, "
        "%llu sent to an unbound port\n",
        robot.name.c_str(), r.dat[robot.name].records.size(),
        static_cast<unsigned long long>(air["frames_delivered"].get<uint64_t>()),
        static_cast<unsigned long long>(air.value("socket_drops", uint64_t{0})),
        static_cast<unsigned long long>(air.value("unreachable", uint64_t{0})));
  }
  return r;
}

// Nothing was sent to a robot whose process had not bound its port yet (or had exited): such
// datagrams vanish without any other counter (the kernel answers ICMP port unreachable).
void CheckAllUp(const RunResult& r) {
  for (const Robot& robot : kTeam) {
    INFO("robot " << robot.name << " sent to a port nobody had bound: a process was not up before t0");
    CHECK(r.summary.at(robot.name)["air"]["unreachable"].get<uint64_t>() == 0);
  }
}

wsr::MacAddress Mac(const std::string& name) {
  for (const Robot& r : kTeam) {
    if (r.name == name) return *wsr::ParseMac(r.mac);
  }
  FAIL("no robot " << name);
  return {};
}

// id → neighbour name of every request the requester sent (from its sidecar).
std::map<uint32_t, std::string> SentIds(const RunResult& r) {
  std::map<uint32_t, std::string> ids;
  std::ifstream in(r.dir + "/csi_A.jsonl");
  std::string line;
  uint32_t last = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j["event"] != "request_sent") continue;
    const uint32_t id = j["id"];
    CHECK(id > last);  // strictly increasing: no id is ever reused
    last = id;
    CHECK(ids.emplace(id, j["neighbour"].get<std::string>()).second);
  }
  return ids;
}

void CheckByteExact(const RunResult& r) {
  for (const Robot& robot : kTeam) {
    const auto& bytes = r.dat_bytes.at(robot.name);
    const auto& parsed = r.dat.at(robot.name);
    INFO("log of " << robot.name);
    CHECK(parsed.issues.empty());  // flushed per record: no torn tail even after SIGTERM
    CHECK(parsed.records.size() == r.summary.at(robot.name)["records_logged"].get<std::size_t>());
    std::vector<uint8_t> again;
    for (const auto& rec : parsed.records) {
      const auto framed = wsr::EncodeDatRecord(rec);
      again.insert(again.end(), framed.begin(), framed.end());
    }
    CHECK(again == bytes);
  }
}

// Ids in forward records must have been sent to that neighbour, and no id may appear for two MACs.
void CheckNoIdCollisions(const RunResult& r, const std::map<uint32_t, std::string>& sent) {
  std::map<uint32_t, std::string> owner;
  for (const Robot& robot : kTeam) {
    if (robot.name == "A") continue;
    for (const auto& rec : wsr::FilterByMac(r.dat.at("A").records, Mac(robot.name))) {
      auto it = sent.find(rec.packet_id);
      REQUIRE(it != sent.end());
      CHECK(it->second == robot.name);
      auto [o, fresh] = owner.emplace(rec.packet_id, robot.name);
      if (!fresh) CHECK(o->second == robot.name);
    }
    // The responder's log carries the requester's ids only (every request, addressed or overheard).
    for (const auto& rec : wsr::FilterByMac(r.dat.at(robot.name).records, Mac("A"))) {
      CHECK(sent.count(rec.packet_id) == 1);
    }
  }
}

struct LinkFigures {
  std::size_t sent = 0, pairs = 0;
  double rate = 0.0;
};

std::map<std::string, LinkFigures> PairLinks(const RunResult& r) {
  std::map<std::string, LinkFigures> out;
  const auto& req = r.summary.at("A")["requests"]["per_neighbour"];
  for (const Robot& robot : kTeam) {
    if (robot.name == "A") continue;
    const auto forward = wsr::FilterByMac(r.dat.at("A").records, Mac(robot.name));
    const auto reverse = wsr::FilterByMac(r.dat.at(robot.name).records, Mac("A"));
    const auto p = wsr::PairByPacketId(forward, reverse);
    LinkFigures f;
    f.sent = req[robot.name].get<std::size_t>();
    f.pairs = p.pairs.size();
    f.rate = f.sent ? static_cast<double>(f.pairs) / static_cast<double>(f.sent) : 0.0;
    std::printf(
        "  link A-%s: sent %zu, forward %zu, reverse %zu (incl. overheard), pairs %zu, rate %.2f %%, restarts %zu\n",
        robot.name.c_str(), f.sent, forward.size(), reverse.size(), f.pairs, 100.0 * f.rate, p.stats.restarts);
    out[robot.name] = f;
  }
  return out;
}

// tolerance_deg <= 0: print only (figures for the physical channel, whose near-field and reflections
// move the estimate by a few degrees from the start-to-start bearing).
void CheckBearings(const RunResult& r, double tolerance_deg) {
  // The requester's antenna path on its host clock (the records' tv_sec/tv_usec clock).
  wsr::capture::RobotMotion motion;
  motion.wait_s = 0.5;
  motion.radius_m = 0.5;
  motion.sweep_deg = 180;
  motion.speed_mps = 0.2;
  std::vector<wsr::PoseSample> trajectory;
  for (double t = 0.0; t <= 12.0; t += 0.01) {
    wsr::PoseSample p;
    p.t_s = 1e-9 * static_cast<double>(r.t0_ns) + t;
    p.position_m = motion.PositionAt(t) + Eigen::Vector3d(0, 0, 0.3);
    trajectory.push_back(p);
  }
  wsr::BearingConfig cfg;
  cfg.max_packets = 800;
  for (const Robot& robot : kTeam) {
    if (robot.name == "A") continue;
    const auto forward = wsr::FilterByMac(r.dat.at("A").records, Mac(robot.name));
    const auto reverse = wsr::FilterByMac(r.dat.at(robot.name).records, Mac("A"));
    const auto aperture = wsr::BuildLinkAperture(forward, reverse, trajectory, cfg);
    INFO("link A-" << robot.name << ": " << wsr::ToString(aperture.status) << " " << aperture.detail);
    REQUIRE(aperture.status == wsr::BearingStatus::kOk);
    const auto est = wsr::EstimateBearing(aperture, cfg);
    // Ground truth: the direction of the neighbour's plane wave, from A's start to its position.
    const auto truth = wsr::BearingBetween(Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(robot.x, robot.y, 0.3));
    const double err = std::abs(wsr::WrapDeg180(est.azimuth_deg - truth.azimuth_deg));
    std::printf("  bearing A->%s: estimated %.2f deg, true %.2f deg, |error| %.2f deg (%zu packets)\n",
                robot.name.c_str(), est.azimuth_deg, truth.azimuth_deg, err, aperture.packets_used);
    for (const auto& pk : est.top_peaks) {
      std::printf("    peak azimuth %.1f polar %.1f magnitude %.3f\n", pk.azimuth_deg, pk.polar_deg, pk.magnitude);
    }
    if (tolerance_deg > 0) CHECK(err < tolerance_deg);
  }
}

}  // namespace

TEST_CASE("protocol: 4 robots, WSR kernel, 10 s, no loss") {
  RunOptions o;
  o.tag = "wsr";
  o.duration_s = 10.0;
  // The plane-wave channel: each neighbour's wave arrives from a fixed direction, so the bearing
  // ground truth is exact (the simulator's spherical, reflecting channel is used by the other runs;
  // its accuracy against geometry is the simulator's own test).
  o.air_args = {"--channel-model", "plane"};
  const RunResult r = RunTeam(o);
  const auto sent = SentIds(r);
  std::printf("WSR kernel, 10 s: %zu requests sent (ids %u..%u), %llu slots skipped\n", sent.size(),
              sent.empty() ? 0u : sent.begin()->first, sent.empty() ? 0u : sent.rbegin()->first,
              static_cast<unsigned long long>(r.summary.at("A")["requests"]["skipped_slots"].get<uint64_t>()));
  REQUIRE(sent.size() > 1000);
  CHECK(sent.begin()->first == 2);
  CheckAllUp(r);
  CheckNoIdCollisions(r, sent);
  CheckByteExact(r);
  for (const auto& [name, f] : PairLinks(r)) {
    INFO("link A-" << name);
    CHECK(f.rate >= 0.95);
  }
  CheckBearings(r, 3.0);
}

TEST_CASE("protocol: stock kernel, user-space responders, 0xC1 pairing") {
  RunOptions o;
  o.tag = "stock";
  o.duration_s = 6.0;
  o.air_args = {"--kernel", "stock"};
  const RunResult r = RunTeam(o);
  const auto sent = SentIds(r);
  REQUIRE(sent.size() > 500);
  CheckAllUp(r);
  CheckNoIdCollisions(r, sent);
  CheckByteExact(r);
  for (const auto& rec : r.dat.at("B").records) CHECK(rec.format == wsr::RecordFormat::kWsr);
  for (const auto& [name, f] : PairLinks(r)) {
    INFO("link A-" << name);
    CHECK(f.rate >= 0.95);
  }
  for (const char* n : {"B", "C", "D"}) {
    const auto& resp = r.summary.at(n)["responder"];
    std::printf(
        "  user-space responder %s: %llu replies, latency mean %.1f us, p50 %.0f us, p99 %.0f us, max %.0f us\n", n,
        static_cast<unsigned long long>(resp["replies"].get<uint64_t>()), resp["latency"]["mean_us"].get<double>(),
        resp["latency"]["p50_us"].get<double>(), resp["latency"]["p99_us"].get<double>(),
        resp["latency"]["max_us"].get<double>());
    CHECK(resp["replies"].get<uint64_t>() == r.summary.at("A")["requests"]["per_neighbour"][n].get<uint64_t>());
  }
  std::printf("  bearings over the simulator's channel (room reflections, spherical waves), for information:\n");
  CheckBearings(r, 0.0);
}

TEST_CASE("protocol: loss, duplication, jitter, foreign frames, SIGTERM of a responder") {
  RunOptions o;
  o.tag = "faults";
  o.duration_s = 6.0;
  o.air_args = {"--loss", "0.1", "--dup", "0.05", "--jitter-us", "50", "--foreign-hz", "40", "--strict-kernel"};
  o.sigterm_responder_at_s = 3.0;
  const RunResult r = RunTeam(o);
  const auto sent = SentIds(r);
  REQUIRE(sent.size() > 500);
  CheckNoIdCollisions(r, sent);
  CheckByteExact(r);  // including D, killed mid-run
  CHECK(r.summary.at("D")["stopped_by_signal"].get<bool>());
  const auto links = PairLinks(r);
  // Both directions must survive a 10 % loss each: expected rate 0.9² = 0.81.
  CHECK(links.at("B").rate > 0.74);
  CHECK(links.at("C").rate > 0.74);
  CHECK(links.at("D").pairs > 100);  // up to the kill
  // After the kill A's requests to D hit a closed port: counted, not silently lost.
  CHECK(r.summary.at("A")["air"]["unreachable"].get<uint64_t>() > 0);
  for (const Robot& robot : kTeam) {
    const auto& air = r.summary.at(robot.name)["air"];
    CHECK(air["kernel_replies_to_foreign"].get<uint64_t>() == 0);  // the strict rule ignores them
    CHECK(air["frames_lost"].get<uint64_t>() > 0);
    CHECK(air["frames_duplicated"].get<uint64_t>() > 0);
  }
  // Foreign frames with a good FCS are logged (the driver labels them) but never pair.
  const auto foreign = wsr::FilterByMac(r.dat.at("B").records, *wsr::ParseMac("02:46:4f:52:45:49"));
  CHECK(!foreign.empty());
  // Bad-FCS frames produce a CSI labelled with the previous frame, dropped as a (MAC, id) repeat.
  CHECK(r.summary.at("B")["pairer"]["csi_repeat"].get<uint64_t>() > 0);
}

TEST_CASE("protocol: the length-only kernel rule answers foreign frames of its length") {
  RunOptions o;
  o.tag = "faithful";
  o.duration_s = 2.0;
  o.air_args = {"--foreign-hz", "50"};
  const RunResult r = RunTeam(o);
  uint64_t foreign_replies = 0;
  for (const char* n : {"B", "C", "D"})
    foreign_replies += r.summary.at(n)["air"]["kernel_replies_to_foreign"].get<uint64_t>();
  CHECK(foreign_replies > 0);  // the real driver's length-only rule, reproduced (docs/capture.md)
}

TEST_CASE("protocol: packet ids continue across a requester restart") {
  const std::string dir = MakeDir("restart");
  const int port = BasePort() + 4;
  std::vector<uint32_t> first, last;
  for (int run = 0; run < 2; ++run) {
    std::vector<std::string> args = {
        WSR_RADIO_NODE, "--self",          "A",    "--role",     "requester",       "--out", dir, "--duration-s",
        "1.0",          "--start-delay-s", "0.05", "--id-state", dir + "/ids.state"};
    const auto ra = RobotArgs(port);
    args.insert(args.end(), ra.begin(), ra.end());
    if (run == 1) args.push_back("--rotate-bytes=1000");  // a different logger setup, same id state
    const pid_t pid = Spawn(args, dir + "/stderr_" + std::to_string(run) + ".txt");
    int status = 0;
    ::waitpid(pid, &status, 0);
    REQUIRE(WIFEXITED(status));
    REQUIRE(WEXITSTATUS(status) == 0);
    std::ifstream in(dir + "/summary_A.json");
    const auto s = nlohmann::json::parse(in);
    first.push_back(s["requests"]["first_id"]);
    last.push_back(s["requests"]["last_id"]);
  }
  CHECK(first[0] == 2);
  CHECK(first[1] > last[0]);
}
