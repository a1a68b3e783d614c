// wsr-radio-node: one robot on the loopback air (UdpLoopbackRadio), as requester (round-robin
// scheduler, persisted packet ids) or responder (emulated WSR kernel, or the user-space responder
// in stock-kernel mode). Logs its .dat (one write + flush per record, SIGTERM-safe) with a sidecar,
// and writes a JSON summary at exit. Used by the protocol test before the csi-capture app exists;
// the app itself reuses the same classes through the source factory.

#include <signal.h>
#include <time.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "radio/air_channel_factory.hpp"
#include "radio/air_stats_json.hpp"
#include "radio/packet_id_state_file.hpp"
#include "radio/requester_runner.hpp"
#include "radio/responder_runner.hpp"
#include "radio/udp_loopback_radio.hpp"
#include "sources/capture_error.hpp"
#include "wsr/capture/connector.hpp"
#include "wsr/capture/dat_logger.hpp"
#include "wsr/capture/scheduler.hpp"
#include "wsr/capture/stock_pairing.hpp"

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

int64_t Now(clockid_t c) {
  timespec ts{};
  ::clock_gettime(c, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// "name=A,mac=00:16:ea:00:00:0a,len=59,port=40000,x=0,y=0,z=0,heading=0,wait=0.5,radius=0.5,sweep=180,speed=0.2"
wsr::capture::AirRobot ParseRobot(const std::string& spec) {
  wsr::capture::AirRobot r;
  std::stringstream ss(spec);
  std::string item;
  bool have_mac = false;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--robot '" + spec + "': '" + item + "' is not key=value");
    const std::string k = item.substr(0, eq), v = item.substr(eq + 1);
    try {
      if (k == "name")
        r.name = v;
      else if (k == "mac") {
        auto m = wsr::ParseMac(v);
        if (!m) throw std::invalid_argument("bad MAC");
        r.mac = *m;
        have_mac = true;
      } else if (k == "len")
        r.ack_len = static_cast<uint32_t>(std::stoul(v));
      else if (k == "port")
        r.port = static_cast<uint16_t>(std::stoul(v));
      else if (k == "x")
        r.motion.start_m.x() = std::stod(v);
      else if (k == "y")
        r.motion.start_m.y() = std::stod(v);
      else if (k == "z")
        r.motion.start_m.z() = std::stod(v);
      else if (k == "heading")
        r.motion.heading_deg = std::stod(v);
      else if (k == "wait")
        r.motion.wait_s = std::stod(v);
      else if (k == "radius")
        r.motion.radius_m = std::stod(v);
      else if (k == "sweep")
        r.motion.sweep_deg = std::stod(v);
      else if (k == "speed")
        r.motion.speed_mps = std::stod(v);
      else if (k == "nic_offset_us")
        r.nic_clock_offset_us = static_cast<uint32_t>(std::stoul(v));
      else
        throw std::invalid_argument("unknown key");
    } catch (const std::exception& e) {
      throw std::invalid_argument("--robot '" + spec + "': key '" + k + "' value '" + v + "': " + e.what());
    }
  }
  if (r.name.empty() || !have_mac || r.port == 0) {
    throw std::invalid_argument("--robot '" + spec + "': name, mac and port are required");
  }
  return r;
}

nlohmann::json LatencyJson(const wsr::capture::LatencyStats& l) {
  return {{"count", l.count()},
          {"mean_us", l.mean_us()},
          {"p50_us", l.Quantile(0.5)},
          {"p99_us", l.Quantile(0.99)},
          {"max_us", l.max_us()}};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wsr::capture;
  CLI::App app{"wsr-radio-node: one robot on the loopback radio (protocol tests)"};
  std::vector<std::string> robot_specs;
  std::string self_name, role = "responder", out_dir = ".", id_state, kernel = "wsr";
  std::vector<std::string> neighbour_names;
  double duration_s = 10.0, slot_us = 1000.0, start_delay_s = 0.3, drain_s = 0.25;
  int per_visit = 1;
  int64_t t0_ns = 0;
  LoopbackAirConfig air;
  bool strict_kernel = false, log_all_codes = false, no_room = false;
  std::string channel_model = "sim";
  uint64_t rotate_bytes = 0;
  double rotate_s = 0.0;
  app.add_option("--robot", robot_specs,
                 "robot on the air: name=,mac=,len=,port=,x=,y=,z=,heading=,wait=,radius=,sweep=,speed=")
      ->required();
  app.add_option("--self", self_name, "which --robot this process is")->required();
  app.add_option("--role", role, "requester | responder")->check(CLI::IsMember({"requester", "responder"}));
  app.add_option("--neighbours", neighbour_names, "requester: robots to visit (default: all others)")->delimiter(',');
  app.add_option("--out", out_dir, "directory for csi_<name>.dat, .jsonl and summary_<name>.json");
  app.add_option("--duration-s", duration_s, "run time from t0");
  app.add_option("--t0-ns", t0_ns, "scenario time 0, CLOCK_REALTIME ns (default: now)");
  app.add_option("--start-delay-s", start_delay_s, "requester: first request this long after t0");
  app.add_option("--slot-us", slot_us, "requester: slot period");
  app.add_option("--drain-s", drain_s,
                 "requester: stop requesting this long before the end (late replies still logged)");
  app.add_option("--per-visit", per_visit, "requester: requests per neighbour visit");
  app.add_option("--id-state", id_state, "requester: packet-id state file (default: OUT/packet_id_<name>.state)");
  app.add_option("--kernel", kernel,
                 "wsr (kernel replies, records stamped) | stock (user-space responder, 0xC1 pairing)")
      ->check(CLI::IsMember({"wsr", "stock"}));
  app.add_flag("--strict-kernel", strict_kernel, "emulated kernel also requires addr1 == magic");
  app.add_option("--loss", air.loss_probability, "per-frame loss probability");
  app.add_option("--dup", air.duplicate_probability, "per-frame duplication probability");
  app.add_option("--latency-us", air.latency_us, "air latency");
  app.add_option("--jitter-us", air.jitter_us, "± latency jitter");
  app.add_option("--turnaround-us", air.turnaround_us, "emulated kernel reply delay");
  app.add_option("--turnaround-jitter-us", air.turnaround_jitter_us, "± kernel reply jitter");
  app.add_option("--foreign-hz", air.foreign_rate_hz, "foreign frames of a matching length per second");
  app.add_option("--seed", air.seed, "random seed");
  app.add_option("--snr-db", air.channel.snr_db, "CSI SNR");
  app.add_option("--channel", air.channel.channel, "5 GHz channel number");
  app.add_option("--channel-model", channel_model,
                 "sim (simulator: spherical waves + room reflections) | plane (plane-wave LOS, exact bearing truth)")
      ->check(CLI::IsMember({"sim", "plane"}));
  app.add_flag("--no-room", no_room, "sim model: free space (no image-source reflections)");
  app.add_flag("--log-all-codes", log_all_codes, "also log 0xC1 messages to the .dat");
  app.add_option("--rotate-bytes", rotate_bytes, ".dat rotation size (0 = off)");
  app.add_option("--rotate-s", rotate_s, ".dat rotation period (0 = off)");
  CLI11_PARSE(app, argc, argv);

  try {
    for (const auto& s : robot_specs) air.robots.push_back(ParseRobot(s));
    bool found = false;
    for (std::size_t i = 0; i < air.robots.size(); ++i) {
      if (air.robots[i].name == self_name) {
        air.self = i;
        found = true;
      }
    }
    if (!found) throw std::invalid_argument("--self '" + self_name + "' is not one of the --robot names");
    const bool requester = role == "requester";
    const bool stock = kernel == "stock";
    air.stock_kernel = stock;
    air.kernel_length_only = !strict_kernel;
    air.emit_rx_mpdu = true;
    if (t0_ns == 0) t0_ns = Now(CLOCK_REALTIME);
    air.t0_realtime_ns = t0_ns;
    const AirRobot me = air.robots[air.self];

    struct sigaction sa {};
    sa.sa_handler = OnSignal;  // no SA_RESTART: ppoll returns EINTR and the loop sees the flag
    sigaction(SIGTERM, &sa, nullptr);
    sigaction(SIGINT, &sa, nullptr);

    auto radio_ptr = MakeLoopbackRadio(air, channel_model, !no_room);
    UdpLoopbackRadio& radio = *radio_ptr;
    // Monotonic time of t0 and of the end.
    const int64_t mono_t0 = Now(CLOCK_MONOTONIC) + (t0_ns - Now(CLOCK_REALTIME));
    const int64_t mono_end = mono_t0 + static_cast<int64_t>(duration_s * 1e9);

    std::optional<RequesterRunner> requester_runner;
    std::map<std::string, uint64_t> sent_per_neighbour;
    if (requester) {
      SchedulerConfig sc;
      sc.own_mac = me.mac;
      sc.requests_per_visit = per_visit;
      sc.slot_period_ns = static_cast<int64_t>(slot_us * 1000.0);
      for (const AirRobot& r : air.robots) {
        if (r.name == me.name) continue;
        if (!neighbour_names.empty() &&
            std::find(neighbour_names.begin(), neighbour_names.end(), r.name) == neighbour_names.end())
          continue;
        sc.neighbours.push_back({r.name, r.mac, r.ack_len});
      }
      requester_runner.emplace(
          sc, me.ack_len, PacketIdStateFile(id_state.empty() ? out_dir + "/packet_id_" + me.name + ".state" : id_state),
          &radio, mono_t0 + static_cast<int64_t>(start_delay_s * 1e9));
      for (const auto& w : requester_runner->warnings()) std::fprintf(stderr, "warning: %s\n", w.c_str());
    }

    RotationPolicy rotation{rotate_bytes, static_cast<int64_t>(rotate_s * 1e9)};
    RotatingDatLogger logger(out_dir, "csi_" + me.name, rotation, true);
    StockModePairer pairer;
    ResponderConfig rc;
    rc.my_length = me.ack_len;
    rc.my_mac = me.mac;
    ResponderRunner responder(rc, &radio);
    BfeeGapCounter gaps;
    uint64_t logged = 0;

    auto handle = [&](const ConnectorMessage& m) {
      if (m.code == kCodeRxMpdu && stock && !requester && me.ack_len > 0) {
        double latency = 0;
        if (responder.OnFrame(m.body, m.host_monotonic_ns, &latency)) {
          SidecarEntry e;
          e.event = "reply_sent";
          e.monotonic_ns = Now(CLOCK_MONOTONIC);
          e.realtime_ns = Now(CLOCK_REALTIME);
          e.latency_us = latency;
          if (auto v = ParseMpdu(m.body.data(), m.body.size())) e.packet_id = v->packet_id;
          logger.WriteEvent(e);
        }
      }
      if (m.code == kCodeRxMpdu && log_all_codes) logger.Write(m.code, m.body, m.host_monotonic_ns, m.host_realtime_ns);
      if (m.code == kCodeCsi) {
        uint16_t bfee = 0;
        if (ReadBfeeCount(m.body, &bfee)) gaps.Observe(bfee);
      }
      auto out = pairer.Feed(m);
      if (!out) return;
      SidecarEntry side;
      if (const auto& f = pairer.last_frame()) {
        side.role = ClassifyFrame(*f, me.ack_len, requester);
        side.frame_length = static_cast<uint32_t>(f->length);
        side.mac = f->addr3;
        side.packet_id = f->packet_id;
      }
      side.overruns = radio.stats().overruns;
      side.bfee_gaps = gaps.gaps();
      logger.Write(kCodeCsi, out->body, out->host_monotonic_ns, out->host_realtime_ns, &side);
      ++logged;
    };

    while (!g_stop) {
      const int64_t now = Now(CLOCK_MONOTONIC);
      if (now >= mono_end) break;
      const bool requesting = requester_runner && now < mono_end - static_cast<int64_t>(drain_s * 1e9);
      if (requesting) {
        while (auto sent = requester_runner->Tick(Now(CLOCK_MONOTONIC), Now(CLOCK_REALTIME))) {
          ++sent_per_neighbour[sent->neighbour];
          logger.WriteEvent(RequestSentEntry(*sent));
        }
      }
      int64_t deadline = std::min(mono_end, now + 20'000'000);
      if (requesting) deadline = std::min(deadline, requester_runner->next_slot_ns());
      while (auto m = radio.NextUntil(deadline)) {
        handle(*m);
        if (g_stop) break;
      }
    }
    // End of the run (not a signal): handle what is still queued on the air, so that a process that
    // fell behind on a loaded machine still logs every frame sent to it (at most 3 s, until 50 ms quiet).
    if (!g_stop) {
      const int64_t cap = Now(CLOCK_MONOTONIC) + 3'000'000'000;
      while (!g_stop && Now(CLOCK_MONOTONIC) < cap) {
        auto m = radio.NextUntil(std::min(cap, Now(CLOCK_MONOTONIC) + 50'000'000));
        if (!m) break;
        handle(*m);
      }
    }
    logger.Close();

    nlohmann::json s;
    s["name"] = me.name;
    s["role"] = role;
    s["kernel"] = kernel;
    s["channel_model"] = radio.Describe();
    s["mac"] = wsr::FormatMac(me.mac);
    s["stopped_by_signal"] = g_stop.load();
    s["records_logged"] = logged;
    s["files"] = logger.files();
    s["air"] = AirStatsJson(radio.air_stats());
    const auto& p = pairer.stats();
    s["pairer"] = {{"mpdus", p.mpdus},
                   {"mpdus_bad", p.mpdus_bad},
                   {"csi_in", p.csi_in},
                   {"csi_out", p.csi_out},
                   {"csi_no_mpdu", p.csi_no_mpdu},
                   {"csi_repeat", p.csi_repeat},
                   {"csi_invalid", p.csi_invalid}};
    s["bfee_gaps"] = gaps.gaps();
    if (requester_runner) {
      const RoundRobinScheduler& sch = requester_runner->scheduler();
      s["requests"] = {{"sent", sch.sent()},
                       {"first_id", requester_runner->first_id()},
                       {"last_id", requester_runner->last_id()},
                       {"skipped_slots", sch.skipped_slots()},
                       {"per_neighbour", sent_per_neighbour},
                       {"reserved_until", sch.reserved_until()},
                       {"inject_failures", requester_runner->inject_failures()}};
    }
    if (stock && !requester) {
      s["responder"] = {{"replies", responder.replies()},
                        {"inject_failures", responder.inject_failures()},
                        {"latency", LatencyJson(responder.latency())},
                        {"rejected_wrong_length", responder.rejected(ResponderVerdict::kWrongLength)},
                        {"rejected_not_magic", responder.rejected(ResponderVerdict::kNotMagic)},
                        {"rejected_bad_fcs", responder.rejected(ResponderVerdict::kBadFcs)}};
    }
    std::ofstream(out_dir + "/summary_" + me.name + ".json") << s.dump(2) << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wsr-radio-node: %s\n", e.what());
    return 1;
  }
}
