// The DDS adaptor's conversions (common/dds conversions.hpp, codes.hpp, participant.hpp's domain
// parser): every core value survives its round trip over the IDL type field for field (doubles bit for
// bit), and every validation names the field it rejects. The expected values are the inputs themselves
// or follow from the IDL comments (elevation = 90° − polar, covariance layouts).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "wsr/core/constants.hpp"
#include "wsr/dds/codes.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/participant.hpp"

namespace {

namespace wd = wsr::dds;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// What a conversion's error says, for the CHECKs on the field name.
template <typename Fn>
std::string ErrorOf(Fn&& convert) {
  std::string error;
  const bool ok = static_cast<bool>(convert(&error));
  return ok ? std::string("(accepted)") : error;
}

const wsr::csi::MacAddress kMac{0x00, 0x21, 0x6A, 0x3F, 0x17, 0x5A};

wsr::csi::CsiRecord WsrRecord() {
  wsr::csi::CsiRecord r;
  r.format = wsr::csi::RecordFormat::kWsr;
  r.timestamp_low_us = 123456789;
  r.bfee_count = 4242;
  r.nrx = 3;
  r.ntx = 1;
  r.rssi_a_db = 41;
  r.rssi_b_db = 39;
  r.rssi_c_db = 40;
  r.noise_dbm = -92;
  r.agc_db = 27;
  r.antenna_sel = 0b100100;  // chains 1, 2, 3 on antennas 1, 2, 3
  r.rate_flags = 0x4101;
  r.host_time_sec = 1624839918;
  r.host_time_usec = 625031;
  r.mac = kMac;
  r.packet_id = 70123;
  r.iq.resize(2 * 30 * 3);
  for (std::size_t i = 0; i < r.iq.size(); ++i) r.iq[i] = static_cast<int8_t>(static_cast<int>(i * 37 % 255) - 127);
  return r;
}

wsr::capture::ConnectorMessage MessageOf(const wsr::csi::CsiRecord& r) {
  wsr::capture::ConnectorMessage m;
  m.code = wsr::csi::kBfeeCode;
  m.body = wsr::csi::EncodeRecordBody(r);
  m.host_realtime_ns = 1700000000123456789;
  m.host_monotonic_ns = 987654321;
  return m;
}

wsr_msgs::msg::CsiFrame Frame() {
  std::string error;
  const auto f =
      wd::ToCsiFrameMsg(MessageOf(WsrRecord()), "rx", "rx/base_link", 17, wd::SourceKind::kDatReplay, &error);
  REQUIRE(f);
  return *f;
}

// A window of 'n' pairs 10 ms apart on a 0.2 s-spaced trajectory; the last pair lies after it.
wsr::pairing::LinkWindow Window(std::size_t n = 12) {
  wsr::pairing::LinkWindow w;
  w.robot = "rx";
  w.neighbour = "tx2";
  w.window_id = 9;
  w.last_packet_received_ns = 1700000001000000007;
  w.status = wsr::pairing::LinkStatus::kNeighbourStreamStopped;
  w.status_message = "tx2's CSI stream stopped";
  w.packets_forward = 14;
  w.packets_reverse = 13;
  w.duplicate_forward = 1;
  w.duplicate_reverse = 2;
  w.restarts = 3;
  for (int i = 0; i < 6; ++i) {
    wsr::trajectory::PoseSample s;
    s.t_s = 1624839918.1 + 0.02 * i;
    s.position_m = Eigen::Vector3d(0.1 * i, -0.03 * i * i, 0.06);
    w.trajectory.push_back(s);
  }
  w.window_start_s = w.trajectory.front().t_s;
  w.window_end_s = w.trajectory.back().t_s;
  for (std::size_t i = 0; i < n; ++i) {
    wsr::pipeline::PairedPacket p;
    p.t_s = 1624839918.1003 + 0.01 * static_cast<double>(i);
    for (int s = 0; s < 30; ++s) p.product[s] = {0.5 * s - static_cast<double>(i), 1.0 / (1 + s + i)};
    w.packets.push_back(p);
  }
  wsr::pipeline::PositionPackets(w.trajectory, &w.packets);
  return w;
}

void CheckSameWindow(const wsr::pairing::LinkWindow& a, const wsr::pairing::LinkWindow& b) {
  CHECK(a.robot == b.robot);
  CHECK(a.neighbour == b.neighbour);
  CHECK(a.window_id == b.window_id);
  CHECK(SameBits(a.window_start_s, b.window_start_s));
  CHECK(SameBits(a.window_end_s, b.window_end_s));
  CHECK(a.last_packet_received_ns == b.last_packet_received_ns);
  CHECK(a.status == b.status);
  CHECK(a.status_message == b.status_message);
  CHECK(a.packets_forward == b.packets_forward);
  CHECK(a.packets_reverse == b.packets_reverse);
  CHECK(a.duplicate_forward == b.duplicate_forward);
  CHECK(a.duplicate_reverse == b.duplicate_reverse);
  CHECK(a.restarts == b.restarts);
  REQUIRE(a.packets.size() == b.packets.size());
  for (std::size_t i = 0; i < a.packets.size(); ++i) {
    CHECK(SameBits(a.packets[i].t_s, b.packets[i].t_s));
    for (int s = 0; s < 30; ++s) CHECK(a.packets[i].product[s] == b.packets[i].product[s]);
    for (int k = 0; k < 3; ++k) {
      CHECK(SameBits(a.packets[i].position_m[k], b.packets[i].position_m[k]));
    }
  }
  REQUIRE(a.trajectory.size() == b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    CHECK(SameBits(a.trajectory[i].t_s, b.trajectory[i].t_s));
    CHECK(a.trajectory[i].position_m == b.trajectory[i].position_m);
  }
}

std::string LinkWindowError(const wsr_msgs::msg::LinkWindow& m) {
  return ErrorOf([&](std::string* e) { return wd::FromLinkWindowMsg(m, e); });
}

}  // namespace

