#include "wsr/dds/codes.hpp"

namespace wsr::dds {

const char* ToString(BearingCode code) {
  switch (code) {
    case BearingCode::kOk:
      return "OK";
    case BearingCode::kNoForwardPackets:
      return "NO_FORWARD_PACKETS";
    case BearingCode::kNoReversePackets:
      return "NO_REVERSE_PACKETS";
    case BearingCode::kNoPairs:
      return "NO_PAIRS";
    case BearingCode::kTooFewPackets:
      return "TOO_FEW_PACKETS";
    case BearingCode::kNoMotion:
      return "NO_MOTION";
    case BearingCode::kTrajectoryGap:
      return "TRAJECTORY_GAP";
    case BearingCode::kNoWindow:
      return "NO_WINDOW";
    case BearingCode::kUnknownNeighbour:
      return "UNKNOWN_NEIGHBOUR";
    case BearingCode::kTimeout:
      return "TIMEOUT";
    case BearingCode::kBadRequest:
      return "BAD_REQUEST";
    case BearingCode::kNeighbourStreamStopped:
      return "NEIGHBOUR_STREAM_STOPPED";
    case BearingCode::kInternalError:
      return "INTERNAL_ERROR";
  }
  return "UNKNOWN";
}

BearingCode FromCore(pipeline::BearingStatus status) {
  switch (status) {
    case pipeline::BearingStatus::kOk:
      return BearingCode::kOk;
    case pipeline::BearingStatus::kNoForwardPackets:
      return BearingCode::kNoForwardPackets;
    case pipeline::BearingStatus::kNoReversePackets:
      return BearingCode::kNoReversePackets;
    case pipeline::BearingStatus::kNoPairs:
      return BearingCode::kNoPairs;
    case pipeline::BearingStatus::kTooFewPackets:
      return BearingCode::kTooFewPackets;
    case pipeline::BearingStatus::kNoMotion:
      return BearingCode::kNoMotion;
    case pipeline::BearingStatus::kTrajectoryGap:
      return BearingCode::kTrajectoryGap;
  }
  return BearingCode::kInternalError;
}

std::optional<BearingCode> BearingCodeOf(int32_t code) {
  const auto c = static_cast<BearingCode>(code);
  switch (c) {
    case BearingCode::kOk:
    case BearingCode::kNoForwardPackets:
    case BearingCode::kNoReversePackets:
    case BearingCode::kNoPairs:
    case BearingCode::kTooFewPackets:
    case BearingCode::kNoMotion:
    case BearingCode::kTrajectoryGap:
    case BearingCode::kNoWindow:
    case BearingCode::kUnknownNeighbour:
    case BearingCode::kTimeout:
    case BearingCode::kBadRequest:
    case BearingCode::kNeighbourStreamStopped:
    case BearingCode::kInternalError:
      return c;
  }
  return std::nullopt;
}

const char* ToString(ServiceState state) {
  switch (state) {
    case ServiceState::kStarting:
      return "STARTING";
    case ServiceState::kRunning:
      return "RUNNING";
    case ServiceState::kDegraded:
      return "DEGRADED";
    case ServiceState::kFinished:
      return "FINISHED";
    case ServiceState::kStopping:
      return "STOPPING";
  }
  return "UNKNOWN";
}

}  // namespace wsr::dds
