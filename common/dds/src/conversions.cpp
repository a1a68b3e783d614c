#include "wsr/dds/conversions.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <string_view>

#include "wsr/core/angles.hpp"
#include "wsr/core/constants.hpp"
#include "wsr/core/statistics.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/topics.hpp"
#include "wsr/trajectory/plausibility.hpp"

namespace wsr::dds {
namespace {

constexpr std::string_view kPublishedFromPrefix = "published_from:";

bool Finite3(double x, double y, double z) { return std::isfinite(x) && std::isfinite(y) && std::isfinite(z); }

// Finite and within the positions bound (wsr/trajectory/plausibility.hpp: 1e4 m).
bool InBounds3(double x, double y, double z) {
  return trajectory::PositionWithinBounds(Eigen::Vector3d(x, y, z), trajectory::kMaxAbsPositionM);
}
const std::string kBoundText = "beyond |1e4| m";

std::string Upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

// ---- time --------------------------------------------------------------------------------------

double FromTimeMsg(const builtin_interfaces::msg::Time& t) {
  return static_cast<double>(t.sec()) + static_cast<double>(t.nanosec()) * 1e-9;
}

builtin_interfaces::msg::Time ToTimeMsg(double t_s) {
  builtin_interfaces::msg::Time out;
  if (!std::isfinite(t_s)) return out;
  double sec = std::floor(t_s);
  int64_t ns = std::llround((t_s - sec) * 1e9);
  // One ulp of a 2021 epoch time is ~240 ns: search the neighbourhood for the exact round trip.
  int64_t best = ns;
  for (int64_t d = 0; d <= 300; ++d) {
    bool found = false;
    for (int64_t cand : {ns - d, ns + d}) {
      if (cand < 0 || cand >= 1000000000) continue;
      if (sec + static_cast<double>(cand) * 1e-9 == t_s) {
        best = cand;
        found = true;
        break;
      }
    }
    if (found) break;
  }
  if (best >= 1000000000) {
    best -= 1000000000;
    sec += 1.0;
  }
  // Time's seconds are an int32: beyond them (after 2038, or a trajectory file's 1e300) the zero time, as
  // for a non-finite one; a cast would be undefined.
  if (sec < std::numeric_limits<int32_t>::min() || sec > std::numeric_limits<int32_t>::max()) return out;
  out.sec(static_cast<int32_t>(sec));
  out.nanosec(static_cast<uint32_t>(best < 0 ? 0 : best));
  return out;
}

builtin_interfaces::msg::Time TimeFromNs(int64_t ns) {
  // Floor division: nanosec stays in [0, 1e9) before 1970 too.
  int64_t sec = ns / 1000000000;
  int64_t rem = ns % 1000000000;
  if (rem < 0) {
    rem += 1000000000;
    --sec;
  }
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<int32_t>(sec));
  t.nanosec(static_cast<uint32_t>(rem));
  return t;
}

int64_t TimeToNs(const builtin_interfaces::msg::Time& t) {
  return static_cast<int64_t>(t.sec()) * 1000000000 + t.nanosec();
}

builtin_interfaces::msg::Time WallClockNow() { return TimeFromNs(WallClockNs()); }

// ---- CSI ---------------------------------------------------------------------------------------

std::optional<wsr_msgs::msg::CsiFrame> ToCsiFrameMsg(const capture::ConnectorMessage& message, const std::string& robot,
                                                     const std::string& frame_id, uint32_t frame_seq, SourceKind source,
                                                     std::string* error) {
  if (message.code != csi::kBfeeCode) {
    if (error) *error = "connector code " + std::to_string(message.code) + " is not a CSI record (0xBB)";
    return std::nullopt;
  }
  const csi::DecodeResult decoded = csi::DecodeRecordBody(message.body.data(), message.body.size());
  if (!decoded.record) {
    if (error)
      *error = std::string("payload: ") + (decoded.error ? ToString(*decoded.error) : "?") + " " + decoded.detail;
    return std::nullopt;
  }
  const csi::CsiRecord& r = *decoded.record;
  wsr_msgs::msg::CsiFrame f;
  builtin_interfaces::msg::Time host;
  if (r.format == csi::RecordFormat::kWsr) {
    host.sec(static_cast<int32_t>(r.host_time_sec));
    host.nanosec(r.host_time_usec * 1000u);
  } else {
    host = TimeFromNs(message.host_realtime_ns);
  }
  f.header().stamp(host);
  f.header().frame_id(frame_id);
  f.robot(robot);
  f.frame_seq(frame_seq);
  f.source_kind(static_cast<uint8_t>(source));
  f.format(r.format == csi::RecordFormat::kWsr ? 1 : 0);
  f.peer_mac(r.format == csi::RecordFormat::kWsr ? csi::FormatMac(r.mac) : std::string());
  f.packet_id(r.packet_id);
  f.host_time(host);
  f.host_monotonic_ns(message.host_monotonic_ns);
  f.nic_timestamp_us(r.timestamp_low_us);
  f.bfee_count(r.bfee_count);
  f.nrx(r.nrx);
  f.ntx(r.ntx);
  f.rssi_a_db(r.rssi_a_db);
  f.rssi_b_db(r.rssi_b_db);
  f.rssi_c_db(r.rssi_c_db);
  f.noise_dbm(r.noise_dbm);
  f.agc_db(r.agc_db);
  f.antenna_sel(r.antenna_sel);
  const auto perm = r.Permutation();
  f.permutation({static_cast<uint8_t>(perm[0]), static_cast<uint8_t>(perm[1]), static_cast<uint8_t>(perm[2])});
  f.rate_flags(r.rate_flags);
  f.payload(message.body);
  return f;
}

CsiFrameDecode FromCsiFrameMsg(const wsr_msgs::msg::CsiFrame& frame) {
  CsiFrameDecode out;
  out.robot = frame.robot();
  out.frame_seq = frame.frame_seq();
  const auto& payload = frame.payload();
  if (payload.empty()) {
    out.error = "payload: empty";
    return out;
  }
  const csi::DecodeResult decoded = csi::DecodeRecordBody(payload.data(), payload.size());
  if (!decoded.record) {
    out.error = std::string("payload: ") + (decoded.error ? ToString(*decoded.error) : "?") + " " + decoded.detail;
    return out;
  }
  const csi::CsiRecord& r = *decoded.record;
  if (r.packet_id != frame.packet_id()) {
    out.error = "packet_id " + std::to_string(frame.packet_id()) + " != payload's " + std::to_string(r.packet_id);
    return out;
  }
  if (r.nrx != frame.nrx() || r.ntx != frame.ntx()) {
    out.error = "nrx/ntx " + std::to_string(frame.nrx()) + "/" + std::to_string(frame.ntx()) + " != payload's " +
                std::to_string(r.nrx) + "/" + std::to_string(r.ntx);
    return out;
  }
  if (r.format == csi::RecordFormat::kWsr && Upper(frame.peer_mac()) != csi::FormatMac(r.mac)) {
    out.error = "peer_mac '" + frame.peer_mac() + "' != payload's " + csi::FormatMac(r.mac);
    return out;
  }
  out.record = r;
  return out;
}

// ---- poses -------------------------------------------------------------------------------------

geometry_msgs::msg::PoseStamped ToPoseMsg(const trajectory::PoseSample& pose, const std::string& frame_id) {
  geometry_msgs::msg::PoseStamped msg;
  msg.header().stamp(ToTimeMsg(pose.t_s));
  msg.header().frame_id(frame_id);
  msg.pose().position().x(pose.position_m.x());
  msg.pose().position().y(pose.position_m.y());
  msg.pose().position().z(pose.position_m.z());
  const Eigen::Quaterniond q = pose.orientation.value_or(Eigen::Quaterniond::Identity());
  msg.pose().orientation().x(q.x());
  msg.pose().orientation().y(q.y());
  msg.pose().orientation().z(q.z());
  msg.pose().orientation().w(q.w());
  return msg;
}

namespace {
std::optional<trajectory::PoseSample> PoseFrom(const builtin_interfaces::msg::Time& stamp,
                                               const geometry_msgs::msg::Pose& pose, std::string* error) {
  const auto& p = pose.position();
  const auto& o = pose.orientation();
  if (!Finite3(p.x(), p.y(), p.z())) {
    if (error) *error = "position is not finite";
    return std::nullopt;
  }
  if (!InBounds3(p.x(), p.y(), p.z())) {
    if (error) *error = "position is " + kBoundText;
    return std::nullopt;
  }
  if (stamp.nanosec() >= 1000000000u) {
    if (error) *error = "stamp.nanosec " + std::to_string(stamp.nanosec()) + " >= 1e9";
    return std::nullopt;
  }
  trajectory::PoseSample s;
  s.t_s = FromTimeMsg(stamp);
  s.position_m = Eigen::Vector3d(p.x(), p.y(), p.z());
  const double norm = std::sqrt(o.x() * o.x() + o.y() * o.y() + o.z() * o.z() + o.w() * o.w());
  if (!std::isfinite(norm)) {
    if (error) *error = "orientation is not finite";
    return std::nullopt;
  }
  if (norm > 0.0) {
    if (std::abs(norm - 1.0) > 0.1) {
      if (error) *error = "orientation |q| = " + std::to_string(norm) + " is not a unit quaternion";
      return std::nullopt;
    }
    s.orientation = Eigen::Quaterniond(o.w() / norm, o.x() / norm, o.y() / norm, o.z() / norm);
  }
  return s;
}
}  // namespace

std::optional<trajectory::PoseSample> FromPoseMsg(const geometry_msgs::msg::PoseStamped& msg, std::string* error) {
  return PoseFrom(msg.header().stamp(), msg.pose(), error);
}

std::optional<trajectory::PoseSample> FromOdometryMsg(const nav_msgs::msg::Odometry& msg, std::string* error) {
  return PoseFrom(msg.header().stamp(), msg.pose().pose(), error);
}

// ---- link windows ------------------------------------------------------------------------------

BearingCode ToBearingCode(pairing::LinkStatus status) {
  switch (status) {
    case pairing::LinkStatus::kOk:
      return BearingCode::kOk;
    case pairing::LinkStatus::kNoForwardPackets:
      return BearingCode::kNoForwardPackets;
    case pairing::LinkStatus::kNeighbourStreamStopped:
      return BearingCode::kNeighbourStreamStopped;
  }
  return BearingCode::kInternalError;
}

namespace {
std::optional<pairing::LinkStatus> LinkStatusOf(int32_t code) {
  for (const auto s : {pairing::LinkStatus::kOk, pairing::LinkStatus::kNoForwardPackets,
                       pairing::LinkStatus::kNeighbourStreamStopped}) {
    if (static_cast<int32_t>(ToBearingCode(s)) == code) return s;
  }
  return std::nullopt;
}
}  // namespace

wsr_msgs::msg::LinkWindow ToLinkWindowMsg(const pairing::LinkWindow& d) {
  wsr_msgs::msg::LinkWindow m;
  m.header().stamp(ToTimeMsg(d.window_end_s));  // frame_id: the caller's (its poses' frame)
  m.kind(static_cast<uint8_t>(d.kind));
  m.part_index(d.part_index);
  m.robot(d.robot);
  m.neighbour(d.neighbour);
  m.window_id(d.window_id);
  m.window_start(ToTimeMsg(d.window_start_s));
  m.window_end(ToTimeMsg(d.window_end_s));
  m.last_packet_received(TimeFromNs(d.last_packet_received_ns));
  m.status(static_cast<int32_t>(ToBearingCode(d.status)));
  m.status_message(d.status_message);
  m.packets_forward(d.packets_forward);
  m.packets_reverse(d.packets_reverse);
  m.duplicate_forward(d.duplicate_forward);
  m.duplicate_reverse(d.duplicate_reverse);
  m.restarts(d.restarts);
  auto& t = m.packet_time_s();
  auto& prod = m.product();
  auto& pos = m.packet_position_m();
  t.reserve(d.packets.size());
  prod.reserve(d.packets.size() * 60);
  pos.reserve(d.packets.size() * 3);
  for (const pipeline::PairedPacket& p : d.packets) {
    t.push_back(p.t_s);
    for (const auto& c : p.product) {
      prod.push_back(c.real());
      prod.push_back(c.imag());
    }
    pos.push_back(p.position_m.x());
    pos.push_back(p.position_m.y());
    pos.push_back(p.position_m.z());
  }
  for (const auto& s : d.trajectory) {
    m.pose_time_s().push_back(s.t_s);
    m.pose_position_m().push_back(s.position_m.x());
    m.pose_position_m().push_back(s.position_m.y());
    m.pose_position_m().push_back(s.position_m.z());
  }
  return m;
}

std::optional<pairing::LinkWindow> FromLinkWindowMsg(const wsr_msgs::msg::LinkWindow& m, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return std::optional<pairing::LinkWindow>();
  };
  const std::size_t n = m.packet_time_s().size();
  if (m.product().size() != 60 * n) {
    return fail("product has " + std::to_string(m.product().size()) + " values, expected 60 x " + std::to_string(n));
  }
  if (m.packet_position_m().size() != 3 * n) {
    return fail("packet_position_m has " + std::to_string(m.packet_position_m().size()) + " values, expected 3 x " +
                std::to_string(n));
  }
  const std::size_t np = m.pose_time_s().size();
  if (m.pose_position_m().size() != 3 * np) {
    return fail("pose_position_m has " + std::to_string(m.pose_position_m().size()) + " values, expected 3 x " +
                std::to_string(np));
  }
  if (m.kind() > static_cast<uint8_t>(pairing::LinkWindowKind::kClose)) {
    return fail("kind " + std::to_string(m.kind()) + " is not a link window kind (0, 1 or 2)");
  }
  const auto kind = static_cast<pairing::LinkWindowKind>(m.kind());
  const std::optional<pairing::LinkStatus> status = LinkStatusOf(m.status());
  if (!status) return fail("status " + std::to_string(m.status()) + " is not a link window status (0, 1 or 24)");
  if (kind == pairing::LinkWindowKind::kPart && *status != pairing::LinkStatus::kOk) {
    return fail("a part has status " + std::to_string(m.status()) + " (a part's status is 0)");
  }
  for (const auto* stamp : {&m.window_start(), &m.window_end(), &m.last_packet_received()}) {
    if (stamp->nanosec() >= 1000000000u) return fail("a window time has nanosec " + std::to_string(stamp->nanosec()));
  }
  pairing::LinkWindow d;
  d.kind = kind;
  d.part_index = m.part_index();
  d.robot = m.robot();
  d.neighbour = m.neighbour();
  d.window_id = m.window_id();
  d.window_start_s = FromTimeMsg(m.window_start());
  d.window_end_s = FromTimeMsg(m.window_end());
  d.last_packet_received_ns = TimeToNs(m.last_packet_received());
  d.status = *status;
  d.status_message = m.status_message();
  d.packets_forward = m.packets_forward();
  d.packets_reverse = m.packets_reverse();
  d.duplicate_forward = m.duplicate_forward();
  d.duplicate_reverse = m.duplicate_reverse();
  d.restarts = m.restarts();
  d.trajectory.resize(np);
  for (std::size_t i = 0; i < np; ++i) {
    trajectory::PoseSample& s = d.trajectory[i];
    s.t_s = m.pose_time_s()[i];
    s.position_m =
        Eigen::Vector3d(m.pose_position_m()[3 * i], m.pose_position_m()[3 * i + 1], m.pose_position_m()[3 * i + 2]);
    if (!std::isfinite(s.t_s) || !Finite3(s.position_m.x(), s.position_m.y(), s.position_m.z())) {
      return fail("pose " + std::to_string(i) + " is not finite");
    }
    if (!InBounds3(s.position_m.x(), s.position_m.y(), s.position_m.z())) {
      return fail("pose_position_m of pose " + std::to_string(i) + " is " + kBoundText);
    }
    if (i > 0 && s.t_s < d.trajectory[i - 1].t_s) {
      return fail("pose_time_s goes backwards at pose " + std::to_string(i));
    }
  }
  d.packets.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    pipeline::PairedPacket& p = d.packets[i];
    p.t_s = m.packet_time_s()[i];
    if (!std::isfinite(p.t_s)) return fail("packet_time_s[" + std::to_string(i) + "] is not finite");
    for (std::size_t s = 0; s < 30; ++s) {
      const double re = m.product()[60 * i + 2 * s];
      const double im = m.product()[60 * i + 2 * s + 1];
      if (!std::isfinite(re) || !std::isfinite(im)) {
        return fail("product[" + std::to_string(i) + "][" + std::to_string(s) + "] is not finite");
      }
      p.product[s] = {re, im};
    }
    p.position_m = Eigen::Vector3d(m.packet_position_m()[3 * i], m.packet_position_m()[3 * i + 1],
                                   m.packet_position_m()[3 * i + 2]);
    // NaN marks a pair outside the trajectory; inside it a position must be given. A part carries
    // only the poses since the previous part, but only pairs positioned inside the window so far.
    const bool finite = p.position_m.allFinite();
    if (kind == pairing::LinkWindowKind::kPart) {
      if (!finite || p.t_s < d.window_start_s || p.t_s > d.window_end_s) {
        return fail("packet_position_m[" + std::to_string(i) +
                    "] of a part is not a finite position inside [window_start, window_end]");
      }
    } else {
      const bool inside = np > 0 && p.t_s >= d.trajectory.front().t_s && p.t_s <= d.trajectory.back().t_s;
      if (inside ? !finite : !(finite || p.position_m.array().isNaN().all())) {
        return fail("packet_position_m[" + std::to_string(i) + "] is not " +
                    (inside ? "finite inside the trajectory" : "finite or NaN"));
      }
    }
    if (finite && !InBounds3(p.position_m.x(), p.position_m.y(), p.position_m.z())) {
      return fail("packet_position_m[" + std::to_string(i) + "] is " + kBoundText);
    }
  }
  return d;
}