// ---- time ------------------------------------------------------------------------------------

TEST_CASE("A double time survives ToTimeMsg and FromTimeMsg bit for bit") {
  // The header's promise, for the times the system carries: dataset host times (s + µs), T265 times
  // (s + ns) and arbitrary doubles of this epoch (one ulp is ~240 ns there, so a nanosecond count
  // that rounds to the same double always exists).
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<uint32_t> sec(1600000000u, 1800000000u);
  std::uniform_int_distribution<uint32_t> usec(0, 999999);
  std::uniform_int_distribution<uint32_t> nsec(0, 999999999);
  std::uniform_real_distribution<double> any(1.6e9, 1.8e9);
  for (int i = 0; i < 20000; ++i) {
    const double from_us = sec(rng) + 1e-6 * usec(rng);
    const double from_ns = sec(rng) + 1e-9 * nsec(rng);
    const double arbitrary = any(rng);
    for (const double t : {from_us, from_ns, arbitrary}) {
      const auto msg = wd::ToTimeMsg(t);
      REQUIRE(msg.nanosec() < 1000000000u);
      REQUIRE(SameBits(wd::FromTimeMsg(msg), t));
    }
  }
  // Whole seconds and the simulator's small times.
  for (const double t : {0.0, 1.0, 1624839918.0, 0.005, 12.345678})
    CHECK(SameBits(wd::FromTimeMsg(wd::ToTimeMsg(t)), t));
}

TEST_CASE("A non-finite time, or one outside the int32 seconds of Time, converts to the zero time") {
  // 2^31 s and beyond (and below -2^31 s) have no Time; converting them was an undefined cast.
  for (const double t : {kNaN, kInf, -kInf, 1e300, -1e300, 2147483648.0, -2147483649.0}) {
    INFO(t);
    const auto msg = wd::ToTimeMsg(t);
    CHECK(msg.sec() == 0);
    CHECK(msg.nanosec() == 0u);
  }
}

TEST_CASE("Integer nanoseconds survive TimeFromNs and TimeToNs exactly, before 1970 too") {
  for (const int64_t ns : {int64_t{0}, int64_t{1}, int64_t{999999999}, int64_t{1000000000},
                           int64_t{1700000000123456789}, int64_t{-1}, int64_t{-1000000000}, int64_t{-1500000000}}) {
    const auto t = wd::TimeFromNs(ns);
    CHECK(t.nanosec() < 1000000000u);
    CHECK(wd::TimeToNs(t) == ns);
  }
  const auto minus_one = wd::TimeFromNs(-1);
  CHECK(minus_one.sec() == -1);
  CHECK(minus_one.nanosec() == 999999999u);
}

// ---- CSI --------------------------------------------------------------------------------------

TEST_CASE("A WSR record survives ToCsiFrameMsg and FromCsiFrameMsg, header fields filled from it") {
  const wsr::csi::CsiRecord r = WsrRecord();
  const wsr_msgs::msg::CsiFrame f = Frame();
  CHECK(f.robot() == "rx");
  CHECK(f.header().frame_id() == "rx/base_link");  // the configured frame, as given
  CHECK(f.frame_seq() == 17u);
  CHECK(f.source_kind() == static_cast<uint8_t>(wd::SourceKind::kDatReplay));
  CHECK(f.format() == 1);
  CHECK(f.peer_mac() == "00:21:6A:3F:17:5A");
  CHECK(f.packet_id() == r.packet_id);
  // A WSR record's host time is its own (µs), not the reception's.
  CHECK(f.host_time().sec() == static_cast<int32_t>(r.host_time_sec));
  CHECK(f.host_time().nanosec() == r.host_time_usec * 1000u);
  CHECK(f.header().stamp() == f.host_time());
  CHECK(f.host_monotonic_ns() == 987654321);
  CHECK(f.nic_timestamp_us() == r.timestamp_low_us);
  CHECK(f.bfee_count() == r.bfee_count);
  CHECK(f.nrx() == 3);
  CHECK(f.ntx() == 1);
  CHECK(f.rssi_a_db() == 41);
  CHECK(f.noise_dbm() == -92);
  CHECK(f.agc_db() == 27);
  CHECK(f.permutation()[0] == 1);
  CHECK(f.permutation()[1] == 2);
  CHECK(f.permutation()[2] == 3);
  CHECK(f.rate_flags() == r.rate_flags);
  CHECK(f.payload() == wsr::csi::EncodeRecordBody(r));

  const wd::CsiFrameDecode d = wd::FromCsiFrameMsg(f);
  INFO(d.error);
  REQUIRE(d.record);
  CHECK(d.robot == "rx");
  CHECK(d.frame_seq == 17u);
  CHECK(d.record->packet_id == r.packet_id);
  CHECK(d.record->mac == r.mac);
  CHECK(d.record->host_time_sec == r.host_time_sec);
  CHECK(d.record->host_time_usec == r.host_time_usec);
  CHECK(d.record->timestamp_low_us == r.timestamp_low_us);
  CHECK(d.record->bfee_count == r.bfee_count);
  CHECK(d.record->noise_dbm == r.noise_dbm);
  CHECK(d.record->iq == r.iq);
}

