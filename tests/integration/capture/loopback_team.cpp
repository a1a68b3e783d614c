#include "loopback_team.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "sources/air_channel.hpp"
#include "wsr/channel/pairing.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

namespace loopback_team {

using json = nlohmann::json;

namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

Eigen::Vector3d Start(const Result& r, const std::string& n) {
  for (const auto& robot : r.config.at("A")["csi_capture"]["loopback_radio"]["robots"]) {
    if (robot["name"].as<std::string>() == n) {
      const auto v = robot["start_m"];
      return {v[0].as<double>(), v[1].as<double>(), v[2].as<double>()};
    }
  }
  FAIL("no robot " << n);
  return {};
}

}  // namespace

Team WriteConfigs(const std::string& tag, double lead_s, int base_port, const std::function<void(Team&)>& edit) {
  Team t;
  t.dir = std::string(WSR_BINARY_DIR) + "/test-output/capture-" + tag + "-" + std::to_string(::getpid());
  std::filesystem::remove_all(t.dir);
  std::filesystem::create_directories(t.dir);
  t.t0_ns = wsr::WallClockNs() + static_cast<int64_t>(lead_s * 1e9);
  for (const std::string& n : kNames) {
    YAML::Node c = YAML::LoadFile(std::string(WSR_SOURCE_DIR) + "/config/robots/loopback-" + Lower(n) + ".yaml");
    YAML::Node cc = c["csi_capture"];
    cc["summary_file"] = t.dir + "/summary_" + n + ".json";
    cc["loopback_radio"]["t0_unix_ms"] = static_cast<double>(t.t0_ns / 1'000'000);
    YAML::Node robots = cc["loopback_radio"]["robots"];
    for (std::size_t i = 0; i < robots.size(); ++i) robots[i]["port"] = base_port + static_cast<int>(i);
    cc["logger"]["directory"] = t.dir;
    if (cc["requester"]) cc["requester"]["packet_id_state_file"] = t.dir + "/packet_id_" + n + ".state";
    t.config[n] = c;
  }
  if (edit) edit(t);
  for (const std::string& n : kNames) std::ofstream(ConfigPath(t, n)) << t.config[n] << "\n";
  return t;
}

std::string ConfigPath(const Team& team, const std::string& name) { return team.dir + "/" + name + ".yaml"; }

std::vector<uint8_t> ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

Result Load(const Team& t, const std::set<std::string>& killed) {
  Result r;
  r.dir = t.dir;
  r.t0_ns = t.t0_ns;
  r.config = t.config;
  for (const std::string& n : kNames) {
    if (!killed.count(n)) {
      std::ifstream in(t.dir + "/summary_" + n + ".json");
      INFO("summary of " << n);
      REQUIRE(in);
      r.summary[n] = json::parse(in);
    }
    r.dat_bytes[n] = ReadAll(t.dir + "/csi_" + n + ".dat");
    r.dat[n] = wsr::csi::ParseDat(r.dat_bytes[n].data(), r.dat_bytes[n].size());
  }
  return r;
}

wsr::csi::MacAddress Mac(const Result& r, const std::string& name) {
  return *wsr::csi::ParseMac(r.config.at(name)["robot"]["mac"].as<std::string>());
}

std::vector<Sent> SentRequests(const std::string& dir, const std::string& requester) {
  std::vector<Sent> out;
  std::ifstream in(dir + "/csi_" + requester + ".jsonl");
  std::string line;
  while (std::getline(in, line)) {
    const auto j = json::parse(line, nullptr, false);
    if (j.is_discarded()) continue;  // a killed process may leave a torn last line
    if (j.value("event", "") != "request_sent") continue;
    out.push_back({j["id"].get<uint32_t>(), j["neighbour"].get<std::string>(), j["real_ns"].get<int64_t>()});
  }
  return out;
}

void CheckAllUp(const Result& r) {
  for (const std::string& n : kNames) {
    INFO("robot " << n << " sent to a port nobody had bound: a process was not up before t0");
    CHECK(r.summary.at(n)["air"]["unreachable"].get<uint64_t>() == 0);
  }
}

void CheckIds(const Result& r, const std::string& req, const std::vector<Sent>& sent,
              const std::vector<std::string>& neighbours) {
  std::map<uint32_t, std::string> to;
  uint32_t last = 0;
  for (const Sent& s : sent) {
    CHECK(s.id > last);  // strictly increasing: never reused
    last = s.id;
    to[s.id] = s.neighbour;
  }
  for (const std::string& n : neighbours) {
    for (const auto& rec : wsr::channel::FilterByMac(r.dat.at(req).records, Mac(r, n))) {
      const auto it = to.find(rec.packet_id);
      REQUIRE(it != to.end());
      CHECK(it->second == n);  // a forward record carries an id sent to that neighbour only
    }
    for (const auto& rec : wsr::channel::FilterByMac(r.dat.at(n).records, Mac(r, req)))
      CHECK(to.count(rec.packet_id) == 1);
  }
}

