#pragma once
// Conversions between core types (wsr::) and the IDL types (wsr_msgs::msg::, geometry_msgs::msg:: ...).
// The only place where the two meet: services hand core values in and get core values out, and never
// read a wire field themselves. FromX functions validate and return an error string naming the field
// instead of throwing: the services log, count and drop such samples.

#include <array>
#include <complex>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wsr/capture/channel_token.hpp"
#include "wsr/capture/csi_source.hpp"
#include "wsr/csi/csi_record.hpp"
#include "wsr/dds/codes.hpp"
#include "wsr/localization/link_bearing.hpp"
#include "wsr/localization/ray_intersection.hpp"
#include "wsr/pairing/link_window.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"
#include "wsr/trajectory/trajectory.hpp"
#include "wsr_idl/wsr_interfacesPubSubTypes.h"

namespace wsr::dds {

// ---- time --------------------------------------------------------------------------------------
// Seconds → ROS Time. The nanoseconds are chosen so that FromTimeMsg(ToTimeMsg(t)) == t bit for bit
// whenever such a value exists (it does for every t with a µs or ns decimal fraction in the dataset),
// so poses and CSI times survive the wire exactly and the DDS pipeline reproduces the offline numbers.
// A time that is not finite or outside Time's int32 seconds converts to the zero time.
builtin_interfaces::msg::Time ToTimeMsg(double t_s);
double FromTimeMsg(const builtin_interfaces::msg::Time& t);
// Integer nanoseconds (wall clock) ↔ Time, exact both ways (nanosec in [0, 1e9), also before 1970).
builtin_interfaces::msg::Time TimeFromNs(int64_t ns);
int64_t TimeToNs(const builtin_interfaces::msg::Time& t);
builtin_interfaces::msg::Time WallClockNow();

// ---- CSI ---------------------------------------------------------------------------------------
// A 0xBB connector message into a CsiFrame: the body is decoded once so that the header fields are
// filled in; nullopt (and 'error') when the body does not decode.
std::optional<wsr_msgs::msg::CsiFrame> ToCsiFrameMsg(const capture::ConnectorMessage& message, const std::string& robot,
                                                     const std::string& frame_id, uint32_t frame_seq, SourceKind source,
                                                     std::string* error);
// Decodes the payload and checks it against the header fields (packet id, MAC, Nrx/Ntx).
struct CsiFrameDecode {
  std::string robot;       // the capturing robot the frame claims (always set)
  uint32_t frame_seq = 0;  // the publisher's counter (always set)
  std::optional<csi::CsiRecord> record;
  std::string error;  // names the field: "payload: kLenMismatch ...", "packet_id 12 != payload 13"
};
CsiFrameDecode FromCsiFrameMsg(const wsr_msgs::msg::CsiFrame& frame);

// ---- poses -------------------------------------------------------------------------------------
// Orientation identity when the sample has none (mocap position-only rows).
geometry_msgs::msg::PoseStamped ToPoseMsg(const trajectory::PoseSample& pose, const std::string& frame_id);
// Rejects positions not finite or beyond ±trajectory::kMaxAbsPositionM (1e4 m) on any axis and a non-unit
// quaternion (|q| outside [0.9, 1.1]); a zero quaternion is accepted as "no orientation". Time and speed
// plausibility need the stream and the receiver's clock: trajectory::PoseGate, in the consumer.
std::optional<trajectory::PoseSample> FromPoseMsg(const geometry_msgs::msg::PoseStamped& msg, std::string* error);
std::optional<trajectory::PoseSample> FromOdometryMsg(const nav_msgs::msg::Odometry& msg, std::string* error);

// ---- link windows (pairing-service → aoa-engine) ----------------------------------------------
// LinkWindow.status carries BearingCode 0, 1 (NO_FORWARD_PACKETS) or 24 (NEIGHBOUR_STREAM_STOPPED).
BearingCode ToBearingCode(pairing::LinkStatus status);
wsr_msgs::msg::LinkWindow ToLinkWindowMsg(const pairing::LinkWindow& window);
// Rejects sequences of the wrong size, non-finite times, products and poses, poses out of time order,
// a pair inside the trajectory's span without a finite position, any position beyond ±1e4 m, and an
// unknown status.
std::optional<pairing::LinkWindow> FromLinkWindowMsg(const wsr_msgs::msg::LinkWindow& msg, std::string* error);

// ---- results -----------------------------------------------------------------------------------
struct BearingContext {
  uint32_t request_id = 0;
  std::string requester;
  std::string robot;
  std::string neighbour;
  uint32_t window_id = 0;
  double window_start_s = 0.0;
  double window_end_s = 0.0;
  int64_t last_packet_received_ns = 0;
  std::string frame_id = "odom";  // the trajectory's frame (REP-105)
};
wsr_msgs::msg::Bearing ToBearingMsg(const BearingContext& context, const pipeline::BearingEstimate& estimate,
                                    const pipeline::LinkAperture& aperture, double compute_time_ms);
// A failure answer (status != 0): no angles, the reason in status_message.
wsr_msgs::msg::Bearing ToBearingFailure(const BearingContext& context, BearingCode code, const std::string& message);
wsr_msgs::msg::AoaProfile ToAoaProfileMsg(const BearingContext& context, const aoa::AoaProfile& profile);

// Which robot and window a localization is for, in which frame (the neighbours' positions' frame, REP-105
// `map` by default) and at which instant (the window's start: the pose the rays are solved for).
struct LocalizationContext {
  std::string robot;
  uint32_t window_id = 0;
  std::string frame_id = "map";
  double stamp_s = 0.0;  // robot clock
};
wsr_msgs::msg::Localization ToLocalizationMsg(const LocalizationContext& context,
                                              const localization::LocalizationResult& result,
                                              const std::vector<std::string>& neighbours_used);
geometry_msgs::msg::PoseWithCovarianceStamped ToPoseEstimateMsg(const LocalizationContext& context,
                                                                const localization::LocalizationResult& result);

// ---- requests, bearings, heartbeats as their consumers read them --------------------------------
struct BearingRequestData {
  uint32_t request_id = 0;
  std::string requester;
  std::string robot;      // the moving robot asked
  std::string neighbour;  // "" = every neighbour
  RequestMode mode = RequestMode::kLatest;
  int64_t sent_ns = 0;          // header.stamp (wall clock): the origin of timeout_s and of mode kNextMotion
  double window_start_s = 0.0;  // mode kTimeWindow: the interval the window must overlap (robot clock)
  double window_end_s = 0.0;
  bool want_profile = false;
  double timeout_s = 0.0;  // 0 = the engine's default
};
// The longest a request may wait for its answer, s (a bound on how long a pending slot can be held).
inline constexpr double kMaxRequestTimeoutS = 3600.0;
// Rejects an empty or invalid robot name, an invalid neighbour name, an unknown mode, timeout_s outside
// [0, kMaxRequestTimeoutS], a stamp with nanosec >= 1e9 and (mode kTimeWindow) window_end before window_start.
std::optional<BearingRequestData> FromBearingRequestMsg(const wsr_msgs::msg::BearingRequest& msg, std::string* error);

// Rejects an invalid robot name, an unknown status code and, for a computed bearing, an invalid
// neighbour name and angles, variance and positions that are not finite or out of range (±1e4 m). A failure
// answer converts with ok = false and its neighbour as sent (the request's, possibly "").
std::optional<localization::LinkBearing> FromBearingMsg(const wsr_msgs::msg::Bearing& msg, std::string* error);

struct ServiceStatusData {
  std::string robot;
  std::string service;  // "csi-capture", ...
  ServiceState state = ServiceState::kStarting;
  uint64_t published = 0;  // samples written so far; final once the state is kFinished
  // csi-capture: frames published per transmitter, for each configured neighbour's MAC
  // (PublishedFromCounter), so that a reader filtered to one transmitter knows when it has them all.
  std::map<csi::MacAddress, uint64_t> published_from;
};
// The name of csi-capture's status counter of frames published from transmitter 'mac':
// "published_from:00:21:6A:3F:17:5A".
std::string PublishedFromCounter(const csi::MacAddress& mac);
// Rejects an invalid robot name, an empty service name and an unknown state.
std::optional<ServiceStatusData> FromServiceStatusMsg(const wsr_msgs::msg::ServiceStatus& msg, std::string* error);

// ---- requester token (csi-capture ↔ csi-capture) ----------------------------------------------
// One arbiter sample on rt/wsr/requester_token. The header is stamped with 'stamp_wall_ns' (the
// sender's wall clock, information only) and names the sender; the lease travels in whole µs, held
// to the u32 field's 0 .. 4295 s (leases are at most a minute).
wsr_msgs::msg::RequesterToken ToTokenMsg(const capture::TokenMessage& message, int64_t stamp_wall_ns);
// nullopt (and 'error' set) for a sample no requester could have sent: an empty sender, an origin
// other than FREE, CLAIM or HANDOVER.
std::optional<capture::TokenMessage> FromTokenMsg(const wsr_msgs::msg::RequesterToken& msg, std::string* error);

}  // namespace wsr::dds