TEST_CASE("A stock record's frame is stamped with the reception time and has no peer") {
  wsr::csi::CsiRecord r = WsrRecord();
  r.format = wsr::csi::RecordFormat::kStock;
  r.host_time_sec = r.host_time_usec = 0;
  r.packet_id = 0;
  r.mac = {};
  std::string error;
  const auto f = wd::ToCsiFrameMsg(MessageOf(r), "rx", "base_link", 0, wd::SourceKind::kNetlink, &error);
  INFO(error);
  REQUIRE(f);
  CHECK(f->format() == 0);
  CHECK(f->peer_mac().empty());
  CHECK(wd::TimeToNs(f->host_time()) == 1700000000123456789);
  CHECK(wd::FromCsiFrameMsg(*f).record);
}

TEST_CASE("A connector message that is not a CSI record, or does not decode, gives no frame") {
  auto m = MessageOf(WsrRecord());
  m.code = 0xC1;
  CHECK_THAT(
      ErrorOf([&](std::string* e) { return wd::ToCsiFrameMsg(m, "rx", "base_link", 0, wd::SourceKind::kNetlink, e); }),
      Catch::Contains("connector code 193"));
  m = MessageOf(WsrRecord());
  m.body.resize(m.body.size() / 2);
  CHECK_THAT(
      ErrorOf([&](std::string* e) { return wd::ToCsiFrameMsg(m, "rx", "base_link", 0, wd::SourceKind::kNetlink, e); }),
      Catch::StartsWith("payload: "));
}

TEST_CASE("A CSI frame whose header disagrees with its payload names the field") {
  auto f = Frame();
  f.payload({});
  CHECK(wd::FromCsiFrameMsg(f).error == "payload: empty");
  f = Frame();
  f.payload(std::vector<uint8_t>(f.payload().begin(), f.payload().begin() + 10));
  CHECK_THAT(wd::FromCsiFrameMsg(f).error, Catch::StartsWith("payload: "));
  f = Frame();
  f.packet_id(f.packet_id() + 1);
  CHECK_THAT(wd::FromCsiFrameMsg(f).error, Catch::StartsWith("packet_id 70124 != payload's 70123"));
  f = Frame();
  f.nrx(2);
  CHECK_THAT(wd::FromCsiFrameMsg(f).error, Catch::StartsWith("nrx/ntx 2/1"));
  f = Frame();
  f.peer_mac("00:21:6A:3F:17:5B");
  CHECK_THAT(wd::FromCsiFrameMsg(f).error, Catch::StartsWith("peer_mac '00:21:6A:3F:17:5B'"));
  // The MAC compares case-insensitively.
  f = Frame();
  f.peer_mac("00:21:6a:3f:17:5a");
  CHECK(wd::FromCsiFrameMsg(f).record);
  // The robot and sequence number are reported whatever else is wrong (the caller routes by them).
  f = Frame();
  f.payload({});
  CHECK(wd::FromCsiFrameMsg(f).robot == "rx");
  CHECK(wd::FromCsiFrameMsg(f).frame_seq == 17u);
}

// ---- poses -------------------------------------------------------------------------------------

TEST_CASE("A pose with orientation survives ToPoseMsg and FromPoseMsg, its time bit for bit") {
  wsr::trajectory::PoseSample p;
  p.t_s = 1624839918.663507;
  p.position_m = Eigen::Vector3d(1.25, -0.5, 0.06);
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  const auto msg = wd::ToPoseMsg(p, "world");
  CHECK(msg.header().frame_id() == "world");
  std::string error;
  const auto back = wd::FromPoseMsg(msg, &error);
  INFO(error);
  REQUIRE(back);
  CHECK(SameBits(back->t_s, p.t_s));
  CHECK(back->position_m == p.position_m);
  REQUIRE(back->orientation);
  CHECK(back->orientation->angularDistance(*p.orientation) == Approx(0.0).margin(1e-12));
  // The same through nav_msgs/Odometry.
  nav_msgs::msg::Odometry odom;
  odom.header(msg.header());
  odom.pose().pose(msg.pose());
  const auto from_odom = wd::FromOdometryMsg(odom, &error);
  REQUIRE(from_odom);
  CHECK(SameBits(from_odom->t_s, p.t_s));
  CHECK(from_odom->position_m == p.position_m);
}

TEST_CASE("A pose without orientation goes out as the identity, and a zero quaternion comes in as none") {
  wsr::trajectory::PoseSample p;
  p.t_s = 100.5;
  p.position_m = Eigen::Vector3d(0, 1, 2);
  auto msg = wd::ToPoseMsg(p, "world");
  CHECK(msg.pose().orientation().w() == 1.0);
  CHECK(msg.pose().orientation().x() == 0.0);
  msg.pose().orientation().w(0.0);
  std::string error;
  const auto back = wd::FromPoseMsg(msg, &error);
  REQUIRE(back);
  CHECK_FALSE(back->orientation);
}

