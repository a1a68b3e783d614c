#include "wsr/service/service_main.hpp"

#include <malloc.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <thread>

#include <systemd/sd-daemon.h>
#include <CLI/CLI.hpp>

#include "wsr/core/clock.hpp"
#include "wsr/service/log_setup.hpp"

namespace wsr::service {

SystemdNotifier::SystemdNotifier() {
  uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0) watchdog_period_ = std::chrono::microseconds(usec);
}

void SystemdNotifier::Ready(const std::string& status) {
  sd_notifyf(0, "READY=1\nSTATUS=%s\nMAINPID=%d", status.c_str(), static_cast<int>(::getpid()));
}

void SystemdNotifier::Status(const std::string& status) { sd_notifyf(0, "STATUS=%s", status.c_str()); }

void SystemdNotifier::Stopping() { sd_notify(0, "STOPPING=1"); }

void SystemdNotifier::Tick() {
  if (!watchdog_enabled()) return;
  const int64_t now_ns = MonotonicNs();
  if (last_ping_ns_ == 0 || now_ns - last_ping_ns_ >= watchdog_period_.count() * 1000 / 2) {
    sd_notify(0, "WATCHDOG=1");
    last_ping_ns_ = now_ns;
  }
}

dds::ParticipantOptions ServiceContext::ParticipantOptions() const {
  dds::ParticipantOptions o;
  o.domain_id = dds.domain_id;
  o.name = "wsr/" + robot.name + "/" + service;
  o.profiles_file = dds.profiles_file;
  o.participant_profile = dds.participant_profile;
  o.max_initial_peers_range = dds.max_initial_peers_range;
  o.security_enclave = dds.security_enclave;
  return o;
}

namespace {

// Debian's Fast DDS 2.9.1 (built with assertions) can abort() in PDP::check_remote_participant_liveliness
// when a peer's lease timer fires while that peer is being removed, or deadlock in the same place, which
// happens while a whole team stops at once (docs/dds.md, pitfall 18). Once this process is stopping, such
// an abort ends it with the exit code it was going to return instead of 134 (the assertion's own line is
// already on stderr), and a stop that has not ended within kStopBudget ends the same way, before
// TimeoutStopSec's SIGKILL. Not in sanitizer builds: there abort() ends a sanitizer report and the leak
// check runs at exit; both must stay failures.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kGuardStop = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kGuardStop = false;
#else
constexpr bool kGuardStop = true;
#endif
#else
constexpr bool kGuardStop = true;
#endif
std::atomic<int> g_stopping_exit_code{-1};  // >= 0 once the service is stopping
// A stop takes 0.1–0.3 s (20 services of a team); the units' TimeoutStopSec is 5 s.
constexpr std::chrono::milliseconds kStopBudget{2500};

// Starts, once, the clock of a stop that began now.
void StartStopBudget() {
  static std::once_flag once;
  std::call_once(once, [] {
    std::thread([] {
      std::this_thread::sleep_for(kStopBudget);
      static const char kLine[] =
          "stop not finished within 2.5 s (Fast DDS 2.9.1's participant-removal race, docs/dds.md pitfall 18): "
          "exiting with the service's own exit code\n";
      (void)!::write(STDERR_FILENO, kLine, sizeof kLine - 1);
      ::_exit(std::max(g_stopping_exit_code.load(), 0));
    }).detach();
  });
}

extern "C" void AbortWhileStopping(int) {
  const int rc = g_stopping_exit_code.load();
  if (rc >= 0) {
    static const char kLine[] =
        "abort() while stopping (Fast DDS 2.9.1's participant-removal race, docs/dds.md pitfall 18): "
        "exiting with the service's own exit code\n";
    (void)!::write(STDERR_FILENO, kLine, sizeof kLine - 1);
    ::_exit(rc);
  }
  ::signal(SIGABRT, SIG_DFL);
  ::raise(SIGABRT);
}

}  // namespace

namespace {

// One line per service for --help.
std::string Describe(const std::string& service) {
  static const std::map<std::string, std::string> kWhat{
      {"csi-capture", "publishes this robot's CSI records (kernel, .dat replay, simulator or loopback radio)"},
      {"pose-provider", "publishes this robot's antenna pose"},
      {"pairing-service", "joins forward and reverse CSI by packet id into motion windows"},
      {"aoa-engine", "answers bearing requests from the motion windows"},
      {"localizer", "localizes this robot from its bearings to neighbours with known positions"}};
  const auto it = kWhat.find(service);
  return "wsr-" + service + (it == kWhat.end() ? std::string() : ": " + it->second);
}

}  // namespace

