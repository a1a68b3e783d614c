#pragma once
// The shell every service main() shares: arguments, one named spdlog logger, SIGINT/SIGTERM → Stop(),
// sd_notify READY/WATCHDOG/STOPPING, and startup errors → exit code.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <spdlog/spdlog.h>

#include "wsr/config/node.hpp"
#include "wsr/config/robot_config.hpp"
#include "wsr/dds/participant.hpp"

namespace wsr::service {

// systemd notification; every call is a no-op when not started by systemd ($NOTIFY_SOCKET unset).
class SystemdNotifier {
 public:
  SystemdNotifier();
  void Ready(const std::string& status);
  void Status(const std::string& status);
  void Stopping();
  // Sends WATCHDOG=1 when half the watchdog interval has passed since the last ping. Call it from the
  // worker loop, so that a stuck worker stops the pings and systemd restarts the service.
  void Tick();
  bool watchdog_enabled() const { return watchdog_period_.count() > 0; }

 private:
  std::chrono::microseconds watchdog_period_{0};
  int64_t last_ping_ns_ = 0;  // MonotonicNs of the last WATCHDOG=1 (0 = none yet)
};

// What a service app receives.
struct ServiceContext {
  std::string service;  // "csi-capture", ...
  config::Node root;    // the whole file: the app loads its own section from it
  config::RobotConfig robot;
  config::DdsConfig dds;
  std::shared_ptr<spdlog::logger> logger;
  SystemdNotifier* notifier = nullptr;
  dds::ParticipantOptions ParticipantOptions() const;
};

class ServiceApp {
 public:
  virtual ~ServiceApp() = default;
  //! Runs until Stop() (or a finite job ends); returns the process exit code.
  virtual int Run() = 0;
  //! Thread-safe; Run() returns within ~100 ms.
  virtual void Stop() = 0;
};

using AppFactory = std::function<std::unique_ptr<ServiceApp>(const ServiceContext&)>;

// Usage: wsr-<service> --config FILE [--domain N] [--profiles FILE] [--log-level L] | --help | --version
// (CLI11, like `wsr`: --config=FILE works too). Environment fallbacks (systemd EnvironmentFile):
// WSR_CONFIG, WSR_DDS_DOMAIN, WSR_DDS_PROFILES_FILE, WSR_LOG_LEVEL. Exit codes: 0 clean stop (and
// --help, --version), 1 runtime failure, 2 usage or config error; a profiles file that cannot be read,
// parsed or lacks the participant profile is a config error. Once the app is made, the file is
// closed: a key in `robot:`, `dds:` or the service's own section that nothing read, or an unknown
// top-level section, is a config error (the other services' sections are theirs). The log goes to the
// journal under systemd, else to stderr, Fast DDS's own log with it (wsr/service/log_setup.hpp).
int RunService(int argc, char** argv, const std::string& service, const AppFactory& make_app);

// For services that pass large buffers through many allocations (link windows of ~0.8 MB: pairs, the
// DDS sample, its serialization, the aperture). A fresh page costs a fault on first touch — measured
// ~9 us per 4 KB page on the 2-vCPU VM, ~2 ms per buffer and window, more than the pairing itself —
// so every thread allocates from one heap that is never trimmed or unmapped, pre-faulted once here.
// Call first thing in main(); 'prefault_bytes' is the service's largest measured dynamic footprint.
// Such a heap keeps the holes of freed blocks: hold a large buffer of per-window size no longer than it is
// read (the aoa-engine's kept pairs grew it by 0.5 MB steps: docs/performance.md, soak).
void KeepHeapWarm(std::size_t prefault_bytes);

// Sleep-free wait helper for loops: true when 'stop' was set.
inline bool Stopped(const std::atomic<bool>& stop) { return stop.load(std::memory_order_relaxed); }

}  // namespace wsr::service