TEST_CASE("A pose that is not finite, not a rotation or badly stamped names the field") {
  auto bad = [](auto edit) {
    wsr::trajectory::PoseSample p;
    p.t_s = 10.0;
    auto msg = wd::ToPoseMsg(p, "world");
    edit(msg);
    return ErrorOf([&](std::string* e) { return wd::FromPoseMsg(msg, e); });
  };
  CHECK(bad([](auto& m) { m.pose().position().x(kNaN); }) == "position is not finite");
  CHECK(bad([](auto& m) { m.pose().position().z(kInf); }) == "position is not finite");
  CHECK(bad([](auto& m) { m.pose().orientation().y(kNaN); }) == "orientation is not finite");
  CHECK_THAT(bad([](auto& m) { m.pose().orientation().w(2.0); }), Catch::Contains("is not a unit quaternion"));
  CHECK_THAT(bad([](auto& m) { m.header().stamp().nanosec(1000000000u); }), Catch::StartsWith("stamp.nanosec"));
  // Within 10 % of unit length is a rotation (normalised on the way in).
  CHECK(bad([](auto& m) { m.pose().orientation().w(1.05); }) == "(accepted)");
}

// ---- link windows ------------------------------------------------------------------------------

TEST_CASE("A link window survives ToLinkWindowMsg and FromLinkWindowMsg field for field") {
  const wsr::pairing::LinkWindow w = Window();
  // The last pair lies after the trajectory: its position is NaN, the others are interpolated.
  REQUIRE(w.packets.back().t_s > w.trajectory.back().t_s);
  REQUIRE(std::isnan(w.packets.back().position_m.x()));
  REQUIRE(w.packets.front().position_m.allFinite());
  const wsr_msgs::msg::LinkWindow m = wd::ToLinkWindowMsg(w);
  CHECK(m.status() == 24);
  CHECK(m.product().size() == 60 * w.packets.size());
  CHECK(m.packet_position_m().size() == 3 * w.packets.size());
  std::string error;
  const auto back = wd::FromLinkWindowMsg(m, &error);
  INFO(error);
  REQUIRE(back);
  CheckSameWindow(*back, w);
  for (const auto status : {wsr::pairing::LinkStatus::kOk, wsr::pairing::LinkStatus::kNoForwardPackets}) {
    wsr::pairing::LinkWindow v = Window(0);
    v.status = status;
    const auto b = wd::FromLinkWindowMsg(wd::ToLinkWindowMsg(v), &error);
    REQUIRE(b);
    CHECK(b->status == status);
    CHECK(b->packets.empty());
  }
}

TEST_CASE("Link window statuses are the Bearing codes 0, 1 and 24") {
  CHECK(wd::ToBearingCode(wsr::pairing::LinkStatus::kOk) == wd::BearingCode::kOk);
  CHECK(wd::ToBearingCode(wsr::pairing::LinkStatus::kNoForwardPackets) == wd::BearingCode::kNoForwardPackets);
  CHECK(wd::ToBearingCode(wsr::pairing::LinkStatus::kNeighbourStreamStopped) ==
        wd::BearingCode::kNeighbourStreamStopped);
}

TEST_CASE("A link window with wrong sizes, non-finite values or an unknown status names the field") {
  const wsr_msgs::msg::LinkWindow good = wd::ToLinkWindowMsg(Window());
  auto m = good;
  m.product().pop_back();
  CHECK(LinkWindowError(m) == "product has 719 values, expected 60 x 12");
  m = good;
  m.packet_position_m().clear();
  CHECK(LinkWindowError(m) == "packet_position_m has 0 values, expected 3 x 12");
  m = good;
  m.pose_position_m().push_back(1.0);
  CHECK(LinkWindowError(m) == "pose_position_m has 19 values, expected 3 x 6");
  m = good;
  m.status(5);
  CHECK(LinkWindowError(m) == "status 5 is not a link window status (0, 1 or 24)");
  m = good;
  m.window_end().nanosec(1000000000u);
  CHECK_THAT(LinkWindowError(m), Catch::StartsWith("a window time has nanosec"));
  m = good;
  m.packet_time_s()[3] = kNaN;
  CHECK(LinkWindowError(m) == "packet_time_s[3] is not finite");
  m = good;
  m.product()[60 * 2 + 2 * 7 + 1] = kInf;
  CHECK(LinkWindowError(m) == "product[2][7] is not finite");
  m = good;
  m.pose_position_m()[3 * 1 + 2] = kNaN;
  CHECK(LinkWindowError(m) == "pose 1 is not finite");
  m = good;
  m.pose_time_s()[4] = m.pose_time_s()[2];
  CHECK(LinkWindowError(m) == "pose_time_s goes backwards at pose 4");
  // A pair inside the trajectory must have a position; outside it NaN (or a position) is fine, Inf is not.
  m = good;
  m.packet_position_m()[3 * 5] = kNaN;
  CHECK(LinkWindowError(m) == "packet_position_m[5] is not finite inside the trajectory");
  m = good;
  m.packet_position_m()[3 * 11 + 1] = kInf;
  CHECK(LinkWindowError(m) == "packet_position_m[11] is not finite or NaN");
  m = good;
  m.packet_position_m()[3 * 11] = m.packet_position_m()[3 * 11 + 1] = m.packet_position_m()[3 * 11 + 2] = 0.5;
  CHECK(LinkWindowError(m) == "(accepted)");
}

// ---- results -----------------------------------------------------------------------------------

