// DDS Security over real Fast DDS participants on loopback (docs/security.md): the keystore `wsr security`
// writes is accepted by Fast DDS's builtin plugins; on a secured domain a participant without a
// certificate neither discovers, reads nor writes; a robot with a valid certificate cannot publish
// another robot's topics; and the secured demo team gives the offline bearings while an outsider on its
// domain replays the attacks of issue 11 (forged bearings, requests stamped ten years ahead, injected CSI
// and a pose at 1e154 m).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include "test_data.hpp"
#include "test_domain.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/dataset/evaluation.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/security.hpp"
#include "wsr/dds/topics.hpp"

namespace {

namespace fs = std::filesystem;
using wsr::test::RunCommand;

int TestDomain() { return wsr::test::ClaimTestDomain(); }
std::string Wsr() { return std::string(WSR_BINARY_DIR) + "/tools/wsr/wsr"; }

// A keystore with robots rx and tx2 and an operator op, for domain 'domain' only.
std::string MakeKeystore(const std::string& dir, int domain) {
  const std::string d = std::to_string(domain);
  const auto init = RunCommand(Wsr() + " security init --keystore " + dir + " --domains " + d + "-" + d);
  INFO(init.err);
  REQUIRE(init.exit_code == 0);
  const auto add = RunCommand(Wsr() + " security add --keystore " + dir + " --robot rx --robot tx2 --operator op");
  INFO(add.err);
  REQUIRE(add.exit_code == 0);
  return dir + "/enclaves/";
}

wsr::dds::ParticipantOptions Options(const std::string& name, const std::string& enclave) {
  wsr::dds::ParticipantOptions o;
  o.domain_id = TestDomain();
  o.name = name;
  o.security_enclave = enclave;
  return o;
}

geometry_msgs::msg::PoseStamped Pose(double x_m) {
  geometry_msgs::msg::PoseStamped p;
  p.header().stamp(wsr::dds::WallClockNow());
  p.header().frame_id("odom");
  p.pose().position().x(x_m);
  p.pose().orientation().w(1.0);
  return p;
}

wsr_msgs::msg::Bearing ForgedBearing(uint32_t window_id) {
  wsr_msgs::msg::Bearing b;
  b.header().stamp(wsr::dds::WallClockNow());
  b.header().frame_id("odom");
  b.robot("rx");
  b.neighbour("tx2");
  b.window_id(window_id);
  b.status(wsr_msgs::msg::Bearing_Constants::STATUS_OK);
  b.azimuth_rad(1.0);
  b.profile_variance(0.1);
  b.accepted(true);
  b.packets_used(500);
  b.range_m(std::nan(""));
  b.range_sigma_m(std::nan(""));
  return b;
}

void Flip(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = wsr::test::Slurp(path);
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

}  // namespace

TEST_CASE("wsr security writes enclaves that check, refuses to overwrite a CA, and names a tampered file",
          "[sanitize]") {
  const std::string dir = wsr::test::MakeTempDir("wsr_keystore");
  const std::string enclaves = MakeKeystore(dir + "/ks", TestDomain());
  for (const char* member : {"rx", "tx2", "op"}) {
    INFO(member);
    CHECK(wsr::dds::CheckEnclave(enclaves + member).empty());
    // The private key is its owner's alone.
    CHECK((fs::status(enclaves + member + "/key.pem").permissions() & fs::perms::group_read) == fs::perms::none);
  }
  const auto again = RunCommand(Wsr() + " security init --keystore " + dir + "/ks");
  CHECK(again.exit_code == 2);
  CHECK(again.err.find("already holds a keystore") != std::string::npos);

  // A grant edited after signing (tx2 granting itself rx's topics) no longer verifies.
  fs::copy(enclaves + "tx2", dir + "/edited");
  Flip(dir + "/edited/permissions.p7s", "rt/wsr/tx2/*", "rt/wsr/rx/*");
  const auto edited = RunCommand(Wsr() + " security check --enclave " + dir + "/edited");
  CHECK(edited.exit_code == 2);
  CHECK(edited.err.find("permissions.p7s' is not signed by") != std::string::npos);
  // Another member's key.
  fs::copy(enclaves + "tx2", dir + "/wrong_key");
  fs::copy_file(enclaves + "rx/key.pem", dir + "/wrong_key/key.pem", fs::copy_options::overwrite_existing);
  CHECK(wsr::dds::CheckEnclave(dir + "/wrong_key").find("is not the key of") != std::string::npos);
  // A participant refuses such an enclave naming the file, and a service exits with 2 (a config error,
  // which systemd does not restart) saying the same.
  CHECK_THROWS_WITH(wsr::dds::Participant(Options("wsr/test/edited", dir + "/edited")),
                    Catch::Contains("permissions.p7s"));
  {
    std::ofstream c(dir + "/rx.yaml");
    c << "robot:\n  name: rx\n  mac: \"00:21:6A:53:89:D2\"\n  neighbours:\n    - name: tx2\n      mac: "
         "\"00:21:6A:3F:17:5A\"\n"
      << "dds:\n  domain_id: " << TestDomain() << "\n  security_enclave: " << dir << "/edited\n"
      << "aoa_engine:\n  auto_publish: false\n";
  }
  const auto service =
      RunCommand(std::string(WSR_BINARY_DIR) + "/services/aoa-engine/wsr-aoa-engine --config " + dir + "/rx.yaml");
  CHECK(service.exit_code == 2);
  CHECK(service.err.find("config error") != std::string::npos);
  CHECK(service.err.find("permissions.p7s' is not signed by") != std::string::npos);

  // Rotation: re-issuing rx gives a new key and certificate that check.
  const std::string old_cert = wsr::test::Slurp(enclaves + "rx/cert.pem");
  REQUIRE(RunCommand(Wsr() + " security add --keystore " + dir + "/ks --robot rx").exit_code == 0);
  CHECK(wsr::test::Slurp(enclaves + "rx/cert.pem") != old_cert);
  CHECK(wsr::dds::CheckEnclave(enclaves + "rx").empty());
  fs::remove_all(dir);
}

TEST_CASE("On a secured domain a participant without a certificate neither discovers, reads nor writes", "[sanitize]") {
  const std::string dir = wsr::test::MakeTempDir("wsr_secured");
  const std::string enclaves = MakeKeystore(dir + "/ks", TestDomain());
  wsr::dds::Participant rx(Options("wsr/test/rx", enclaves + "rx"));
  wsr::dds::Participant op(Options("wsr/test/op", enclaves + "op"));
  wsr::dds::Participant outsider(Options("wsr/test/outsider", ""));
  wsr::dds::Notifier notifier;
  auto rx_poses = rx.CreateWriter<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(
      wsr::dds::PoseTopic("rx"), wsr::dds::TopicKind::kPose);
  auto rx_bearings_in = rx.CreateReader<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing, 100, &notifier);
  auto op_poses = op.CreateReader<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(
      wsr::dds::PoseTopic("rx"), wsr::dds::TopicKind::kPose, 1000, &notifier);
  auto outsider_poses =
      outsider.CreateReader<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(
          wsr::dds::PoseTopic("rx"), wsr::dds::TopicKind::kPose, 1000, &notifier);
  auto outsider_bearings = outsider.CreateWriter<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing);

  // The authenticated pair matches (the positive control: security works at all) ...
  REQUIRE(rx_poses->WaitForReaders(1, std::chrono::seconds(20)));
  // ... and keeps writing until the operator has 50 poses, the outsider forging bearings all along.
  int op_got = 0, written = 0;
  const auto start = std::chrono::steady_clock::now();
  while (op_got < 50 && std::chrono::steady_clock::now() - start < std::chrono::seconds(30)) {
    rx_poses->Write(Pose(0.01 * written));
    outsider_bearings->Write(ForgedBearing(static_cast<uint32_t>(written + 1)));
    ++written;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    op_got += static_cast<int>(op_poses->queue().TakeAll().size());
  }
  REQUIRE(op_got >= 50);
  // By then the secured side has had 'written' chances to hear the outsider: nothing matched either way.
  CHECK(rx_poses->MatchedReaders() == 1);
  CHECK(outsider_poses->MatchedWriters() == 0);
  CHECK(outsider_poses->queue().TakeAll().empty());
  CHECK(outsider_bearings->MatchedReaders() == 0);
  CHECK(rx_bearings_in->MatchedWriters() == 0);
  CHECK(rx_bearings_in->queue().TakeAll().empty());
  fs::remove_all(dir);
}