// ---- results -----------------------------------------------------------------------------------

namespace {
wsr_msgs::msg::Bearing BearingHeader(const BearingContext& c) {
  wsr_msgs::msg::Bearing b;
  // A failure's stamp is when the engine decided it; ToBearingMsg stamps a measurement with its time.
  b.header().stamp(WallClockNow());
  b.header().frame_id(c.frame_id);
  b.origin(wsr_msgs::msg::Bearing_Constants::ORIGIN_APERTURE_CENTROID);
  b.range_m(std::numeric_limits<double>::quiet_NaN());
  b.range_sigma_m(std::numeric_limits<double>::quiet_NaN());
  b.request_id(c.request_id);
  b.requester(c.requester);
  b.robot(c.robot);
  b.neighbour(c.neighbour);
  b.window_id(c.window_id);
  b.window_start(ToTimeMsg(c.window_start_s));
  b.window_end(ToTimeMsg(c.window_end_s));
  b.last_packet_received(TimeFromNs(c.last_packet_received_ns));
  return b;
}
}  // namespace

wsr_msgs::msg::Bearing ToBearingMsg(const BearingContext& context, const pipeline::BearingEstimate& estimate,
                                    const pipeline::LinkAperture& aperture, double compute_time_ms) {
  wsr_msgs::msg::Bearing b = BearingHeader(context);
  const pipeline::BearingStatus core_status =
      aperture.status != pipeline::BearingStatus::kOk ? aperture.status : estimate.status;
  b.status(static_cast<int32_t>(FromCore(core_status)));
  if (core_status != pipeline::BearingStatus::kOk) {
    b.status_message(!aperture.detail.empty() ? aperture.detail : estimate.detail);
    b.accepted(false);
    b.profile_variance(1.0);
  } else {
    b.azimuth_rad(DegToRad(WrapDeg180(estimate.azimuth_deg)));
    b.elevation_rad(DegToRad(estimate.elevation_deg()));
    b.profile_variance(estimate.profile_variance);
    b.accepted(!estimate.rejected);
    for (const auto& p : estimate.top_peaks) {
      wsr_msgs::msg::BearingPeak peak;
      peak.azimuth_rad(DegToRad(WrapDeg180(p.azimuth_deg)));
      peak.elevation_rad(DegToRad(90.0 - p.polar_deg));
      peak.magnitude(p.magnitude);
      b.top_peaks().push_back(peak);
    }
  }
  b.packets_forward(static_cast<uint32_t>(aperture.packets_forward));
  b.packets_reverse(static_cast<uint32_t>(aperture.packets_reverse));
  b.packets_used(static_cast<uint32_t>(aperture.packets_used));
  b.compute_time_ms(compute_time_ms);
  b.start_position().x(aperture.start_position_m.x());
  b.start_position().y(aperture.start_position_m.y());
  b.start_position().z(aperture.start_position_m.z());
  const Eigen::Vector3d centroid_m = pipeline::ApertureCentroidM(aperture);
  if (core_status == pipeline::BearingStatus::kOk) {
    // Stamped at the instant of the point the bearing is measured from (the pose a fusion filter looks
    // up): the motion's start or end, or for the plane wave's centroid the mean time of the packets used.
    Eigen::Vector3d origin_m = centroid_m;
    // (An OK aperture has packets; the window's end stands in should one ever come without times.)
    double stamp_s = aperture.packet_times_s.empty() ? context.window_end_s : Mean(aperture.packet_times_s);
    switch (estimate.origin) {
      case pipeline::BearingOrigin::kApertureCentroid:
        b.origin(wsr_msgs::msg::Bearing_Constants::ORIGIN_APERTURE_CENTROID);
        break;
      case pipeline::BearingOrigin::kStartPose:
        b.origin(wsr_msgs::msg::Bearing_Constants::ORIGIN_START);
        origin_m = estimate.origin_m;
        stamp_s = context.window_start_s;
        break;
      case pipeline::BearingOrigin::kEndPose:
        b.origin(wsr_msgs::msg::Bearing_Constants::ORIGIN_END);
        origin_m = estimate.origin_m;
        stamp_s = context.window_end_s;
        break;
    }
    b.header().stamp(ToTimeMsg(stamp_s));
    const Eigen::Vector3d at_m = aperture.start_position_m + origin_m;
    b.origin_position().x(at_m.x());
    b.origin_position().y(at_m.y());
    b.origin_position().z(at_m.z());
    if (estimate.origin != pipeline::BearingOrigin::kApertureCentroid && estimate.near_field.valid) {
      // Spherical-wave steering places the neighbour in 3D: its polar angle is physical (the plane
      // wave's free scale is not), so the elevation is the near-field fit's.
      b.elevation_rad(DegToRad(90.0 - estimate.near_field.polar_deg));
    }
    if (estimate.range_resolved && std::isfinite(estimate.estimated_range_m) && std::isfinite(estimate.range_sigma_m)) {
      b.range_m(estimate.estimated_range_m);
      b.range_sigma_m(estimate.range_sigma_m);
    }
  }
  b.aperture_centroid().x(centroid_m.x());
  b.aperture_centroid().y(centroid_m.y());
  b.aperture_centroid().z(centroid_m.z());
  return b;
}