namespace {

wd::BearingContext Context() {
  wd::BearingContext c;
  c.request_id = 31;
  c.requester = "base";
  c.robot = "rx";
  c.neighbour = "tx3";
  c.window_id = 4;
  c.window_start_s = 1624839918.66;
  c.window_end_s = 1624839931.2;
  c.last_packet_received_ns = 1700000002000000001;
  c.frame_id = "world";
  return c;
}

wsr::pipeline::LinkAperture Aperture() {
  wsr::pipeline::LinkAperture a;
  a.start_position_m = Eigen::Vector3d(0.5, -0.25, 0.06);
  a.data.displacement_m = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.2, 0.1, 0), Eigen::Vector3d(0.4, 0.5, 0)};
  a.packets_forward = 910;
  a.packets_reverse = 905;
  a.packets_used = 3;
  a.packet_times_s = {1624839920.0, 1624839921.0, 1624839925.0};
  return a;
}

wsr::pipeline::BearingEstimate Estimate() {
  wsr::pipeline::BearingEstimate e;
  e.azimuth_deg = -41.0;
  e.polar_deg = 80.0;
  e.profile_variance = 0.375;
  e.rejected = false;
  wsr::aoa::ProfilePeak p;
  p.azimuth_deg = -41.0;
  p.polar_deg = 80.0;
  p.magnitude = 1.0;
  e.top_peaks = {p};
  p.azimuth_deg = 133.0;
  p.polar_deg = 95.0;
  p.magnitude = 0.45;
  e.top_peaks.push_back(p);
  return e;
}

std::string BearingError(const wsr_msgs::msg::Bearing& b) {
  return ErrorOf([&](std::string* e) { return wd::FromBearingMsg(b, e); });
}

}  // namespace

TEST_CASE("A computed bearing survives ToBearingMsg and FromBearingMsg, measured from the aperture centroid") {
  const wsr_msgs::msg::Bearing msg = wd::ToBearingMsg(Context(), Estimate(), Aperture(), 12.5);
  CHECK(msg.status() == 0);
  CHECK(msg.request_id() == 31u);
  CHECK(msg.requester() == "base");
  CHECK(msg.header().frame_id() == "world");
  // Stamped at the measurement: the mean time of the packets used (the centroid's instant), not when sent.
  CHECK(wd::FromTimeMsg(msg.header().stamp()) == Approx(1624839922.0).margin(1e-6));
  CHECK(msg.origin() == wsr_msgs::msg::Bearing_Constants::ORIGIN_APERTURE_CENTROID);
  CHECK(std::isnan(msg.range_m()));
  // REP-103: radians on the wire; -41 deg and 10 deg elevation (polar 80).
  CHECK(msg.azimuth_rad() == Approx(-41.0 * wsr::kPi / 180.0));
  CHECK(msg.elevation_rad() == Approx(10.0 * wsr::kPi / 180.0));
  CHECK(SameBits(wd::FromTimeMsg(msg.window_start()), 1624839918.66));
  CHECK(wd::TimeToNs(msg.last_packet_received()) == 1700000002000000001);
  CHECK(msg.compute_time_ms() == 12.5);
  CHECK(msg.packets_forward() == 910u);
  REQUIRE(msg.top_peaks().size() == 2);
  CHECK(msg.top_peaks()[1].elevation_rad() == Approx(-5.0 * wsr::kPi / 180.0));  // 90° − polar 95°
  CHECK(msg.top_peaks()[1].azimuth_rad() == Approx(133.0 * wsr::kPi / 180.0));
  std::string error;
  const auto b = wd::FromBearingMsg(msg, &error);
  INFO(error);
  REQUIRE(b);
  CHECK(b->ok);
  CHECK(b->robot == "rx");
  CHECK(b->neighbour == "tx3");
  CHECK(b->window_id == 4u);
  CHECK(b->azimuth_deg == Approx(-41.0));
  CHECK(b->window_start_s == Approx(1624839918.66));
  CHECK(b->elevation_deg == Approx(10.0));
  CHECK(b->profile_variance == 0.375);
  CHECK(b->accepted);
  CHECK(b->packets_used == 3u);
  CHECK(b->start_position_m == Eigen::Vector3d(0.5, -0.25, 0.06));
  // The centroid of the displacements (0,0,0), (0.2,0.1,0), (0.4,0.5,0).
  CHECK(b->aperture_centroid_m.x() == Approx(0.2));
  CHECK(b->aperture_centroid_m.y() == Approx(0.2));
  CHECK(b->aperture_centroid_m.z() == 0.0);
}

