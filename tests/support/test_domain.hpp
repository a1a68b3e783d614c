#pragma once
// A DDS domain of this test process's own. ctest runs test processes in parallel and each may start a
// whole team on its domain; two on one domain hear each other (pid % 100, the earlier scheme, collided
// in about one full run in a few). A domain is claimed with an exclusive flock on
// /tmp/wsr-test-domain-<N>.lock, held until the process exits (the kernel drops it even after a crash),
// so no two live test processes — C++ or Python (tests/support/test_domain.py, the same files) — share one.

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace wsr::test {

inline constexpr int kFirstTestDomain = 1;
inline constexpr int kLastTestDomain = 101;  // the services' highest domain id

inline int ClaimTestDomain() {
  static const int domain = [] {
    const int n = kLastTestDomain - kFirstTestDomain + 1;
    const int start = static_cast<int>(::getpid() % n);  // spread the first tries
    for (int i = 0; i < n; ++i) {
      const int d = kFirstTestDomain + (start + i) % n;
      const std::string path = "/tmp/wsr-test-domain-" + std::to_string(d) + ".lock";
      const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
      if (fd < 0) continue;
      if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return d;  // fd stays open: the claim lasts the process
      ::close(fd);
    }
    throw std::runtime_error("no free DDS test domain in 1..101 (every /tmp/wsr-test-domain-*.lock is held)");
  }();
  return domain;
}

}  // namespace wsr::test