wsr_msgs::msg::Bearing ToBearingFailure(const BearingContext& context, BearingCode code, const std::string& message) {
  wsr_msgs::msg::Bearing b = BearingHeader(context);
  b.status(static_cast<int32_t>(code));
  b.status_message(message);
  b.accepted(false);
  b.profile_variance(1.0);
  return b;
}

wsr_msgs::msg::AoaProfile ToAoaProfileMsg(const BearingContext& c, const aoa::AoaProfile& profile) {
  wsr_msgs::msg::AoaProfile m;
  m.header().stamp(WallClockNow());
  m.header().frame_id(c.frame_id);
  m.request_id(c.request_id);
  m.robot(c.robot);
  m.neighbour(c.neighbour);
  m.window_id(c.window_id);
  m.n_azimuth(static_cast<uint32_t>(profile.grid.n_azimuth));
  m.n_polar(static_cast<uint32_t>(profile.grid.n_polar));
  m.azimuth_min_rad(DegToRad(profile.grid.azimuth_min_deg));
  m.azimuth_max_rad(DegToRad(profile.grid.azimuth_max_deg));
  m.polar_min_rad(DegToRad(profile.grid.polar_min_deg));
  m.polar_max_rad(DegToRad(profile.grid.polar_max_deg));
  m.inclusive_endpoints(profile.grid.inclusive_endpoints);
  m.values().reserve(profile.values.size());
  for (double v : profile.values) m.values().push_back(static_cast<float>(v));
  return m;
}

