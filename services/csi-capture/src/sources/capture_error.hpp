#pragma once
// Setup failures of the capture OS adaptors (socket, group join, capability, interface): the
// message names what is missing and how to fix it; the service reports it and exits non-zero.

#include <stdexcept>
#include <string>

namespace wsr::csi_capture {

class CaptureSetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wsr::csi_capture
