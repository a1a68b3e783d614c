#pragma once
// Child processes of `wsr demo`: started with their output in a log file, watched, signalled and
// stopped, their exit codes collected. Whatever still runs when the supervisor goes is stopped.

#include <sys/types.h>

#include <csignal>
#include <optional>
#include <string>
#include <vector>

namespace wsr::cli {

class ProcessSupervisor {
 public:
  struct Child {
    std::string name;  // "rx/aoa-engine"
    std::string log_path;
    pid_t pid = -1;             // -1 once it has ended
    int exit_code = -1;         // 128 + signal when a signal ended it; -1 while it runs
    double stop_s = 0.0;        // how long it took to stop after StopAll began
    int stop_signal = SIGTERM;  // what StopAll sends first (SIGINT for a program that exits 0 only on it)
  };

  ProcessSupervisor() = default;
  ProcessSupervisor(const ProcessSupervisor&) = delete;
  ProcessSupervisor& operator=(const ProcessSupervisor&) = delete;
  ~ProcessSupervisor();

  // Starts argv[0] (a path) with 'argv', stdout and stderr into 'log_path', an empty signal mask and
  // without the environment variables 'unset_env'; the child gets SIGTERM when this process dies, so
  // a demo killed from outside leaves nothing running. Call from the thread that outlives the
  // children (the parent-death signal follows the forking thread). StopAll stops it with
  // 'stop_signal' first. Throws std::runtime_error when fork fails.
  void Start(const std::string& name, const std::vector<std::string>& argv, const std::string& log_path,
             const std::vector<std::string>& unset_env = {}, int stop_signal = SIGTERM);
  // The first child that has ended on its own (its exit code collected); nullopt while all run.
  std::optional<Child> FirstEnded();
  // SIGKILLs the running child 'name' and reaps it; a kill on purpose counts as a clean stop
  // (exit code 0). False when no such child runs.
  bool Kill(const std::string& name);
  // Its stop signal (SIGTERM) to every running child; SIGKILL to those still running after 'grace_s'.
  void StopAll(double grace_s);
  const std::vector<Child>& children() const { return children_; }

 private:
  std::vector<Child> children_;
};

// The executable 'name' in $PATH, or "" when none is.
std::string FindInPath(const std::string& name);

// Runs 'argv' to its end (output into 'log_path') and returns its exit code (128 + signal).
int RunToEnd(const std::vector<std::string>& argv, const std::string& log_path);

// This executable's path (/proc/self/exe) and its directory.
std::string SelfPath();
std::string SelfDir();

// A service's executable: $WSR_SERVICES_DIR/wsr-<svc> or .../<svc>/wsr-<svc>, next to `wsr` (installed),
// or <build>/services/<svc>/wsr-<svc> (build tree). Throws std::runtime_error when none exists.
std::string FindService(const std::string& svc);

}  // namespace wsr::cli