wsr_msgs::msg::Localization ToLocalizationMsg(const LocalizationContext& c, const localization::LocalizationResult& r,
                                              const std::vector<std::string>& neighbours_used) {
  wsr_msgs::msg::Localization m;
  m.header().stamp(ToTimeMsg(c.stamp_s));
  m.header().frame_id(c.frame_id);
  const std::string& robot = c.robot;
  const uint32_t window_id = c.window_id;
  m.robot(robot);
  m.window_id(window_id);
  m.ok(r.ok);
  m.status_message(r.status);
  m.x_m(r.position_m.x());
  m.y_m(r.position_m.y());
  m.covariance_m2({r.covariance_m2(0, 0), r.covariance_m2(0, 1), r.covariance_m2(1, 0), r.covariance_m2(1, 1)});
  m.rays_used(r.rays_used);
  m.rms_residual_m(r.rms_residual_m);
  m.neighbours_used(neighbours_used);
  return m;
}

geometry_msgs::msg::PoseWithCovarianceStamped ToPoseEstimateMsg(const LocalizationContext& c,
                                                                const localization::LocalizationResult& r) {
  geometry_msgs::msg::PoseWithCovarianceStamped m;
  m.header().stamp(ToTimeMsg(c.stamp_s));
  m.header().frame_id(c.frame_id);
  m.pose().pose().position().x(r.position_m.x());
  m.pose().pose().position().y(r.position_m.y());
  m.pose().pose().orientation().w(1.0);
  std::array<double, 36> cov{};
  cov[0] = r.covariance_m2(0, 0);
  cov[1] = r.covariance_m2(0, 1);
  cov[6] = r.covariance_m2(1, 0);
  cov[7] = r.covariance_m2(1, 1);
  // z and the rotations are not estimated: a large variance, as ROS conventions suggest.
  cov[14] = cov[21] = cov[28] = cov[35] = 1e6;
  m.pose().covariance(cov);
  return m;
}

