#include "dds_json.hpp"

#include <cmath>

#include "wsr/core/angles.hpp"
#include "wsr/dds/codes.hpp"
#include "wsr/dds/conversions.hpp"

namespace wsr::cli {

using nlohmann::json;

namespace {

json Xyz(const geometry_msgs::msg::Point& p) { return {p.x(), p.y(), p.z()}; }

// NaN (a range not resolved) is null in JSON.
json NumberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

json MessageJson(const wsr_msgs::msg::Bearing& b) {
  json peaks = json::array();
  for (const auto& p : b.top_peaks()) {
    peaks.push_back({{"azimuth_deg", RadToDeg(p.azimuth_rad())},
                     {"elevation_deg", RadToDeg(p.elevation_rad())},
                     {"magnitude", p.magnitude()}});
  }
  // Degrees for people (the wire is radians, REP-103).
  return {{"request_id", b.request_id()},
          {"frame_id", b.header().frame_id()},
          {"stamp_s", dds::FromTimeMsg(b.header().stamp())},
          {"requester", b.requester()},
          {"robot", b.robot()},
          {"neighbour", b.neighbour()},
          {"window_id", b.window_id()},
          {"status", b.status()},
          {"status_name", dds::ToString(static_cast<dds::BearingCode>(b.status()))},
          {"status_message", b.status_message()},
          {"azimuth_deg", RadToDeg(b.azimuth_rad())},
          {"elevation_deg", RadToDeg(b.elevation_rad())},
          {"origin", b.origin()},
          {"range_m", NumberOrNull(b.range_m())},
          {"range_sigma_m", NumberOrNull(b.range_sigma_m())},
          {"profile_variance", b.profile_variance()},
          {"accepted", b.accepted()},
          {"top_peaks", peaks},
          {"packets_forward", b.packets_forward()},
          {"packets_reverse", b.packets_reverse()},
          {"packets_used", b.packets_used()},
          {"compute_time_ms", b.compute_time_ms()},
          {"start_position_m", Xyz(b.start_position())},
          {"aperture_centroid_m", Xyz(b.aperture_centroid())}};
}

json MessageJson(const wsr_msgs::msg::BearingRequest& r) {
  return {{"request_id", r.request_id()}, {"requester", r.requester()}, {"robot", r.robot()},
          {"neighbour", r.neighbour()},   {"mode", r.mode()},           {"timeout_s", r.timeout_s()}};
}

json MessageJson(const wsr_msgs::msg::ServiceStatus& s) {
  json counters = json::object();
  for (const auto& k : s.counters()) counters[k.name()] = k.value();
  return {{"robot", s.robot()},
          {"service", s.service()},
          {"pid", s.pid()},
          {"state", dds::ToString(static_cast<dds::ServiceState>(s.state()))},
          {"detail", s.detail()},
          {"received", s.received()},
          {"published", s.published()},
          {"dropped", s.dropped()},
          {"rejected", s.rejected()},
          {"errors", s.errors()},
          {"wire_version", s.wire_version()},
          {"counters", counters}};
}

json StatusJson(const wsr_msgs::msg::ServiceStatus& s) {
  json j = MessageJson(s);
  j["uptime_s"] = s.uptime_s();
  return j;
}

json MessageJson(const wsr_msgs::msg::Localization& l) {
  return {{"robot", l.robot()},
          {"window_id", l.window_id()},
          {"ok", l.ok()},
          {"status", l.status_message()},
          {"position_m", {l.x_m(), l.y_m()}},
          {"rays_used", l.rays_used()},
          {"neighbours", l.neighbours_used()}};
}

json MessageJson(const wsr_msgs::msg::AoaProfile& p) {
  return {{"robot", p.robot()},         {"neighbour", p.neighbour()}, {"request_id", p.request_id()},
          {"n_azimuth", p.n_azimuth()}, {"n_polar", p.n_polar()},     {"values", p.values().size()}};
}

json MessageJson(const wsr_msgs::msg::CsiFrame& f) {
  return {{"robot", f.robot()},
          {"frame_seq", f.frame_seq()},
          {"peer_mac", f.peer_mac()},
          {"packet_id", f.packet_id()},
          {"host_time", dds::FromTimeMsg(f.host_time())},
          {"nrx", f.nrx()},
          {"ntx", f.ntx()},
          {"rssi_db", {f.rssi_a_db(), f.rssi_b_db(), f.rssi_c_db()}},
          {"payload_bytes", f.payload().size()}};
}

json MessageJson(const wsr_msgs::msg::LinkWindow& w) {
  return {{"robot", w.robot()},
          {"neighbour", w.neighbour()},
          {"window_id", w.window_id()},
          {"status", w.status()},
          {"pairs", w.packet_time_s().size()},
          {"poses", w.pose_time_s().size()},
          {"packets_forward", w.packets_forward()},
          {"packets_reverse", w.packets_reverse()}};
}

json MessageJson(const geometry_msgs::msg::PoseStamped& p) {
  return {{"stamp", dds::FromTimeMsg(p.header().stamp())},
          {"frame_id", p.header().frame_id()},
          {"position_m", Xyz(p.pose().position())}};
}

json MessageJson(const geometry_msgs::msg::PoseWithCovarianceStamped& p) {
  const auto& q = p.pose().pose().position();
  const auto& c = p.pose().covariance();
  return {
      {"frame_id", p.header().frame_id()}, {"position_m", {q.x(), q.y()}}, {"covariance_xx_xy_yy", {c[0], c[1], c[7]}}};
}

}  // namespace wsr::cli
