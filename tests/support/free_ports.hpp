#pragma once
// UDP ports on 127.0.0.1 for tests that need fixed port numbers (the loopback radio's air).
//
// Never from the kernel's ephemeral range (32768-60999 on Linux): any socket on the machine (a DDS
// participant, a resolver) may be handed one of those at any moment, so a port "nobody has bound" there
// can be taken between the check and the use. Above it (61000-65535) only explicit binds land, and each
// block is checked free by binding every port of it once.
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace wsr::test {

inline bool UdpPortFree(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

// The first free block of 'size' consecutive ports, searched from a place that depends on this process
// and 'salt' (so concurrent tests start apart).
inline int FreeUdpPortBlock(int size, int salt = 1) {
  constexpr int kFirst = 61000, kLast = 65535;
  const int blocks = (kLast - kFirst + 1) / size;
  const int start = static_cast<int>((static_cast<long>(::getpid()) * salt) % blocks);
  for (int i = 0; i < blocks; ++i) {
    const int base = kFirst + ((start + i) % blocks) * size;
    bool free = true;
    for (int p = base; p < base + size && free; ++p) free = UdpPortFree(p);
    if (free) return base;
  }
  throw std::runtime_error("no free block of " + std::to_string(size) + " UDP ports in 61000-65535");
}

}  // namespace wsr::test