// ---- requests, bearings, heartbeats ------------------------------------------------------------

std::optional<BearingRequestData> FromBearingRequestMsg(const wsr_msgs::msg::BearingRequest& r, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return std::optional<BearingRequestData>();
  };
  if (r.robot().empty()) return fail("robot is empty");
  if (!IsValidRobotName(r.robot())) return fail("robot '" + r.robot() + "' is not a valid robot name");
  if (!r.neighbour().empty() && !IsValidRobotName(r.neighbour())) {
    return fail("neighbour '" + r.neighbour() + "' is not a valid robot name");
  }
  if (r.mode() > static_cast<uint8_t>(RequestMode::kTimeWindow)) {
    return fail("mode " + std::to_string(r.mode()) + " is unknown");
  }
  if (!std::isfinite(r.timeout_s()) || r.timeout_s() < 0.0 || r.timeout_s() > kMaxRequestTimeoutS) {
    return fail("timeout_s " + std::to_string(r.timeout_s()) + " is outside [0, 3600]");
  }
  if (r.header().stamp().nanosec() >= 1000000000u) return fail("header.stamp.nanosec >= 1e9");
  // The deadline is stamp + timeout: a request without a stamp would be expired on arrival.
  if (r.header().stamp().sec() == 0 && r.header().stamp().nanosec() == 0) {
    return fail("header.stamp is zero: set it to the current time (the deadline is stamp + timeout_s)");
  }
  BearingRequestData d;
  d.request_id = r.request_id();
  d.requester = r.requester();
  d.robot = r.robot();
  d.neighbour = r.neighbour();
  d.mode = static_cast<RequestMode>(r.mode());
  d.sent_ns = TimeToNs(r.header().stamp());
  d.want_profile = r.want_profile();
  d.timeout_s = r.timeout_s();
  if (d.mode == RequestMode::kTimeWindow) {
    d.window_start_s = FromTimeMsg(r.window_start());
    d.window_end_s = FromTimeMsg(r.window_end());
    if (d.window_end_s < d.window_start_s) return fail("window_end is before window_start");
  }
  return d;
}

