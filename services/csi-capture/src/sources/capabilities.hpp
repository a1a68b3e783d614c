#pragma once
// csi-capture runs with CAP_NET_ADMIN (join the connector group) and CAP_NET_RAW (inject on mon0)
// only, never as root. This checks the process's effective set with capget(2) (no libcap) and
// produces an error that names the missing capability and how to grant it.

#include <string>
#include <vector>

namespace wsr::csi_capture {

std::string CapabilityName(int cap);  // "CAP_NET_ADMIN", ...

struct CapabilityCheck {
  std::vector<int> missing;
  std::string message;  // empty when nothing is missing
  bool ok() const { return missing.empty(); }
};

// 'purpose' is appended to the message, e.g. "to join netlink connector group 26".
CapabilityCheck CheckEffectiveCapabilities(const std::vector<int>& caps, const std::string& purpose);
// Throws CaptureSetupError with CheckEffectiveCapabilities' message.
void RequireEffectiveCapabilities(const std::vector<int>& caps, const std::string& purpose);

// Test seam: removes 'cap' from this process's effective set (it stays permitted). Returns false
// when capset fails.
bool DropEffectiveCapability(int cap);

}  // namespace wsr::csi_capture
