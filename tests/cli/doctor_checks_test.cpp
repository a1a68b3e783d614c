// wsr doctor's verdicts from observed facts (tools/wsr/doctor_checks.hpp): each check's ok / FAIL / skip
// and the words an operator reads, without touching the machine.
#include <catch2/catch.hpp>

#include "doctor_checks.hpp"

using namespace wsr::cli::doctor;

namespace {

bool Has(const CheckResult& r, const std::string& text) { return FormatLine(r).find(text) != std::string::npos; }

}  // namespace

TEST_CASE("doctor: a line is verdict, name, what was found, and on failure what to do") {
  const CheckResult ok{Verdict::kOk, "clock", "fine", "never shown"};
  CHECK(FormatLine(ok).rfind("ok   clock", 0) == 0);
  CHECK(FormatLine(ok).find("never shown") == std::string::npos);
  const CheckResult fail{Verdict::kFail, "clock", "bad", "fix it"};
  CHECK(FormatLine(fail).rfind("FAIL clock", 0) == 0);
  CHECK(FormatLine(fail).find("bad -- fix it") != std::string::npos);
  CHECK(ExitCodeOf({ok, Skipped("x", "y")}) == 0);
  CHECK(ExitCodeOf({ok, fail}) == 1);
}

TEST_CASE("doctor: connector join errors name their cause and fix") {
  CHECK(ConnectorVerdict(26, std::nullopt).verdict == Verdict::kOk);
  const auto perm = ConnectorVerdict(26, std::string("netlink: missing CAP_NET_ADMIN to join"));
  CHECK(perm.verdict == Verdict::kFail);
  CHECK(Has(perm, "run as root or with CAP_NET_ADMIN"));
  const auto group = ConnectorVerdict(30, std::string("netlink: group 30 does not exist on this kernel's connector"));
  CHECK(Has(group, "CN_NETLINK_USERS + 0xf"));
}

TEST_CASE("doctor: CSI records are counted with their rate, none is a failure") {
  RecordFacts f;
  f.joined = true;
  f.csi_records = 300;
  f.window_s = 2.0;
  const auto ok = RecordsVerdict(f, false);
  CHECK(ok.verdict == Verdict::kOk);
  CHECK(Has(ok, "300 CSI records (0xBB) in 2.0 s (150.0/s)"));
  CHECK(RecordsVerdict(f, true).verdict == Verdict::kFail);  // stock kernel needs 0xC1 too
  f.mpdu_messages = 310;
  CHECK(RecordsVerdict(f, true).verdict == Verdict::kOk);
  f.csi_records = 0;
  CHECK(RecordsVerdict(f, false).verdict == Verdict::kFail);
  CHECK(Has(RecordsVerdict(f, false), "connector_log"));
  RecordFacts not_joined;
  CHECK(RecordsVerdict(not_joined, false).verdict == Verdict::kSkip);
}

TEST_CASE("doctor: the monitor interface and its channel, as far as they can be known") {
  InterfaceFacts f;
  f.name = "mon0";
  CHECK(InterfaceVerdict(f).verdict == Verdict::kFail);
  CHECK(ChannelVerdict(f, 108).verdict == Verdict::kSkip);
  f.present = true;
  CHECK(Has(InterfaceVerdict(f), "present but down"));
  f.up = true;
  CHECK(InterfaceVerdict(f).verdict == Verdict::kOk);
  const auto veth = ChannelVerdict(f, 108);  // a veth: no phy80211
  CHECK(veth.verdict == Verdict::kSkip);
  CHECK(Has(veth, "channel unknown"));
  f.wireless = true;
  CHECK(ChannelVerdict(f, 108).verdict == Verdict::kSkip);  // nl80211 said nothing
  f.iftype = 2;                                             // managed, not monitor
  CHECK(InterfaceVerdict(f).verdict == Verdict::kFail);
  f.iftype = 6;
  CHECK(InterfaceVerdict(f).verdict == Verdict::kOk);
  f.frequency_mhz = 5540;  // channel 108: 5000 + 5 * 108
  CHECK(ChannelVerdict(f, 108).verdict == Verdict::kOk);
  f.frequency_mhz = 5520;
  const auto wrong = ChannelVerdict(f, 108);
  CHECK(wrong.verdict == Verdict::kFail);
  CHECK(Has(wrong, "set channel 108"));
  CHECK(ChannelFrequencyMhz(1) == 2412);
  CHECK(ChannelFrequencyMhz(14) == 2484);
  CHECK(ChannelFrequencyMhz(36) == 5180);
  CHECK(ChannelFrequencyMhz(0) == 0);
}