std::optional<localization::LinkBearing> FromBearingMsg(const wsr_msgs::msg::Bearing& b, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return std::optional<localization::LinkBearing>();
  };
  if (!IsValidRobotName(b.robot())) return fail("robot '" + b.robot() + "' is not a valid robot name");
  if (!BearingCodeOf(b.status())) return fail("status " + std::to_string(b.status()) + " is unknown");
  localization::LinkBearing out;
  out.robot = b.robot();
  out.neighbour = b.neighbour();
  out.window_id = b.window_id();
  out.window_start_s = FromTimeMsg(b.window_start());
  out.ok = b.status() == static_cast<int32_t>(BearingCode::kOk);
  out.packets_used = b.packets_used();
  if (!out.ok) {
    // A failure answer echoes the request's neighbour, which may be "" (every neighbour) or the very
    // name that made the request malformed.
    out.status_message = b.status_message();
    return out;
  }
  if (!IsValidRobotName(b.neighbour())) return fail("neighbour '" + b.neighbour() + "' is not a valid robot name");
  // Angles on the wire are radians (REP-103): azimuth in (-pi, pi], elevation in [-pi/2, pi/2]; a
  // little slack for rounding, none for a sender that still writes degrees.
  constexpr double kSlackRad = 1e-9;
  if (!std::isfinite(b.azimuth_rad()) || std::abs(b.azimuth_rad()) > kPi + kSlackRad) {
    return fail("azimuth_rad " + std::to_string(b.azimuth_rad()) + " is outside [-pi, pi]");
  }
  if (!std::isfinite(b.elevation_rad()) || std::abs(b.elevation_rad()) > 0.5 * kPi + kSlackRad) {
    return fail("elevation_rad " + std::to_string(b.elevation_rad()) + " is outside [-pi/2, pi/2]");
  }
  if (!std::isfinite(b.profile_variance()) || b.profile_variance() < 0.0 || b.profile_variance() > 10.0) {
    return fail("profile_variance " + std::to_string(b.profile_variance()) + " is out of range");
  }
  const auto& s = b.start_position();
  const auto& c = b.aperture_centroid();
  if (!Finite3(s.x(), s.y(), s.z())) return fail("start_position is not finite");
  if (!Finite3(c.x(), c.y(), c.z())) return fail("aperture_centroid is not finite");
  const auto& o = b.origin_position();
  if (!Finite3(o.x(), o.y(), o.z())) return fail("origin_position is not finite");
  if (!InBounds3(s.x(), s.y(), s.z())) return fail("start_position is " + kBoundText);
  if (!InBounds3(c.x(), c.y(), c.z())) return fail("aperture_centroid is " + kBoundText);
  if (!InBounds3(o.x(), o.y(), o.z())) return fail("origin_position is " + kBoundText);
  if (b.origin() > wsr_msgs::msg::Bearing_Constants::ORIGIN_END) {
    return fail("origin " + std::to_string(b.origin()) + " is unknown");
  }
  // A range is both values or neither; bounded like every length we accept.
  const bool has_range = !std::isnan(b.range_m()) || !std::isnan(b.range_sigma_m());
  if (has_range && (!std::isfinite(b.range_m()) || b.range_m() < 0.0 || b.range_m() > 1e4 ||
                    !std::isfinite(b.range_sigma_m()) || b.range_sigma_m() <= 0.0 || b.range_sigma_m() > 1e4)) {
    return fail("range_m " + std::to_string(b.range_m()) + " / range_sigma_m " + std::to_string(b.range_sigma_m()) +
                " is not a range with its uncertainty (both NaN, or 0..1e4 m and > 0)");
  }
  out.azimuth_deg = RadToDeg(b.azimuth_rad());
  out.elevation_deg = RadToDeg(b.elevation_rad());
  out.profile_variance = b.profile_variance();
  out.accepted = b.accepted();
  out.start_position_m = Eigen::Vector3d(s.x(), s.y(), s.z());
  out.aperture_centroid_m = Eigen::Vector3d(c.x(), c.y(), c.z());
  out.origin_position_m = Eigen::Vector3d(o.x(), o.y(), o.z());
  if (has_range) {
    out.range_m = b.range_m();
    out.range_sigma_m = b.range_sigma_m();
  }
  return out;
}

