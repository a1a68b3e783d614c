// wsr-radio-node: csi-capture's radio without DDS. It reads the same robot config (its csi_capture
// section, source loopback_radio or netlink) and runs the same RadioSession as wsr-csi-capture —
// requester, responder, pairing, .dat logger, summary file — but publishes nothing, so it builds and
// runs in every configuration, the sanitizer build included. The requester token needs DDS and is
// refused. The protocol test runs a team of these on the loopback air.

#include <signal.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "csi_capture_config.hpp"
#include "radio/radio_session.hpp"
#include "sources/source_factory.hpp"
#include "wsr/config/node.hpp"
#include "wsr/config/robot_config.hpp"
#include "wsr/core/clock.hpp"

namespace wsr::csi_capture {
namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

struct NodeConfig {
  config::RobotConfig robot;
  CsiCaptureConfig capture;
};

// Throws ConfigError naming the file and key.
NodeConfig Load(const std::string& path) {
  const config::Node root = config::Node::LoadFile(path);
  NodeConfig c;
  c.robot = config::LoadRobotConfig(root);
  const config::Node section = root.Child("csi_capture");
  c.capture = LoadCsiCaptureConfig(section, c.robot);
  root.Skip("dds");
  for (const std::string& s : config::ServiceSections()) {
    if (s != "csi_capture") root.Skip(s);
  }
  root.Close();
  if (!c.capture.RunsRadio()) {
    section.Fail("source",
                 "wsr-radio-node runs the radio: source loopback_radio, or netlink with a requester, "
                 "responder or logger section");
  }
  if (c.capture.radio.requester.enabled && c.capture.radio.requester.token) {
    section.Child("requester").Child("token").Fail("enabled", "the requester token needs DDS: wsr-radio-node has none");
  }
  return c;
}

int Run(const NodeConfig& c, double duration_s) {
  struct sigaction sa {};
  sa.sa_handler = OnSignal;  // no SA_RESTART: a wait returns EINTR and the loop sees the flag
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);

  const MadeSource made = MakeCsiSource(c.capture.source);
  RadioSession session(c.capture.radio, *made.radio);
  for (const RadioNote& note : session.notes()) {
    std::fprintf(stderr, "wsr-radio-node: %s%s\n", note.warning ? "warning: " : "", note.text.c_str());
  }
  std::fprintf(stderr, "wsr-radio-node: %s; radio: %s\n", made.source->Describe().c_str(), session.Describe().c_str());

  // The run ends 'duration_s' after the slot origin (a loopback team's t0), else at a signal.
  const int64_t origin_wall_ns = made.radio->SlotOriginWallNs();
  const int64_t origin_ns = MonotonicNs() + (origin_wall_ns > 0 ? origin_wall_ns - WallClockNs() : 0);
  const int64_t end_ns = duration_s > 0 ? origin_ns + static_cast<int64_t>(duration_s * 1e9) : INT64_MAX;
  const RadioSession::CsiFn ignore = [](const capture::ConnectorMessage&) {};
  while (!g_stop && MonotonicNs() < end_ns) {
    session.Step(std::min(end_ns, MonotonicNs() + 20'000'000), ignore, g_stop);
  }
  // At the end of the run (not a signal), handle what is still queued on the air, so that a process
  // that fell behind on a loaded machine still logs every frame sent to it (at most 3 s, until 50 ms quiet).
  if (!g_stop) session.Drain(50'000'000, MonotonicNs() + 3'000'000'000, ignore, g_stop);
  session.Close();
  if (!c.capture.radio.summary_file.empty()) {
    WriteSummaryFile(c.capture.radio.summary_file,
                     session.Summary(c.robot.name, c.robot.mac, made.source->Describe(), g_stop.load()));
  }
  return 0;
}

}  // namespace
}  // namespace wsr::csi_capture

int main(int argc, char** argv) {
  CLI::App app{"wsr-radio-node: csi-capture's radio (requester, responder, .dat logger) without DDS"};
  std::string config_path;
  double duration_s = 0.0;
  app.add_option("--config", config_path, "the robot's YAML config (its csi_capture section)")->required();
  app.add_option("--duration-s", duration_s,
                 "stop this long after the slot origin (the loopback air's t0, else the start); 0 = at SIGTERM")
      ->check(CLI::NonNegativeNumber);
  app.set_version_flag("--version", std::string("wsr-radio-node ") + WSR_VERSION);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  wsr::csi_capture::NodeConfig config;
  try {
    config = wsr::csi_capture::Load(config_path);
  } catch (const wsr::config::ConfigError& e) {
    std::fprintf(stderr, "wsr-radio-node: config error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {  // e.g. a file the config names that cannot be read
    std::fprintf(stderr, "wsr-radio-node: startup failed: %s\n", e.what());
    return 1;
  }
  try {
    return wsr::csi_capture::Run(config, duration_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wsr-radio-node: %s\n", e.what());
    return 1;
  }
}
