#pragma once
// Numeric codes carried in the wire types, as enums. The messages' constants (idl/wsr_msgs/msg/*.msg) are the
// source; codes.cpp checks every value against them at compile time.

#include <cstdint>
#include <optional>
#include <string>

#include "wsr/pipeline/bearing_pipeline.hpp"

namespace wsr::dds {

// Bearing.status / LinkWindow.status. 1..6 are wsr::pipeline::BearingStatus + 0 (the core's failure reasons);
// 20+ are failures of the distributed system.
enum class BearingCode : int32_t {
  kOk = 0,
  kNoForwardPackets = 1,
  kNoReversePackets = 2,
  kNoPairs = 3,
  kTooFewPackets = 4,
  kNoMotion = 5,
  kTrajectoryGap = 6,
  kNoWindow = 20,                // no complete motion window for this link (yet)
  kUnknownNeighbour = 21,        // not a neighbour in the robot's configuration
  kTimeout = 22,                 // request deadline passed before a window completed
  kBadRequest = 23,              // malformed request (empty robot, bad window ...)
  kNeighbourStreamStopped = 24,  // the neighbour's CSI stream went silent during the window
  kInternalError = 25,
  kTooManyRequests = 26,  // the requesting participant holds aoa_engine.max_pending_per_participant requests
};
const char* ToString(BearingCode code);
BearingCode FromCore(pipeline::BearingStatus status);
// The code with this number; nullopt for a number that is none of the above.
std::optional<BearingCode> BearingCodeOf(int32_t code);

enum class RequestMode : uint8_t { kLatest = 0, kNextMotion = 1, kTimeWindow = 2 };

enum class ServiceState : uint8_t {
  kStarting = 0,
  kRunning = 1,
  kDegraded = 2,
  kFinished = 3,  // a finite source (replay) has delivered everything
  kStopping = 4,
};
const char* ToString(ServiceState state);

enum class SourceKind : uint8_t { kNetlink = 0, kDatReplay = 1, kSimulated = 2, kLoopbackRadio = 3 };

}  // namespace wsr::dds