std::optional<ServiceStatusData> FromServiceStatusMsg(const wsr_msgs::msg::ServiceStatus& m, std::string* error) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return std::optional<ServiceStatusData>();
  };
  if (!IsValidRobotName(m.robot())) return fail("robot '" + m.robot() + "' is not a valid robot name");
  if (m.service().empty()) return fail("service is empty");
  if (m.state() > static_cast<uint8_t>(ServiceState::kStopping)) {
    return fail("state " + std::to_string(m.state()) + " is unknown");
  }
  ServiceStatusData d;
  d.robot = m.robot();
  d.service = m.service();
  d.state = static_cast<ServiceState>(m.state());
  d.published = m.published();
  for (const auto& c : m.counters()) {
    if (std::string_view(c.name()).substr(0, kPublishedFromPrefix.size()) != kPublishedFromPrefix) continue;
    const auto mac = csi::ParseMac(c.name().substr(kPublishedFromPrefix.size()));
    if (!mac) return fail("counter '" + c.name() + "' names no MAC address");
    d.published_from[*mac] = c.value();
  }
  return d;
}

std::string PublishedFromCounter(const csi::MacAddress& mac) {
  return std::string(kPublishedFromPrefix) + csi::FormatMac(mac);
}

// ---- requester token ---------------------------------------------------------------------------