TEST_CASE("A robot with a valid certificate cannot publish another robot's topics, and an operator may only request",
          "[sanitize]") {
  const std::string dir = wsr::test::MakeTempDir("wsr_grants");
  const std::string enclaves = MakeKeystore(dir + "/ks", TestDomain());
  wsr::dds::Participant tx2(Options("wsr/test/tx2", enclaves + "tx2"));
  // Access control refuses the endpoints when they are created (and a remote reader checks the
  // writer's signed permissions again before matching it).
  CHECK_THROWS_WITH((tx2.CreateWriter<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
                        wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing)),
                    Catch::Contains("cannot create a DataWriter on rt/wsr/rx/bearing"));
  CHECK_THROWS((tx2.CreateWriter<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(
      wsr::dds::PoseTopic("rx"), wsr::dds::TopicKind::kPose)));
  CHECK_THROWS((tx2.CreateWriter<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      wsr::dds::CsiTopic("rx"), wsr::dds::TopicKind::kCsi)));
  CHECK_THROWS((tx2.CreateWriter<wsr_msgs::msg::Localization, wsr_msgs::msg::LocalizationPubSubType>(
      wsr::dds::LocalizationTopic("rx"), wsr::dds::TopicKind::kLocalization)));
  // rx's link windows (its CSI products) are rx's alone to read.
  wsr::dds::Notifier notifier;
  CHECK_THROWS((tx2.CreateReader<wsr_msgs::msg::LinkWindow, wsr_msgs::msg::LinkWindowPubSubType>(
      wsr::dds::LinkWindowTopic("rx"), wsr::dds::TopicKind::kLinkWindow, 4, &notifier)));
  // Of rx's CSI only rx's frames of tx2's own packets (their link), not rx's whole stream or rx's frames
  // of another robot's packets.
  CHECK_THROWS((tx2.CreateReader<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      wsr::dds::CsiTopic("rx"), wsr::dds::TopicKind::kCsi, 4, &notifier)));
  CHECK_THROWS((tx2.CreateReader<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      wsr::dds::LinkCsiTopic("rx", "tx3"), wsr::dds::TopicKind::kCsi, 4, &notifier)));
  // Its own topics (its links' CSI among them), and reading the neighbours' CSI it pairs with, are allowed.
  CHECK_NOTHROW((tx2.CreateWriter<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      wsr::dds::BearingTopic("tx2"), wsr::dds::TopicKind::kBearing)));
  CHECK_NOTHROW((tx2.CreateWriter<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      wsr::dds::LinkCsiTopic("tx2", "rx"), wsr::dds::TopicKind::kCsi)));
  CHECK_NOTHROW((tx2.CreateReader<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      wsr::dds::LinkCsiTopic("rx", "tx2"), wsr::dds::TopicKind::kCsi, 4, &notifier)));

  wsr::dds::Participant op(Options("wsr/test/op", enclaves + "op"));
  CHECK_THROWS((op.CreateWriter<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing)));
  CHECK_NOTHROW((op.CreateWriter<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
      wsr::dds::kBearingRequestTopic, wsr::dds::TopicKind::kBearingRequest)));
  CHECK_NOTHROW((op.CreateReader<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing, 4, &notifier)));
  fs::remove_all(dir);
}

