#include "wsr/dds/codes.hpp"

#include <type_traits>

#include "wsr_idl/wsr_interfaces.h"

namespace wsr::dds {

// The enums restate the messages' constants (idl/wsr_msgs/msg/*.msg, the one source): checked here.
namespace {
namespace bearing = wsr_msgs::msg::Bearing_Constants;
namespace request = wsr_msgs::msg::BearingRequest_Constants;
namespace state = wsr_msgs::msg::ServiceStatus_Constants;
namespace csi = wsr_msgs::msg::CsiFrame_Constants;
template <typename E>
constexpr auto N(E e) {
  return static_cast<std::underlying_type_t<E>>(e);
}
static_assert(N(BearingCode::kOk) == bearing::STATUS_OK);
static_assert(N(BearingCode::kNoForwardPackets) == bearing::STATUS_NO_FORWARD_PACKETS);
static_assert(N(BearingCode::kNoReversePackets) == bearing::STATUS_NO_REVERSE_PACKETS);
static_assert(N(BearingCode::kNoPairs) == bearing::STATUS_NO_PAIRS);
static_assert(N(BearingCode::kTooFewPackets) == bearing::STATUS_TOO_FEW_PACKETS);
static_assert(N(BearingCode::kNoMotion) == bearing::STATUS_NO_MOTION);
static_assert(N(BearingCode::kTrajectoryGap) == bearing::STATUS_TRAJECTORY_GAP);
static_assert(N(BearingCode::kNoWindow) == bearing::STATUS_NO_WINDOW);
static_assert(N(BearingCode::kUnknownNeighbour) == bearing::STATUS_UNKNOWN_NEIGHBOUR);
static_assert(N(BearingCode::kTimeout) == bearing::STATUS_TIMEOUT);
static_assert(N(BearingCode::kBadRequest) == bearing::STATUS_BAD_REQUEST);
static_assert(N(BearingCode::kNeighbourStreamStopped) == bearing::STATUS_NEIGHBOUR_STREAM_STOPPED);
static_assert(N(BearingCode::kInternalError) == bearing::STATUS_INTERNAL_ERROR);
static_assert(N(BearingCode::kTooManyRequests) == bearing::STATUS_TOO_MANY_REQUESTS);
static_assert(N(RequestMode::kLatest) == request::MODE_LATEST);
static_assert(N(RequestMode::kNextMotion) == request::MODE_NEXT_MOTION);
static_assert(N(RequestMode::kTimeWindow) == request::MODE_TIME_WINDOW);
static_assert(N(ServiceState::kStarting) == state::STATE_STARTING);
static_assert(N(ServiceState::kRunning) == state::STATE_RUNNING);
static_assert(N(ServiceState::kDegraded) == state::STATE_DEGRADED);
static_assert(N(ServiceState::kFinished) == state::STATE_FINISHED);
static_assert(N(ServiceState::kStopping) == state::STATE_STOPPING);
static_assert(N(SourceKind::kNetlink) == csi::SOURCE_NETLINK);
static_assert(N(SourceKind::kDatReplay) == csi::SOURCE_DAT_REPLAY);
static_assert(N(SourceKind::kSimulated) == csi::SOURCE_SIMULATED);
static_assert(N(SourceKind::kLoopbackRadio) == csi::SOURCE_LOOPBACK_RADIO);
}  // namespace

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
    case BearingCode::kTooManyRequests:
      return "TOO_MANY_REQUESTS";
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
    case BearingCode::kTooManyRequests:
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
