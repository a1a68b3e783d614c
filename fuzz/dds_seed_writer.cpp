// Writes the DDS harness's seeds: one valid sample of every wire type (dds_wire_types.hpp), made with
// our To*Msg conversions where there is one, as [type][CDR bytes] files in the directory given.
// Usage: wsr-fuzz-dds-seeds DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dds_wire_types.hpp"
#include "wsr/csi/csi_record.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

namespace {

namespace msgs = wsr_msgs::msg;
using wsr::fuzz::WireType;

bool Write(const std::string& dir, WireType type, const std::vector<uint8_t>& cdr, const std::string& suffix = "") {
  const std::string path = dir + "/seed_" + std::to_string(static_cast<int>(type)) + suffix + ".bin";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  const char selector = static_cast<char>(type);
  out.write(&selector, 1);
  out.write(reinterpret_cast<const char*>(cdr.data()), static_cast<std::streamsize>(cdr.size()));
  return !cdr.empty() && static_cast<bool>(out);
}

wsr::csi::CsiRecord Record() {
  wsr::csi::CsiRecord r;
  r.format = wsr::csi::RecordFormat::kWsr;
  r.nrx = 3;
  r.ntx = 1;
  r.rssi_a_db = 40;
  r.rssi_b_db = 38;
  r.rssi_c_db = 41;
  r.antenna_sel = 0x24;  // chains 1, 2, 3
  r.host_time_sec = 1624839918;
  r.host_time_usec = 123456;
  r.mac = {0x00, 0x21, 0x6A, 0x53, 0x89, 0xD2};
  r.packet_id = 12;
  for (int i = 0; i < 2 * 30 * 3; ++i) r.iq.push_back(static_cast<int8_t>(i % 37 - 18));
  return r;
}

wsr::pairing::LinkWindow Window() {
  wsr::pairing::LinkWindow w;
  w.robot = "rx";
  w.neighbour = "tx2";
  w.window_id = 3;
  for (int i = 0; i < 3; ++i) {
    wsr::trajectory::PoseSample s;
    s.t_s = 1624839918.0 + 0.1 * i;
    s.position_m = Eigen::Vector3d(0.1 * i, 0.02 * i, 0.06);
    w.trajectory.push_back(s);
  }
  w.window_start_s = w.trajectory.front().t_s;
  w.window_end_s = w.trajectory.back().t_s;
  for (int i = 0; i < 2; ++i) {
    wsr::pipeline::PairedPacket p;
    p.t_s = 1624839918.05 + 0.1 * i;
    for (int s = 0; s < 30; ++s) p.product[s] = {0.5 * s, -0.25 * i};
    w.packets.push_back(p);
  }
  wsr::pipeline::PositionPackets(w.trajectory, &w.packets);
  w.packets_forward = w.packets_reverse = 2;
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  bool ok = true;

  wsr::capture::ConnectorMessage connector;
  connector.code = wsr::csi::kBfeeCode;
  connector.body = wsr::csi::EncodeRecordBody(Record());
  std::string error;
  auto frame = wsr::dds::ToCsiFrameMsg(connector, "rx", "rx/base_link", 7, wsr::dds::SourceKind::kDatReplay, &error);
  ok = frame && Write(dir, WireType::kCsiFrame, wsr::fuzz::Serialize<msgs::CsiFramePubSubType>(*frame)) && ok;

  wsr::trajectory::PoseSample pose;
  pose.t_s = 1624839918.25;
  pose.position_m = Eigen::Vector3d(1.0, -0.5, 0.06);
  pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  auto pose_msg = wsr::dds::ToPoseMsg(pose, "odom");
  ok = Write(dir, WireType::kPoseStamped, wsr::fuzz::Serialize<geometry_msgs::msg::PoseStampedPubSubType>(pose_msg)) &&
       ok;

  nav_msgs::msg::Odometry odom;
  odom.header(pose_msg.header());
  odom.child_frame_id("base_link");
  odom.pose().pose(pose_msg.pose());
  ok = Write(dir, WireType::kOdometry, wsr::fuzz::Serialize<nav_msgs::msg::OdometryPubSubType>(odom)) && ok;

  auto window = wsr::dds::ToLinkWindowMsg(Window());
  ok = Write(dir, WireType::kLinkWindow, wsr::fuzz::Serialize<msgs::LinkWindowPubSubType>(window)) && ok;

  msgs::BearingRequest request;
  request.header().stamp(wsr::dds::TimeFromNs(1700000000123456789));
  request.request_id(4);
  request.requester("wsr-cli-1");
  request.robot("rx");
  request.neighbour("tx2");
  request.mode(2);
  request.window_start(wsr::dds::ToTimeMsg(1624839918.0));
  request.window_end(wsr::dds::ToTimeMsg(1624839919.0));
  request.timeout_s(5.0);
  ok = Write(dir, WireType::kBearingRequest, wsr::fuzz::Serialize<msgs::BearingRequestPubSubType>(request)) && ok;

  wsr::dds::BearingContext context;
  context.request_id = 4;
  context.requester = "wsr-cli-1";
  context.robot = "rx";
  context.neighbour = "tx2";
  auto bearing = wsr::dds::ToBearingFailure(context, wsr::dds::BearingCode::kNoMotion, "no motion window yet");
  ok = Write(dir, WireType::kBearing, wsr::fuzz::Serialize<msgs::BearingPubSubType>(bearing)) && ok;
  msgs::BearingPeak peak;
  peak.azimuth_rad(0.5);
  peak.magnitude(1.0);
  bearing.status(0);
  bearing.status_message("");
  bearing.azimuth_rad(0.5);
  bearing.profile_variance(0.1);
  bearing.accepted(true);
  bearing.top_peaks({peak});
  ok = Write(dir, WireType::kBearing, wsr::fuzz::Serialize<msgs::BearingPubSubType>(bearing), "_ok") && ok;

  msgs::ServiceStatus status;
  status.robot("rx");
  status.service("aoa-engine");
  status.state(1);
  msgs::Counter counter;
  counter.name("bearings");
  counter.value(3);
  status.counters({counter});
  ok = Write(dir, WireType::kServiceStatus, wsr::fuzz::Serialize<msgs::ServiceStatusPubSubType>(status)) && ok;

  wsr::capture::TokenMessage token;
  token.channel = 108;
  token.sender = "rx";
  token.holder = "tx2";
  token.origin = wsr::capture::TokenOrigin::kClaim;
  token.lease_remaining_ns = 2'000'000'000;
  auto token_msg = wsr::dds::ToTokenMsg(token, 1700000000000000000);
  ok = Write(dir, WireType::kRequesterToken, wsr::fuzz::Serialize<msgs::RequesterTokenPubSubType>(token_msg)) && ok;

  msgs::Localization localization;
  localization.robot("rx");
  ok = Write(dir, WireType::kLocalization, wsr::fuzz::Serialize<msgs::LocalizationPubSubType>(localization)) && ok;

  msgs::AoaProfile profile;
  profile.robot("rx");
  profile.n_azimuth(4);
  profile.n_polar(1);
  profile.values({0.1f, 1.0f, 0.3f, 0.2f});
  ok = Write(dir, WireType::kAoaProfile, wsr::fuzz::Serialize<msgs::AoaProfilePubSubType>(profile)) && ok;

  if (!ok) {
    std::fprintf(stderr, "wsr-fuzz-dds-seeds: could not make every seed in %s\n", dir.c_str());
    return 1;
  }
  return 0;
}
