#include "wsr/service/service_main.hpp"

#include <malloc.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>

#include <spdlog/sinks/stdout_sinks.h>
#include <systemd/sd-daemon.h>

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
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ping_ >= watchdog_period_ / 2) {
    sd_notify(0, "WATCHDOG=1");
    last_ping_ = now;
  }
}

dds::ParticipantOptions ServiceContext::ParticipantOptions() const {
  dds::ParticipantOptions o;
  o.domain_id = dds.domain_id;
  o.name = "wsr/" + robot.name + "/" + service;
  o.profiles_file = dds.profiles_file;
  o.participant_profile = dds.participant_profile;
  o.max_initial_peers_range = dds.max_initial_peers_range;
  return o;
}

namespace {

const char* Env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

void Usage(const std::string& service) {
  std::fprintf(stderr,
               "usage: wsr-%s --config FILE [--domain N] [--profiles FILE] [--log-level LEVEL]\n"
               "  --config FILE     the robot's YAML config (env WSR_CONFIG)\n"
               "  --domain N        DDS domain id 0..101, overrides dds.domain_id (env WSR_DDS_DOMAIN)\n"
               "  --profiles FILE   Fast DDS XML profiles, overrides dds.profiles_file (env WSR_DDS_PROFILES_FILE)\n"
               "  --log-level L     trace|debug|info|warn|error (env WSR_LOG_LEVEL, default info)\n",
               service.c_str());
}

}  // namespace

int RunService(int argc, char** argv, const std::string& service, const AppFactory& make_app) {
  std::string config_path = Env("WSR_CONFIG") ? Env("WSR_CONFIG") : "";
  std::string domain_text = Env("WSR_DDS_DOMAIN") ? Env("WSR_DDS_DOMAIN") : "";
  std::string profiles = Env("WSR_DDS_PROFILES_FILE") ? Env("WSR_DDS_PROFILES_FILE") : "";
  std::string level = Env("WSR_LOG_LEVEL") ? Env("WSR_LOG_LEVEL") : "info";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= argc) return false;
      *out = argv[++i];
      return true;
    };
    bool ok = true;
    if (a == "--config")
      ok = value(&config_path);
    else if (a == "--domain")
      ok = value(&domain_text);
    else if (a == "--profiles")
      ok = value(&profiles);
    else if (a == "--log-level")
      ok = value(&level);
    else if (a == "-h" || a == "--help") {
      Usage(service);
      return 0;
    } else
      ok = false;
    if (!ok) {
      std::fprintf(stderr, "wsr-%s: bad argument '%s'\n", service.c_str(), a.c_str());
      Usage(service);
      return 2;
    }
  }
  if (config_path.empty()) {
    std::fprintf(stderr, "wsr-%s: --config is required\n", service.c_str());
    Usage(service);
    return 2;
  }

  // Block the termination signals before any thread exists (DDS threads inherit the mask); one
  // thread waits for them and stops the app.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  // One logger per service, to stderr (journald adds time and unit).
  auto logger = std::make_shared<spdlog::logger>(service, std::make_shared<spdlog::sinks::stderr_sink_mt>());
  logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %n[%P] %l: %v");
  logger->set_level(spdlog::level::from_str(level));
  logger->flush_on(spdlog::level::info);

  SystemdNotifier notifier;
  std::unique_ptr<ServiceApp> app;
  try {
    const config::Node root = config::Node::LoadFile(config_path);
    config::RobotConfig robot = config::LoadRobotConfig(root);
    config::DdsConfig dds_config = config::LoadDdsConfig(root);
    ServiceContext context{service, root, std::move(robot), std::move(dds_config), logger, &notifier};
    if (!domain_text.empty()) {
      const auto d = dds::ParseDomainId(domain_text);
      if (!d) {
        const std::string why = "--domain (or $WSR_DDS_DOMAIN): '" + domain_text + "' is not a domain id 0.." +
                                std::to_string(dds::kMaxDomainId);
        throw config::ConfigError(config::ConfigErrorKind::kInvalidValue, why);
      }
      context.dds.domain_id = *d;
    }
    if (!profiles.empty()) context.dds.profiles_file = profiles;
    logger->info("robot {} domain {} config {} transports {}", context.robot.name, context.dds.domain_id, config_path,
                 context.dds.profiles_file.empty() ? "built-in loopback" : context.dds.profiles_file);
    app = make_app(context);
    for (const std::string& section : config::ServiceSections()) {
      if (section != config::SectionOf(service)) root.Skip(section);
    }
    root.Close();
  } catch (const config::ConfigError& e) {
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