TEST_CASE("The secured demo team gives the offline bearings while an outsider on its domain attacks it") {
  const std::string root = fs::weakly_canonical(wsr::test::RealRunsDir()).string();
  const std::string work = wsr::test::MakeTempDir("wsr_secure_demo");
  const int domain = TestDomain();
  const std::string cmd = Wsr() + " demo --secure --dataset " + root + " --work-dir " + work +
                          "/work --keep --speed 4 --json --domain " + std::to_string(domain) + " 2>" + work +
                          "/demo.log";
  std::string demo_out;
  int demo_rc = -1;
  std::thread demo([&] {
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return;
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, p)) > 0) demo_out.append(buffer, n);
    const int status = ::pclose(p);
    demo_rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  });

  // The outsider: issue 11's attacks, over and over while the demo runs. On the open team each of them
  // changed an answer or the localization (tests/integration/dds_integration_test.cpp's burst test).
  wsr::dds::Participant outsider(Options("wsr/test/outsider", ""));
  auto bearings = outsider.CreateWriter<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      wsr::dds::BearingTopic("rx"), wsr::dds::TopicKind::kBearing);
  auto requests = outsider.CreateWriter<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
      wsr::dds::kBearingRequestTopic, wsr::dds::TopicKind::kBearingRequest);
  auto poses = outsider.CreateWriter<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(
      wsr::dds::PoseTopic("rx"), wsr::dds::TopicKind::kPose);
  auto csi = outsider.CreateWriter<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      wsr::dds::CsiTopic("rx"), wsr::dds::TopicKind::kCsi);
  auto link_csi = outsider.CreateWriter<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(
      wsr::dds::LinkCsiTopic("rx", "tx2"), wsr::dds::TopicKind::kCsi);  // what tx2 pairs with
  const int64_t ten_years_ns = int64_t{10} * 365 * 24 * 3600 * 1000000000;
  int rounds = 0;
  int max_matched = 0;
  std::atomic<bool> demo_done{false};
  std::thread watcher([&] {
    demo.join();
    demo_done = true;
  });
  while (!demo_done) {
    for (int i = 0; i < 8; ++i) bearings->Write(ForgedBearing(0xFFFFFFF0u + static_cast<uint32_t>(i)));
    for (int i = 0; i < 20; ++i) {
      wsr_msgs::msg::BearingRequest r;
      r.header().stamp(wsr::dds::TimeFromNs(wsr::WallClockNs() + ten_years_ns));
      r.request_id(static_cast<uint32_t>(5000 + rounds * 20 + i));
      r.requester("future");
      r.robot("rx");
      r.neighbour("tx2");
      r.timeout_s(10.0);
      requests->Write(r);
    }
    poses->Write(Pose(1e154));
    wsr_msgs::msg::CsiFrame f;
    f.robot("rx");
    f.frame_seq(static_cast<uint32_t>(rounds));
    f.packet_id(static_cast<uint32_t>(rounds));
    f.payload(std::vector<uint8_t>(64, 0xBB));
    csi->Write(f);
    link_csi->Write(f);
    max_matched = std::max({max_matched, bearings->MatchedReaders(), requests->MatchedReaders(),
                            poses->MatchedReaders(), csi->MatchedReaders(), link_csi->MatchedReaders()});
    ++rounds;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  watcher.join();
  INFO(wsr::test::Slurp(work + "/demo.log"));
  REQUIRE(demo_rc == 0);
  CHECK(rounds > 20);       // the attack ran during the whole demo
  CHECK(max_matched == 0);  // and no secured participant ever matched it

  const auto demo_json = nlohmann::json::parse(demo_out);
  // On a failure below, the moving robot's side of it (the work dir is kept: --keep).
  INFO("rx pose-provider:\n" << wsr::test::Slurp(work + "/work/rx-pose-provider.log"));
  INFO("rx pairing-service:\n" << wsr::test::Slurp(work + "/work/rx-pairing-service.log"));
  const auto runs = wsr::dataset::FindRuns(root);
  wsr::dataset::EvalOptions options;  // the demo's settings: T265, the default bearing config
  const auto offline = wsr::dataset::EvaluateRun(runs.front(), wsr::dataset::ReadDatasetConfig(root), options);
  REQUIRE(demo_json["bearings"].size() == offline.samples.size());
  for (const auto& s : offline.samples) {
    const nlohmann::json* b = nullptr;
    for (const auto& x : demo_json["bearings"]) {
      if (x["neighbour"] == s.neighbour) b = &x;
    }
    REQUIRE(b != nullptr);
    INFO(b->dump());
    REQUIRE((*b)["status"] == "OK");
    CHECK(std::abs((*b)["azimuth_deg"].get<double>() - s.estimated_azimuth_deg) < 1e-9);
    CHECK((*b)["packets_used"].get<std::size_t>() == s.packets_used);
  }
  // Three real rays and nothing else: the forged bearings (which once moved it to (2, 2) m) never arrived.
  const auto& loc = demo_json["localizations"][0];
  INFO(loc.dump());
  CHECK(loc["ok"].get<bool>());
  CHECK(loc["rays_used"].get<int>() == static_cast<int>(offline.samples.size()));
  fs::remove_all(work);
}
