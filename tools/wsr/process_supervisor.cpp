#include "process_supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "wsr/core/clock.hpp"

namespace wsr::cli {
namespace {

namespace fs = std::filesystem;

int ExitCodeOf(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

pid_t Spawn(const std::vector<std::string>& argv, const std::string& log_path,
            const std::vector<std::string>& unset_env) {
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed for " + argv.front());
  if (pid == 0) {
    // Die with the demo: a demo ended by SIGTERM or SIGKILL (a harness's timeout, a soak's stop)
    // otherwise left its whole team running. SIGTERM lets a service stop cleanly; the parent may
    // already be gone by now, hence the check after the prctl.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) std::_Exit(128 + SIGTERM);
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    // The parent's signal mask must not leak into the child.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    for (const std::string& name : unset_env) ::unsetenv(name.c_str());
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    std::_Exit(127);
  }
  return pid;
}

}  // namespace

ProcessSupervisor::~ProcessSupervisor() { StopAll(3.0); }

void ProcessSupervisor::Start(const std::string& name, const std::vector<std::string>& argv,
                              const std::string& log_path, const std::vector<std::string>& unset_env, int stop_signal) {
  Child c;
  c.name = name;
  c.log_path = log_path;
  c.stop_signal = stop_signal;
  c.pid = Spawn(argv, log_path, unset_env);
  children_.push_back(c);
}

std::optional<ProcessSupervisor::Child> ProcessSupervisor::FirstEnded() {
  for (Child& c : children_) {
    int status = 0;
    if (c.pid > 0 && ::waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.pid = -1;
      c.exit_code = ExitCodeOf(status);
      return c;
    }
  }
  return std::nullopt;
}

bool ProcessSupervisor::Kill(const std::string& name) {
  for (Child& c : children_) {
    if (c.name != name || c.pid <= 0) continue;
    ::kill(c.pid, SIGKILL);
    int status = 0;
    ::waitpid(c.pid, &status, 0);
    c.pid = -1;
    c.exit_code = 0;  // killed on purpose
    return true;
  }
  return false;
}

void ProcessSupervisor::StopAll(double grace_s) {
  for (const Child& c : children_) {
    if (c.pid > 0) ::kill(c.pid, c.stop_signal);
  }
  const int64_t start_ns = MonotonicNs();
  const auto since_start_s = [&] { return (MonotonicNs() - start_ns) * 1e-9; };
  for (Child& c : children_) {
    if (c.pid <= 0) continue;
    int status = 0;
    while (true) {
      if (::waitpid(c.pid, &status, WNOHANG) == c.pid) {
        c.exit_code = ExitCodeOf(status);
        break;
      }
      if (since_start_s() > grace_s) {
        ::kill(c.pid, SIGKILL);
        ::waitpid(c.pid, &status, 0);
        c.exit_code = 128 + SIGKILL;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    c.stop_s = since_start_s();
    c.pid = -1;
  }
}

int RunToEnd(const std::vector<std::string>& argv, const std::string& log_path) {
  const pid_t pid = Spawn(argv, log_path, {});
  int status = 0;
  ::waitpid(pid, &status, 0);
  return ExitCodeOf(status);
}

std::string FindInPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
    const std::string dir = dirs.substr(begin, end - begin);
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    begin = end + 1;
  }
  return "";
}

std::string SelfPath() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : self.string();
}

std::string SelfDir() {
  const std::string self = SelfPath();
  return self.empty() ? std::string(".") : fs::path(self).parent_path().string();
}

std::string FindService(const std::string& svc) {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("WSR_SERVICES_DIR")) {
    candidates.push_back(std::string(env) + "/wsr-" + svc);
    candidates.push_back(std::string(env) + "/" + svc + "/wsr-" + svc);
  }
  const std::string self = SelfDir();
  candidates.push_back(self + "/wsr-" + svc);
  candidates.push_back(self + "/../../services/" + svc + "/wsr-" + svc);
  for (const auto& c : candidates) {
    if (::access(c.c_str(), X_OK) == 0) return c;
  }
  throw std::runtime_error("cannot find wsr-" + svc +
                           " (looked next to wsr and in the build tree; set WSR_SERVICES_DIR)");
}

}  // namespace wsr::cli