TEST_CASE("A near-field bearing from the start pose carries its origin, range and the start's instant") {
  wsr::pipeline::BearingEstimate e = Estimate();
  e.origin = wsr::pipeline::BearingOrigin::kStartPose;
  e.origin_m = Eigen::Vector3d::Zero();
  e.near_field.valid = true;
  e.near_field.polar_deg = 84.0;  // physical: 6 degrees up
  e.estimated_range_m = 4.2;
  e.range_sigma_m = 0.6;
  e.range_resolved = true;
  const wsr_msgs::msg::Bearing msg = wd::ToBearingMsg(Context(), e, Aperture(), 1.0);
  CHECK(msg.origin() == wsr_msgs::msg::Bearing_Constants::ORIGIN_START);
  CHECK(wd::FromTimeMsg(msg.header().stamp()) == Approx(1624839918.66).margin(1e-6));  // the window's start
  CHECK(msg.origin_position().x() == 0.5);                                             // the start position itself
  CHECK(msg.origin_position().y() == -0.25);
  CHECK(msg.elevation_rad() == Approx(6.0 * wsr::kPi / 180.0));
  CHECK(msg.range_m() == 4.2);
  CHECK(msg.range_sigma_m() == 0.6);
  std::string error;
  const auto b = wd::FromBearingMsg(msg, &error);
  INFO(error);
  REQUIRE(b);
  CHECK(b->range_m == 4.2);
  CHECK(b->origin_position_m == Eigen::Vector3d(0.5, -0.25, 0.06));

  // Unresolved: no range on the wire, whatever the search's median was.
  e.range_resolved = false;
  const wsr_msgs::msg::Bearing far = wd::ToBearingMsg(Context(), e, Aperture(), 1.0);
  CHECK(std::isnan(far.range_m()));
  CHECK(std::isnan(far.range_sigma_m()));
  // The default (plane wave): measured from start + centroid, at the mean packet time.
  const wsr_msgs::msg::Bearing plane = wd::ToBearingMsg(Context(), Estimate(), Aperture(), 1.0);
  CHECK(plane.origin_position().x() == Approx(0.5 + 0.2));
  CHECK(plane.origin_position().y() == Approx(-0.25 + 0.2));

  // A range without its uncertainty, a negative one, an unknown origin: refused by name.
  auto bad = msg;
  bad.range_sigma_m(std::numeric_limits<double>::quiet_NaN());
  CHECK_THAT(BearingError(bad), Catch::StartsWith("range_m 4.2"));
  bad = msg;
  bad.range_m(-1.0);
  CHECK_THAT(BearingError(bad), Catch::StartsWith("range_m -1"));
  bad = msg;
  bad.origin(7);
  CHECK(BearingError(bad) == "origin 7 is unknown");
}

TEST_CASE("A failed aperture or a failure answer converts as not ok, with its reason") {
  wsr::pipeline::LinkAperture a = Aperture();
  a.status = wsr::pipeline::BearingStatus::kTooFewPackets;
  a.detail = "3 packets inside the motion window, need 50";
  const wsr_msgs::msg::Bearing from_core = wd::ToBearingMsg(Context(), Estimate(), a, 0.1);
  CHECK(from_core.status() == 4);
  CHECK(from_core.azimuth_rad() == 0.0);
  CHECK(from_core.top_peaks().empty());
  std::string error;
  const auto b = wd::FromBearingMsg(from_core, &error);
  REQUIRE(b);
  CHECK_FALSE(b->ok);
  CHECK_FALSE(b->accepted);
  CHECK(b->status_message == a.detail);

  // An answer to a malformed request for every neighbour echoes its empty neighbour.
  wd::BearingContext c = Context();
  c.neighbour = "";
  const wsr_msgs::msg::Bearing failure = wd::ToBearingFailure(c, wd::BearingCode::kBadRequest, "mode 7 is unknown");
  CHECK(failure.status() == 23);
  const auto f = wd::FromBearingMsg(failure, &error);
  REQUIRE(f);
  CHECK_FALSE(f->ok);
  CHECK(f->neighbour.empty());
  CHECK(f->status_message == "mode 7 is unknown");
}

TEST_CASE("A bearing with a bad name, an unknown status or numbers out of range names the field") {
  const wsr_msgs::msg::Bearing good = wd::ToBearingMsg(Context(), Estimate(), Aperture(), 1.0);
  auto b = good;
  b.robot("r x");
  CHECK(BearingError(b) == "robot 'r x' is not a valid robot name");
  b = good;
  b.neighbour("");
  CHECK(BearingError(b) == "neighbour '' is not a valid robot name");
  b = good;
  b.status(99);
  CHECK(BearingError(b) == "status 99 is unknown");
  b = good;
  b.azimuth_rad(kNaN);
  CHECK_THAT(BearingError(b), Catch::StartsWith("azimuth_rad"));
  b = good;
  b.azimuth_rad(-41.0);  // a sender still writing degrees
  CHECK_THAT(BearingError(b), Catch::StartsWith("azimuth_rad -41"));
  b = good;
  b.elevation_rad(1.6);  // just over pi/2
  CHECK_THAT(BearingError(b), Catch::StartsWith("elevation_rad 1.6"));
  b = good;
  b.azimuth_rad(wsr::kPi);  // the boundary itself is an azimuth
  CHECK(BearingError(b) == "(accepted)");
  b = good;
  b.profile_variance(-0.5);
  CHECK_THAT(BearingError(b), Catch::StartsWith("profile_variance -0.5"));
  b = good;
  b.aperture_centroid().y(kInf);
  CHECK(BearingError(b) == "aperture_centroid is not finite");
  b = good;
  b.start_position().x(kNaN);
  CHECK(BearingError(b) == "start_position is not finite");
  // Every code of codes.hpp is known; a gap in the numbering is not.
  CHECK(wd::BearingCodeOf(25) == wd::BearingCode::kInternalError);
  CHECK(wd::BearingCodeOf(26) == wd::BearingCode::kTooManyRequests);
  CHECK(wd::BearingCodeOf(6) == wd::BearingCode::kTrajectoryGap);
  CHECK_FALSE(wd::BearingCodeOf(7));
  CHECK_FALSE(wd::BearingCodeOf(-1));
  CHECK(wd::FromCore(wsr::pipeline::BearingStatus::kNoMotion) == wd::BearingCode::kNoMotion);
}

