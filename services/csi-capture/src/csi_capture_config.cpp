#include "csi_capture_config.hpp"

#include <set>

#include "wsr/config/scenario_loader.hpp"

namespace wsr::csi_capture {

namespace {

uint32_t AckLen(const config::Node& n, const std::string& key, int fallback) {
  const int v = n.Int(key, fallback, 0, 2304);  // 0 = none; the driver's max MPDU is far larger than needed
  if (v != 0 && (v % 2 == 0 || v < 33)) {
    n.Fail(key, std::to_string(v) + " must be odd and at least 33 (24-byte header + id + FCS + 1; replies are even)");
  }
  return static_cast<uint32_t>(v);
}

int64_t Ns(double s) { return static_cast<int64_t>(s * 1e9); }

DatReplayConfig LoadDatReplay(const config::Node& r) {
  DatReplayConfig c;
  c.path = r.Path("file");
  c.speed_factor = r.Double("speed_factor", 1.0, 0.0, 1000.0);
  c.reference_time_s = r.Double("reference_time_s", 0.0, 0.0, 1e10);
  c.start_at_unix_ms = static_cast<int64_t>(r.Double("start_at_unix_ms", 0.0, 0.0, 1e14));
  c.max_gap_s = r.Double("max_gap_s", 2.0, 0.001, 3600.0);
  c.loop = r.Bool("loop", false);
  return c;
}

NetlinkSourceConfig LoadNetlink(const config::Node& n) {
  NetlinkSourceConfig c;
  c.group = static_cast<uint32_t>(n.Int("group", static_cast<int>(c.group), 1, 31));
  c.receive_buffer_bytes = n.Int("receive_buffer_bytes", c.receive_buffer_bytes, 65536, 1 << 30);
  c.only_csi = n.Bool("only_csi", c.only_csi);
  return c;
}

SimulatedSettings LoadSimulated(const config::Node& s, const config::RobotConfig& robot) {
  SimulatedSettings c;
  c.scenario_path = s.Path("scenario_file");
  c.source.robot = s.String("robot", robot.name);
  c.source.speed_factor = s.Double("speed_factor", 1.0, 0.0, 1000.0);
  c.source.start_at_unix_ms = static_cast<int64_t>(s.Double("start_at_unix_ms", 0.0, 0.0, 1e14));
  return c;
}

// Section csi_capture.loopback_radio. With 'chosen', 'robot' must be on the air.
LoopbackSettings LoadLoopback(const config::Node& section, const config::RobotConfig& robot, bool chosen) {
  const config::Node s = section.Child("loopback_radio");
  LoopbackSettings out;
  LoopbackAirConfig& a = out.air;
  a.t0_realtime_ns = static_cast<int64_t>(s.Double("t0_unix_ms", 0.0, 0.0, 1e14) * 1e6);
  out.channel_model = s.Choice("channel_model", {"plane", "sim"}, "plane");
  out.room = s.Bool("room", true);
  a.kernel_length_only = !s.Bool("strict_kernel", false);
  a.emit_rx_mpdu = true;
  a.loss_probability = s.Double("loss_probability", 0.0, 0.0, 1.0);
  a.duplicate_probability = s.Double("duplicate_probability", 0.0, 0.0, 1.0);
  a.latency_us = s.Double("latency_us", 20.0, 0.0, 1e6);
  a.jitter_us = s.Double("jitter_us", 0.0, 0.0, 1e6);
  if (a.jitter_us > a.latency_us)
    s.Fail("jitter_us", "must not exceed latency_us (frames cannot arrive before they are sent)");
  a.turnaround_us = s.Double("turnaround_us", 100.0, 0.0, 1e6);
  a.turnaround_jitter_us = s.Double("turnaround_jitter_us", 50.0, 0.0, 1e6);
  if (a.turnaround_jitter_us > a.turnaround_us) s.Fail("turnaround_jitter_us", "must not exceed turnaround_us");
  a.foreign_rate_hz = s.Double("foreign_rate_hz", 0.0, 0.0, 10000.0);
  a.seed = static_cast<uint64_t>(s.Double("seed", 1.0, 0.0, 9e15));
  a.channel.channel = section.Int("channel", 108, 1, 196);
  a.channel.snr_db = s.Double("snr_db", 30.0, -20.0, 80.0);
  a.channel.receive_chains = s.Int("receive_chains", 3, 1, 3);

  std::set<std::string> names;
  std::set<int> ports;
  bool found = false;
  for (const config::Node& r : s.List("robots")) {
    AirRobot ar;
    ar.name = r.String("name");
    if (!names.insert(ar.name).second) r.Fail("name", "robot '" + ar.name + "' is listed twice");
    ar.mac = config::ReadMac(r, "mac");
    ar.ack_len = AckLen(r, "ack_len", 0);
    const int port = r.Int("port", 1024, 65535);
    if (!ports.insert(port).second) r.Fail("port", std::to_string(port) + " is used by two robots");
    ar.port = static_cast<uint16_t>(port);
    ar.motion.start_m = r.Vector3("start_m", Eigen::Vector3d::Zero());
    ar.motion.heading_deg = r.Double("heading_deg", 0.0, -360.0, 360.0);
    ar.motion.wait_s = r.Double("wait_s", 0.0, 0.0, 1e6);
    ar.motion.radius_m = r.Double("radius_m", 0.0, 0.0, 1000.0);
    ar.motion.sweep_deg = r.Double("sweep_deg", 0.0, -3600.0, 3600.0);
    ar.motion.speed_mps = r.Double("speed_mps", 0.2, 0.001, 100.0);
    ar.nic_clock_offset_us = static_cast<uint32_t>(r.Double("nic_clock_offset_us", 0.0, 0.0, 4294967295.0));
    if (ar.name == robot.name) {
      if (chosen && ar.mac != robot.mac) {
        r.Fail("mac", "robot '" + ar.name + "' has MAC " + csi::FormatMac(ar.mac) + " on the air but " +
                          csi::FormatMac(robot.mac) + " in robot.mac");
      }
      a.self = a.robots.size();
      found = true;
    }
    a.robots.push_back(ar);
  }
  if (chosen && !found) s.Fail("robots", "this robot ('" + robot.name + "') is not on the air");
  return out;
}

// The radio keys of csi_capture; 'air' (loopback only) supplies defaults: own ack_len, channel, and
// the neighbour table (every other robot on the air).
RadioSettings LoadRadio(const config::Node& section, const config::RobotConfig& robot, const LoopbackAirConfig* air) {
  RadioSettings out;
  out.stock_kernel = section.Choice("kernel", {"wsr", "stock"}, "wsr") == "stock";
  const AirRobot* me = air ? &air->robots[air->self] : nullptr;
  out.own_ack_len = AckLen(section, "ack_len", me ? static_cast<int>(me->ack_len) : 0);
  if (me && section.Has("ack_len") && out.own_ack_len != me->ack_len) {
    section.Fail("ack_len",
                 "differs from this robot's ack_len on the loopback air (" + std::to_string(me->ack_len) + ")");
  }
  out.channel = static_cast<uint32_t>(section.Int("channel", 108, 1, 196));
  if (const auto m = section.OptionalChild("mon0")) out.mon0_interface = m->String("interface", "mon0");
  out.summary_file = section.Path("summary_file", "");

  if (const auto r = section.OptionalChild("requester")) {
    RequesterSettings& q = out.requester;
    q.enabled = r->Bool("enabled", true);
    capture::SchedulerConfig& sc = q.scheduler;
    sc.own_mac = robot.mac;
    sc.requests_per_visit = r->Int("requests_per_visit", 1, 1, 100000);
    sc.slot_period_ns = static_cast<int64_t>(r->Double("slot_period_us", 1000.0, 200.0, 1e7) * 1000.0);
    sc.id_block = static_cast<uint32_t>(r->Int("id_block", 4096, 1, 1 << 24));
    q.start_delay_s = r->Double("start_delay_s", 0.3, 0.0, 3600.0);
    q.stop_after_s = r->Double("stop_after_s", 0.0, 0.0, 1e9);
    q.first_packet_id =
        static_cast<uint32_t>(r->Double("first_packet_id", capture::kFirstPacketId, capture::kFirstPacketId,
                                        static_cast<double>(capture::kMaxPacketId) / 2));
    q.id_state_file = r->Path("packet_id_state_file", section.dir() + "/packet_id_" + robot.name + ".state");
    if (r->Has("neighbours")) {
      for (const config::Node& n : r->List("neighbours")) {
        capture::Neighbour nb;
        nb.name = n.String("name");
        if (n.Has("mac")) {
          nb.mac = config::ReadMac(n, "mac");
        } else if (const auto* rn = robot.FindNeighbour(nb.name)) {
          nb.mac = rn->mac;
        } else if (air) {
          bool got = false;
          for (const AirRobot& ar : air->robots) {
            if (ar.name == nb.name) {
              nb.mac = ar.mac;
              got = true;
            }
          }
          if (!got) n.Fail("name", "'" + nb.name + "' is not on the loopback air; give its mac");
        } else {
          n.Fail("mac", "missing key (and '" + nb.name + "' is not in robot.neighbours)",
                 config::ConfigErrorKind::kMissingKey);
        }
        uint32_t fallback = 0;
        if (air) {
          for (const AirRobot& ar : air->robots) {
            if (ar.name == nb.name) fallback = ar.ack_len;
          }
        }
        nb.request_length = AckLen(n, "request_length", static_cast<int>(fallback));
        if (nb.request_length == 0) {
          n.Fail("request_length", "missing key (the neighbour's ack_len)", config::ConfigErrorKind::kMissingKey);
        }
        sc.neighbours.push_back(nb);
      }
    } else if (air) {
      for (std::size_t i = 0; i < air->robots.size(); ++i) {
        const AirRobot& ar = air->robots[i];
        if (i == air->self || ar.ack_len == 0) continue;
        sc.neighbours.push_back({ar.name, ar.mac, ar.ack_len});
      }
    } else if (q.enabled) {
      r->Fail("neighbours", "missing list (name, mac, request_length per neighbour)",
              config::ConfigErrorKind::kMissingKey);
    }
    if (q.enabled && sc.neighbours.empty()) r->Fail("neighbours", "no neighbour to request from");
    // Guardrails are checked (and every error listed) when the requester starts.
    const auto t = r->OptionalChild("token");
    q.token = t ? t->Bool("enabled", true) : false;
    capture::ChannelTokenConfig& tc = q.token_config;
    tc.self = robot.name;
    tc.channel = out.channel;
    if (t) {
      tc.lease_ns = Ns(t->Double("lease_ms", 500.0, 10.0, 60000.0) / 1000.0);
      tc.heartbeat_ns = Ns(t->Double("heartbeat_ms", 50.0, 1.0, 20000.0) / 1000.0);
      tc.turn_ns = Ns(t->Double("turn_s", 2.0, 0.01, 3600.0));
      tc.claim_wait_ns = Ns(t->Double("claim_wait_ms", 150.0, 0.0, 60000.0) / 1000.0);
      tc.startup_listen_ns = Ns(t->Double("startup_listen_ms", 300.0, 0.0, 60000.0) / 1000.0);
      tc.peer_timeout_ns = Ns(t->Double("peer_timeout_ms", 1000.0, 1.0, 600000.0) / 1000.0);
      tc.handover_guard_ns = Ns(t->Double("handover_guard_ms", 2.0, 0.0, 1000.0) / 1000.0);
      const auto errors = capture::CheckChannelTokenConfig(tc);
      if (!errors.empty()) {
        std::string all;
        for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
        t->Fail("lease_ms", all);
      }
    }
  }

  if (const auto r = section.OptionalChild("responder")) {
    ResponderSettings& p = out.responder;
    p.enabled = r->Bool("enabled", true);
    if (p.enabled && !out.stock_kernel) {
      r->Fail("enabled", "the user-space responder is for kernel: stock (the WSR kernel replies by itself)");
    }
    if (p.enabled && out.own_ack_len == 0) r->Fail("enabled", "needs csi_capture.ack_len (the length I answer)");
    p.rule.my_length = out.own_ack_len;
    p.rule.my_mac = robot.mac;
    p.rule.require_magic_addr1 = r->Bool("require_magic_addr1", true);
    p.rule.require_magic_addr2 = r->Bool("require_magic_addr2", false);
    p.rule.require_data_fc = r->Bool("require_data_frame_control", false);
    p.sched_fifo_priority = r->Int("sched_fifo_priority", 0, 0, 99);
  }

  if (const auto l = section.OptionalChild("logger")) {
    LoggerSettings& g = out.logger;
    g.enabled = l->Bool("enabled", true);
    g.directory = l->Path("directory", section.dir());
    g.prefix = l->String("prefix", "csi_" + robot.name);
    if (g.prefix.empty() || g.prefix.find('/') != std::string::npos)
      l->Fail("prefix", "must be a plain file name prefix");
    g.rotation.max_bytes = static_cast<uint64_t>(l->Double("rotate_bytes", 0.0, 0.0, 1e13));
    g.rotation.max_duration_ns = Ns(l->Double("rotate_s", 0.0, 0.0, 1e7));
    g.rotation.sync_interval_ns = Ns(l->Double("sync_interval_ms", 50.0, 0.0, 60000.0) / 1000.0);
    g.sidecar = l->Bool("sidecar", true);
    g.log_all_codes = l->Bool("log_all_codes", false);
  }
  return out;
}

}  // namespace

const std::vector<std::pair<std::string, CsiSourceKind>>& CsiSourceChoices() {
  static const std::vector<std::pair<std::string, CsiSourceKind>> choices{
      {"dat_replay", CsiSourceKind::kDatReplay},
      {"netlink", CsiSourceKind::kNetlink},
      {"simulated", CsiSourceKind::kSimulated},
      {"loopback_radio", CsiSourceKind::kLoopbackRadio}};
  return choices;
}

CsiCaptureConfig LoadCsiCaptureConfig(const config::Node& s, const config::RobotConfig& robot) {
  CsiCaptureConfig c;
  SourceConfig& src = c.source;
  src.kind = s.Enum("source", CsiSourceChoices(), CsiSourceKind::kDatReplay);
  c.wait_for_readers = s.Int("wait_for_readers", 0, 0, 1000);
  c.wait_for_readers_timeout_s = s.Double("wait_for_readers_timeout_s", 10.0, 0.0, 3600.0);
  c.exit_at_end = s.Bool("exit_at_end", false);
  c.status_period_s = s.Double("status_period_s", 1.0, 0.05, 60.0);
  c.frame_id = s.String("frame_id", c.frame_id);

  // Every source section present is read; the chosen one must be there (netlink has defaults).
  if (src.kind == CsiSourceKind::kDatReplay || s.Has("dat_replay"))
    src.dat_replay = LoadDatReplay(s.Child("dat_replay"));
  if (const auto n = s.OptionalChild("netlink")) src.netlink = LoadNetlink(*n);
  if (src.kind == CsiSourceKind::kSimulated || s.Has("simulated")) {
    src.simulated = LoadSimulated(s.Child("simulated"), robot);
  }
  const bool loopback = src.kind == CsiSourceKind::kLoopbackRadio;
  if (loopback || s.Has("loopback_radio")) src.loopback = LoadLoopback(s, robot, loopback);
  c.radio = LoadRadio(s, robot, loopback ? &src.loopback.air : nullptr);
  src.loopback.air.stock_kernel = c.radio.stock_kernel;
  src.loopback.air.kernel_responder = true;

  if (src.kind == CsiSourceKind::kNetlink && c.radio.Active() && c.radio.stock_kernel && src.netlink.only_csi) {
    s.Child("netlink").Fail("only_csi", "must be false with kernel: stock (0xC1 frames give MAC and id)");
  }
  if (src.kind == CsiSourceKind::kSimulated) {
    const config::Node sim_section = s.Child("simulated");
    src.simulated.scenario = config::LoadScenarioFile(src.simulated.scenario_path);
    bool found = false;
    std::string names;
    for (const auto& r : src.simulated.scenario->robots) {
      found = found || r.name == src.simulated.source.robot;
      names += (names.empty() ? "" : ", ") + r.name;
    }
    if (!found) {
      sim_section.Fail("robot", "scenario " + src.simulated.scenario_path + " has no robot '" +
                                    src.simulated.source.robot + "' (it has: " + names + ")");
    }
  }
  s.Close();
  return c;
}

}  // namespace wsr::csi_capture