int RunService(int argc, char** argv, const std::string& service, const AppFactory& make_app) {
  std::string config_path;
  std::string domain_text;
  std::string profiles;
  std::string level = "info";
  CLI::App cli{Describe(service), "wsr-" + service};
  cli.add_option("--config", config_path, "the robot's YAML config (docs/configuration.md)")
      ->envname("WSR_CONFIG")
      ->required();
  cli.add_option("--domain", domain_text,
                 "DDS domain id 0.." + std::to_string(dds::kMaxDomainId) + ", overrides dds.domain_id")
      ->envname("WSR_DDS_DOMAIN")
      ->check(CLI::Validator(
          [](std::string& text) {
            return dds::ParseDomainId(text)
                       ? std::string()
                       : "'" + text + "' (the flag or $WSR_DDS_DOMAIN) is not a DDS domain id 0.." +
                             std::to_string(dds::kMaxDomainId);
          },
          "0.." + std::to_string(dds::kMaxDomainId)));
  cli.add_option("--profiles", profiles, "Fast DDS XML profiles, overrides dds.profiles_file")
      ->envname("WSR_DDS_PROFILES_FILE");
  cli.add_option("--log-level", level, "log level (default info)")
      ->envname("WSR_LOG_LEVEL")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}, CLI::ignore_case));
  cli.set_version_flag("--version", "wsr-" + service + " " + WSR_VERSION);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print to stdout and exit 0; every usage error exits 2.
    return cli.exit(e) == 0 ? 0 : 2;
  }

  // Block the termination signals before any thread exists (DDS threads inherit the mask); one
  // thread waits for them and stops the app.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  if (kGuardStop) ::signal(SIGABRT, AbortWhileStopping);

  // One logger per service: the journal under systemd, else stderr text.
  const std::shared_ptr<spdlog::logger> logger = MakeServiceLogger(service, StderrIsJournal());
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::info);
  const FastDdsLogRoute fastdds_log(logger);

  SystemdNotifier notifier;
  std::unique_ptr<ServiceApp> app;
  try {
    const config::Node root = config::Node::LoadFile(config_path);
    config::RobotConfig robot = config::LoadRobotConfig(root);
    config::DdsConfig dds_config = config::LoadDdsConfig(root);
    ServiceContext context{service, root, std::move(robot), std::move(dds_config), logger, &notifier};
    if (!domain_text.empty()) context.dds.domain_id = *dds::ParseDomainId(domain_text);
    if (!profiles.empty()) context.dds.profiles_file = profiles;
    // A profiles file that cannot be used is a config error, found before the app starts anything.
    if (!context.dds.profiles_file.empty()) {
      dds::LoadProfilesFile(context.dds.profiles_file, context.dds.participant_profile);
    }
    logger->info("robot {} domain {} config {} transports {} security {}", context.robot.name, context.dds.domain_id,
                 config_path, context.dds.profiles_file.empty() ? "built-in loopback" : context.dds.profiles_file,
                 context.dds.security_enclave.empty() ? "off" : context.dds.security_enclave);
    app = make_app(context);
    for (const std::string& section : config::ServiceSections()) {
      if (section != config::SectionOf(service)) root.Skip(section);
    }
    root.Close();
  } catch (const config::ConfigError& e) {
    logger->error("config error: {}", e.what());
    return 2;
  } catch (const dds::ProfilesError& e) {
    FastDdsLogRoute::Flush();  // Fast DDS's own reasons first
    logger->error("config error: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    logger->error("startup failed: {}", e.what());
    return 1;
  }

  std::atomic<bool> done{false};
  std::thread signal_thread([&] {
    const timespec poll{0, 50 * 1000 * 1000};
    while (!done.load()) {
      const int sig = sigtimedwait(&signals, nullptr, &poll);
      if (sig == SIGINT || sig == SIGTERM) {
        g_stopping_exit_code = 0;  // a requested stop ends with 0
        if (kGuardStop) StartStopBudget();
        logger->info("signal {}: stopping", sig == SIGINT ? "SIGINT" : "SIGTERM");
        notifier.Stopping();
        app->Stop();
        return;
      }
    }
  });
  int rc = 1;
  try {
    rc = app->Run();
  } catch (const std::exception& e) {
    logger->error("failed: {}", e.what());
    rc = 1;
  }
  done = true;
  signal_thread.join();
  g_stopping_exit_code = rc;
  if (kGuardStop) StartStopBudget();
  app.reset();  // DDS entities go before the logger
  logger->info("stopped (exit {})", rc);
  return rc;
}

void KeepHeapWarm(std::size_t prefault_bytes) {
  mallopt(M_ARENA_MAX, 1);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  if (void* p = std::malloc(prefault_bytes)) {
    std::memset(p, 1, prefault_bytes);
    asm volatile("" : : "r"(p) : "memory");  // the stores must happen
    std::free(p);
  }
}

}  // namespace wsr::service