void CheckDatByteExact(const Result& r, const std::string& n) {
  INFO("log of " << n);
  const auto& bytes = r.dat_bytes.at(n);
  const auto& parsed = r.dat.at(n);
  CHECK(parsed.issues.empty());  // one write per record: no torn tail after SIGTERM or SIGKILL
  std::vector<uint8_t> again;
  for (const auto& rec : parsed.records) {
    const auto framed = wsr::csi::EncodeDatRecord(rec);
    again.insert(again.end(), framed.begin(), framed.end());
  }
  CHECK(again == bytes);
  if (r.summary.count(n)) CHECK(parsed.records.size() == r.summary.at(n)["records_logged"].get<std::size_t>());
}

double PairRate(const Result& r, const std::string& req, const std::string& n, std::size_t sent,
                std::pair<uint32_t, uint32_t> ids) {
  std::vector<wsr::csi::CsiRecord> forward;
  for (const auto& rec : wsr::channel::FilterByMac(r.dat.at(req).records, Mac(r, n))) {
    if (rec.packet_id >= ids.first && rec.packet_id <= ids.second) forward.push_back(rec);
  }
  // A requester that also answers (its kernel replies to the other requesters) puts their ids under its MAC.
  std::vector<wsr::csi::CsiRecord> reverse;
  for (const auto& rec : wsr::channel::FilterByMac(r.dat.at(n).records, Mac(r, req))) {
    if (rec.packet_id >= ids.first && rec.packet_id <= ids.second) reverse.push_back(rec);
  }
  const auto p = wsr::channel::PairByPacketId(forward, reverse);
  const double rate = sent ? static_cast<double>(p.pairs.size()) / static_cast<double>(sent) : 0.0;
  std::printf("  link %s-%s: sent %zu, forward %zu, reverse %zu (incl. overheard), pairs %zu, rate %.2f %%\n",
              req.c_str(), n.c_str(), sent, forward.size(), reverse.size(), p.pairs.size(), 100.0 * rate);
  return rate;
}

void CheckBearings(const Result& r, double tolerance_deg) {
  // The requester's antenna path as configured, on its host clock (the records' tv_sec/tv_usec).
  const YAML::Node a = r.config.at("A")["csi_capture"]["loopback_radio"]["robots"][0];
  REQUIRE(a["name"].as<std::string>() == "A");
  wsr::csi_capture::RobotMotion motion;
  motion.start_m = Start(r, "A");
  motion.heading_deg = a["heading_deg"].as<double>(0.0);
  motion.wait_s = a["wait_s"].as<double>();
  motion.radius_m = a["radius_m"].as<double>();
  motion.sweep_deg = a["sweep_deg"].as<double>();
  motion.speed_mps = a["speed_mps"].as<double>();
  std::vector<wsr::trajectory::PoseSample> trajectory;
  for (double t = 0.0; t <= 15.0; t += 0.01) {
    wsr::trajectory::PoseSample p;
    p.t_s = 1e-9 * static_cast<double>(r.t0_ns) + t;
    p.position_m = motion.PositionAt(t);
    trajectory.push_back(p);
  }
  wsr::pipeline::BearingConfig cfg;
  cfg.max_packets = 800;
  for (const char* n : {"B", "C", "D"}) {
    const auto forward = wsr::channel::FilterByMac(r.dat.at("A").records, Mac(r, n));
    const auto reverse = wsr::channel::FilterByMac(r.dat.at(n).records, Mac(r, "A"));
    const auto aperture = wsr::pipeline::BuildLinkAperture(forward, reverse, trajectory, cfg);
    INFO("link A-" << n << ": " << wsr::pipeline::ToString(aperture.status) << " " << aperture.detail);
    REQUIRE(aperture.status == wsr::pipeline::BearingStatus::kOk);
    const auto est = wsr::pipeline::EstimateBearing(aperture, cfg);
    // Ground truth: the plane wave's direction, from A's start to the neighbour's position.
    const auto truth = wsr::pipeline::BearingBetween(Start(r, "A"), Start(r, n));
    const double err = std::abs(wsr::WrapDeg180(est.azimuth_deg - truth.azimuth_deg));
    std::printf("  bearing A->%s: estimated %.2f deg, true %.2f deg, |error| %.2f deg (%zu packets)\n", n,
                est.azimuth_deg, truth.azimuth_deg, err, aperture.packets_used);
    if (tolerance_deg > 0) CHECK(err < tolerance_deg);
  }
}

}  // namespace loopback_team