TEST_CASE("A pose, window or bearing position beyond 1e4 m is refused by field, one at 1e4 m is not") {
  // Finite but absurd: a 1e154 m pose made an aoa-engine spend 34 s on one bearing.
  wsr::trajectory::PoseSample p;
  p.t_s = 10.0;
  auto pose = wd::ToPoseMsg(p, "odom");
  pose.pose().position().y(1e154);
  CHECK(ErrorOf([&](std::string* e) { return wd::FromPoseMsg(pose, e); }) == "position is beyond |1e4| m");
  pose.pose().position().y(-1e4);
  CHECK(ErrorOf([&](std::string* e) { return wd::FromPoseMsg(pose, e); }) == "(accepted)");
  nav_msgs::msg::Odometry odom;
  odom.pose().pose().orientation().w(1.0);
  odom.pose().pose().position().x(2e4);
  CHECK(ErrorOf([&](std::string* e) { return wd::FromOdometryMsg(odom, e); }) == "position is beyond |1e4| m");

  const wsr_msgs::msg::LinkWindow good = wd::ToLinkWindowMsg(Window());
  auto m = good;
  m.pose_position_m()[4] = 1.5e4;
  CHECK(LinkWindowError(m) == "pose_position_m of pose 1 is beyond |1e4| m");
  m = good;
  m.packet_position_m()[3 * 5 + 2] = -1e154;
  CHECK(LinkWindowError(m) == "packet_position_m[5] is beyond |1e4| m");

  const wsr_msgs::msg::Bearing bearing = wd::ToBearingMsg(Context(), Estimate(), Aperture(), 1.0);
  auto b = bearing;
  b.origin_position().x(1e5);
  CHECK(BearingError(b) == "origin_position is beyond |1e4| m");
  b = bearing;
  b.start_position().z(-2e4);
  CHECK(BearingError(b) == "start_position is beyond |1e4| m");
}