TEST_CASE("doctor: capabilities from the effective set or the unit's AmbientCapabilities") {
  CHECK(ParseAmbientCapabilities("[Service]\nAmbientCapabilities=CAP_NET_ADMIN CAP_NET_RAW\n") ==
        std::vector<std::string>{"CAP_NET_ADMIN", "CAP_NET_RAW"});
  CHECK(ParseAmbientCapabilities("AmbientCapabilities=CAP_NET_RAW\nAmbientCapabilities=\n").empty());
  CHECK(ParseAmbientCapabilities("# AmbientCapabilities=CAP_NET_RAW\n").empty());
  CapabilityFacts f;
  f.needed = {"CAP_NET_ADMIN", "CAP_NET_RAW"};
  CHECK(CapabilityVerdict(f).verdict == Verdict::kOk);
  f.missing_effective = {"CAP_NET_RAW"};
  CHECK(CapabilityVerdict(f).verdict == Verdict::kFail);
  CHECK(Has(CapabilityVerdict(f), "no csi-capture unit file found"));
  f.unit_path = "/lib/systemd/system/wsr-csi-capture.service";
  f.unit_ambient = {"CAP_NET_ADMIN", "CAP_NET_RAW"};
  CHECK(CapabilityVerdict(f).verdict == Verdict::kOk);
  CHECK(Has(CapabilityVerdict(f), "granted by"));
}

TEST_CASE("doctor: the packet-id state file's directory must be writable or creatable") {
  StateFileFacts f;
  f.path = "/var/lib/wsr/ids.state";
  f.directory_exists = true;
  f.directory_writable = true;
  CHECK(StateFileVerdict(f).verdict == Verdict::kOk);
  f.directory_writable = false;
  CHECK(StateFileVerdict(f).verdict == Verdict::kFail);
  f.directory_exists = false;
  f.creatable_from = "/var/lib";
  f.directory_writable = true;
  CHECK(Has(StateFileVerdict(f), "will be created"));
  f.directory_exists = true;
  f.file_error = "/var/lib/wsr/ids.state: malformed packet-id state";
  CHECK(StateFileVerdict(f).verdict == Verdict::kFail);
}

TEST_CASE("doctor: the clock is after 2020 and does not jump against the monotonic clock") {
  ClockFacts f{kClockFloorNs + 10, 1000, kClockFloorNs + 10 + 200'000'000, 1000 + 200'000'000};
  CHECK(ClockVerdict(f).verdict == Verdict::kOk);
  ClockFacts old{1000, 1000, 1000 + 200'000'000, 1000 + 200'000'000};
  CHECK(ClockVerdict(old).verdict == Verdict::kFail);
  ClockFacts jump = f;
  jump.real1_ns += 2'000'000'000;  // stepped 2 s forward in 0.2 s
  CHECK(ClockVerdict(jump).verdict == Verdict::kFail);
  CHECK(Has(ClockVerdict(jump), "jumped"));
}

TEST_CASE("doctor: DDS profile, team discovery and poses") {
  CHECK(ProfileVerdict("", "wsr_participant", std::nullopt).verdict == Verdict::kSkip);
  CHECK(ProfileVerdict("robot.xml", "wsr_participant", std::nullopt).verdict == Verdict::kOk);
  CHECK(ProfileVerdict("robot.xml", "wsr_participant", std::string("cannot load")).verdict == Verdict::kFail);
  CHECK(DiscoveryVerdict({"B", "C"}, {"A", "B", "C"}, 3).verdict == Verdict::kOk);
  const auto missing = DiscoveryVerdict({"B", "C"}, {"B"}, 3);
  CHECK(missing.verdict == Verdict::kFail);
  CHECK(Has(missing, "missing C"));
  CHECK(PoseVerdict("rt/wsr/A/pose", 0, 3).verdict == Verdict::kFail);
  CHECK(PoseVerdict("rt/wsr/A/pose", 90, 3).verdict == Verdict::kOk);
}