wsr_msgs::msg::RequesterToken ToTokenMsg(const capture::TokenMessage& m, int64_t stamp_wall_ns) {
  wsr_msgs::msg::RequesterToken out;
  out.header().stamp(TimeFromNs(stamp_wall_ns));
  out.header().frame_id(m.sender);
  out.channel(static_cast<uint16_t>(m.channel));
  out.sender(m.sender);
  out.sender_wants(m.sender_wants);
  out.seq(m.seq);
  out.holder(m.holder);
  out.origin(static_cast<uint8_t>(m.origin));
  int64_t lease_us = m.lease_remaining_ns / 1000;
  if (lease_us < 0) lease_us = 0;
  if (lease_us > static_cast<int64_t>(UINT32_MAX)) lease_us = UINT32_MAX;
  out.lease_remaining_us(static_cast<uint32_t>(lease_us));
  return out;
}

std::optional<capture::TokenMessage> FromTokenMsg(const wsr_msgs::msg::RequesterToken& in, std::string* error) {
  if (in.sender().empty()) {
    *error = "sender is empty";
    return std::nullopt;
  }
  if (in.origin() > static_cast<uint8_t>(capture::TokenOrigin::kHandover)) {
    *error = "origin " + std::to_string(in.origin()) + " is not 0, 1 or 2";
    return std::nullopt;
  }
  capture::TokenMessage m;
  m.channel = in.channel();
  m.sender = in.sender();
  m.sender_wants = in.sender_wants();
  m.seq = in.seq();
  m.holder = in.holder();
  m.origin = static_cast<capture::TokenOrigin>(in.origin());
  m.lease_remaining_ns = static_cast<int64_t>(in.lease_remaining_us()) * 1000;
  return m;
}

}  // namespace wsr::dds