TEST_CASE("An AOA profile goes out with its grid, values in float") {
  wsr::aoa::AoaProfile p;
  p.grid = wsr::aoa::FullSphereGrid(4, 3);
  p.values = {0.0, 0.25, 0.5, 1.0, 0.125, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  const auto m = wd::ToAoaProfileMsg(Context(), p);
  CHECK(m.n_azimuth() == 4u);
  CHECK(m.n_polar() == 3u);
  CHECK(m.azimuth_min_rad() == Approx(p.grid.azimuth_min_deg * wsr::kPi / 180.0));
  CHECK(m.polar_max_rad() == Approx(p.grid.polar_max_deg * wsr::kPi / 180.0));
  CHECK(m.inclusive_endpoints() == p.grid.inclusive_endpoints);
  REQUIRE(m.values().size() == 12);
  CHECK(m.values()[3] == 1.0f);
  CHECK(m.values()[5] == static_cast<float>(0.1));
  CHECK(m.request_id() == 31u);
}

TEST_CASE("A localization goes out with its 2x2 covariance, the pose estimate with the ROS 6x6 layout") {
  wsr::localization::LocalizationResult r;
  r.ok = true;
  r.position_m = Eigen::Vector2d(-0.84, -0.29);
  r.covariance_m2 << 0.04, 0.01, 0.01, 0.09;
  r.rays_used = 3;
  r.rms_residual_m = 0.12;
  const wd::LocalizationContext where{"rx", 4, "map", 1624839918.66};
  const auto m = wd::ToLocalizationMsg(where, r, {"tx2", "tx3", "tx4"});
  CHECK(m.ok());
  CHECK(m.header().frame_id() == "map");
  CHECK(wd::FromTimeMsg(m.header().stamp()) == 1624839918.66);  // the window's start, not the send time
  CHECK(m.x_m() == -0.84);
  CHECK(m.y_m() == -0.29);
  CHECK(m.covariance_m2()[0] == 0.04);
  CHECK(m.covariance_m2()[1] == 0.01);
  CHECK(m.covariance_m2()[3] == 0.09);
  CHECK(m.rays_used() == 3);
  CHECK(m.neighbours_used().size() == 3);
  const auto e = wd::ToPoseEstimateMsg(where, r);
  CHECK(e.header().frame_id() == "map");
  CHECK(wd::FromTimeMsg(e.header().stamp()) == 1624839918.66);
  CHECK(e.pose().pose().position().x() == -0.84);
  CHECK(e.pose().pose().orientation().w() == 1.0);
  CHECK(e.pose().covariance()[0] == 0.04);  // xx
  CHECK(e.pose().covariance()[1] == 0.01);  // xy
  CHECK(e.pose().covariance()[6] == 0.01);  // yx
  CHECK(e.pose().covariance()[7] == 0.09);  // yy
  CHECK(e.pose().covariance()[14] == 1e6);  // z: not estimated
  CHECK(e.pose().covariance()[35] == 1e6);  // yaw: not estimated
}

// ---- requests, heartbeats, domain ids ------------------------------------------------------------

namespace {
wsr_msgs::msg::BearingRequest Request() {
  wsr_msgs::msg::BearingRequest r;
  r.header().stamp(wd::TimeFromNs(1700000003000000000));
  r.request_id(77);
  r.requester("wsr-cli-42");
  r.robot("rx");
  r.neighbour("tx2");
  r.mode(static_cast<uint8_t>(wd::RequestMode::kTimeWindow));
  r.window_start(wd::ToTimeMsg(1624839918.5));
  r.window_end(wd::ToTimeMsg(1624839930.25));
  r.want_profile(true);
  r.timeout_s(5.0);
  return r;
}
std::string RequestError(const wsr_msgs::msg::BearingRequest& r) {
  return ErrorOf([&](std::string* e) { return wd::FromBearingRequestMsg(r, e); });
}
}  // namespace

TEST_CASE("A bearing request converts to its values") {
  std::string error;
  const auto d = wd::FromBearingRequestMsg(Request(), &error);
  INFO(error);
  REQUIRE(d);
  CHECK(d->request_id == 77u);
  CHECK(d->requester == "wsr-cli-42");
  CHECK(d->robot == "rx");
  CHECK(d->neighbour == "tx2");
  CHECK(d->mode == wd::RequestMode::kTimeWindow);
  CHECK(d->sent_ns == 1700000003000000000);
  CHECK(d->window_start_s == 1624839918.5);
  CHECK(d->window_end_s == 1624839930.25);
  CHECK(d->want_profile);
  CHECK(d->timeout_s == 5.0);
  auto every = Request();
  every.neighbour("");
  every.mode(0);
  const auto e = wd::FromBearingRequestMsg(every, &error);
  REQUIRE(e);
  CHECK(e->neighbour.empty());
  CHECK(e->mode == wd::RequestMode::kLatest);
}

TEST_CASE("A malformed bearing request names the field") {
  auto r = Request();
  r.robot("");
  CHECK(RequestError(r) == "robot is empty");
  r = Request();
  r.robot("9rx");
  CHECK(RequestError(r) == "robot '9rx' is not a valid robot name");
  r = Request();
  r.neighbour("tx-2");
  CHECK(RequestError(r) == "neighbour 'tx-2' is not a valid robot name");
  r = Request();
  r.mode(3);
  CHECK(RequestError(r) == "mode 3 is unknown");
  for (const double t : {-1.0, 3601.0, kNaN}) {
    r = Request();
    r.timeout_s(t);
    CHECK_THAT(RequestError(r), Catch::StartsWith("timeout_s") && Catch::EndsWith("is outside [0, 3600]"));
  }
  r = Request();
  r.header().stamp().nanosec(1000000000u);
  CHECK(RequestError(r) == "header.stamp.nanosec >= 1e9");
  // What `ros2 topic pub` sends unless told otherwise: no stamp. It must be refused by name, not expire.
  r = Request();
  r.header().stamp(builtin_interfaces::msg::Time());
  CHECK_THAT(RequestError(r), Catch::StartsWith("header.stamp is zero"));
  r = Request();
  r.window_end(wd::ToTimeMsg(1624839900.0));
  CHECK(RequestError(r) == "window_end is before window_start");
}

TEST_CASE("A status heartbeat converts to its values, a malformed one names the field") {
  wsr_msgs::msg::ServiceStatus s;
  s.robot("tx2");
  s.service("csi-capture");
  s.state(static_cast<uint8_t>(wd::ServiceState::kFinished));
  s.published(12345);
  std::string error;
  const auto d = wd::FromServiceStatusMsg(s, &error);
  REQUIRE(d);
  CHECK(d->robot == "tx2");
  CHECK(d->service == "csi-capture");
  CHECK(d->state == wd::ServiceState::kFinished);
  CHECK(d->published == 12345u);
  auto bad = s;
  bad.state(5);
  CHECK(ErrorOf([&](std::string* e) { return wd::FromServiceStatusMsg(bad, e); }) == "state 5 is unknown");
  bad = s;
  bad.service("");
  CHECK(ErrorOf([&](std::string* e) { return wd::FromServiceStatusMsg(bad, e); }) == "service is empty");
  bad = s;
  bad.robot("");
  CHECK(ErrorOf([&](std::string* e) { return wd::FromServiceStatusMsg(bad, e); }) ==
        "robot '' is not a valid robot name");
}

TEST_CASE("csi-capture's frames per transmitter travel as named counters, one that names no MAC is refused") {
  wsr_msgs::msg::ServiceStatus s;
  s.robot("tx2");
  s.service("csi-capture");
  s.state(static_cast<uint8_t>(wd::ServiceState::kFinished));
  const wsr::csi::MacAddress other{0x00, 0x21, 0x6A, 0x53, 0x89, 0xD2};
  for (const auto& [name, value] : std::vector<std::pair<std::string, uint64_t>>{
           {wd::PublishedFromCounter(kMac), 1544}, {wd::PublishedFromCounter(other), 0}, {"non_csi_messages", 7}}) {
    wsr_msgs::msg::Counter c;
    c.name(name);
    c.value(value);
    s.counters().push_back(c);
  }
  CHECK(wd::PublishedFromCounter(kMac) == "published_from:00:21:6A:3F:17:5A");
  std::string error;
  const auto d = wd::FromServiceStatusMsg(s, &error);
  REQUIRE(d);
  CHECK(d->published_from == std::map<wsr::csi::MacAddress, uint64_t>{{kMac, 1544}, {other, 0}});
  s.counters()[1].name("published_from:00:21:6A");
  CHECK(ErrorOf([&](std::string* e) { return wd::FromServiceStatusMsg(s, e); }) ==
        "counter 'published_from:00:21:6A' names no MAC address");
}

TEST_CASE("A DDS domain id is digits only, 0 to 101") {
  CHECK(wd::ParseDomainId("0") == 0);
  CHECK(wd::ParseDomainId("7") == 7);
  CHECK(wd::ParseDomainId("101") == 101);
  CHECK(wd::ParseDomainId("042") == 42);
  for (const char* bad : {"", "102", "300", "abc", "7x", "-1", " 7", "+7", "1e2", "0007"}) {
    INFO(bad);
    CHECK_FALSE(wd::ParseDomainId(bad));
  }
  CHECK(wd::kMaxDomainId == 101);
}
