#include "radio/mon0_injector.hpp"

#include <arpa/inet.h>
#include <linux/capability.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "sources/capabilities.hpp"
#include "sources/capture_error.hpp"
#include "wsr/capture/mpdu.hpp"

namespace wsr::csi_capture {

Mon0PacketSocketInjector::Mon0PacketSocketInjector(const std::string& interface_name) : interface_(interface_name) {
  const unsigned index = ::if_nametoindex(interface_name.c_str());
  if (index == 0) {
    throw CaptureSetupError("injector: no interface '" + interface_name +
                            "' (create it with `iw dev <wlp*> interface add mon0 type monitor`)");
  }
  fd_ = ::socket(AF_PACKET, SOCK_RAW | SOCK_CLOEXEC, htons(ETH_P_ALL));
  if (fd_ < 0) {
    const int e = errno;
    if (e == EPERM || e == EACCES) {
      RequireEffectiveCapabilities({CAP_NET_RAW}, "to inject frames on " + interface_name);
    }
    throw CaptureSetupError("injector: AF_PACKET socket: " + std::string(std::strerror(e)));
  }
  sockaddr_ll addr{};
  addr.sll_family = AF_PACKET;
  addr.sll_protocol = htons(ETH_P_ALL);
  addr.sll_ifindex = static_cast<int>(index);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw CaptureSetupError("injector: bind to " + interface_name + ": " + std::strerror(e));
  }
  buffer_ = capture::BuildInjectionRadiotap();
}

Mon0PacketSocketInjector::~Mon0PacketSocketInjector() {
  if (fd_ >= 0) ::close(fd_);
}

bool Mon0PacketSocketInjector::Inject(const std::vector<uint8_t>& frame_with_fcs) {
  if (frame_with_fcs.size() < capture::kFcsBytes) return false;
  const std::size_t radiotap = buffer_[2] | (buffer_[3] << 8);
  buffer_.resize(radiotap);
  // The NIC appends the FCS: hand over everything before it.
  buffer_.insert(buffer_.end(), frame_with_fcs.begin(), frame_with_fcs.end() - capture::kFcsBytes);
  const ssize_t n = ::send(fd_, buffer_.data(), buffer_.size(), 0);
  if (n != static_cast<ssize_t>(buffer_.size())) {
    ++failures_;
    return false;
  }
  return true;
}

}  // namespace wsr::csi_capture
