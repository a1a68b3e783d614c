#include "sources/capabilities.hpp"

#include <linux/capability.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "sources/capture_error.hpp"

namespace wsr::csi_capture {
namespace {

bool GetCaps(__user_cap_data_struct data[2]) {
  __user_cap_header_struct header{};
  header.version = _LINUX_CAPABILITY_VERSION_3;
  header.pid = 0;
  return ::syscall(SYS_capget, &header, data) == 0;
}

}  // namespace

std::string CapabilityName(int cap) {
  switch (cap) {
    case CAP_NET_ADMIN:
      return "CAP_NET_ADMIN";
    case CAP_NET_RAW:
      return "CAP_NET_RAW";
    case CAP_SYS_NICE:
      return "CAP_SYS_NICE";
    case CAP_SYS_ADMIN:
      return "CAP_SYS_ADMIN";
    default:
      return "capability " + std::to_string(cap);
  }
}

CapabilityCheck CheckEffectiveCapabilities(const std::vector<int>& caps, const std::string& purpose) {
  CapabilityCheck check;
  __user_cap_data_struct data[2]{};
  if (!GetCaps(data)) {
    check.missing = caps;
    check.message = std::string("capget failed: ") + std::strerror(errno);
    return check;
  }
  for (int cap : caps) {
    const bool effective = (data[cap / 32].effective >> (cap % 32)) & 1u;
    if (!effective) check.missing.push_back(cap);
  }
  if (!check.missing.empty()) {
    std::string names, lower;
    for (int cap : check.missing) {
      names += (names.empty() ? "" : ", ") + CapabilityName(cap);
      std::string n = CapabilityName(cap);
      for (char& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      lower += (lower.empty() ? "" : ",") + n;
    }
    check.message = "missing " + names + " " + purpose + "; grant it without root, e.g. `sudo setcap " + lower +
                    "+ep <binary>` or AmbientCapabilities=" + names + " in the systemd unit";
  }
  return check;
}

void RequireEffectiveCapabilities(const std::vector<int>& caps, const std::string& purpose) {
  const CapabilityCheck c = CheckEffectiveCapabilities(caps, purpose);
  if (!c.ok()) throw CaptureSetupError(c.message);
}

bool DropEffectiveCapability(int cap) {
  __user_cap_header_struct header{};
  header.version = _LINUX_CAPABILITY_VERSION_3;
  header.pid = 0;
  __user_cap_data_struct data[2]{};
  if (::syscall(SYS_capget, &header, data) != 0) return false;
  data[cap / 32].effective &= ~(1u << (cap % 32));
  return ::syscall(SYS_capset, &header, data) == 0;
}

}  // namespace wsr::csi_capture
