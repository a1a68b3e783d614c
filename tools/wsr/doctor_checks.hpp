#pragma once
// `wsr doctor`: each check's verdict from the facts the probes observed (doctor_probes.hpp). Pure: no
// system calls, so every verdict and its wording is unit-tested. One line per check:
//   ok   <name>  <what was found>
//   FAIL <name>  <what was found> -- <what to do>
//   skip <name>  <why it was not checked>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace wsr::cli::doctor {

enum class Verdict { kOk, kFail, kSkip };
const char* ToString(Verdict v);  // "ok", "FAIL", "skip"

struct CheckResult {
  Verdict verdict = Verdict::kSkip;
  std::string name;   // e.g. "connector"
  std::string found;  // what was found
  std::string fix;    // on FAIL: what to do
};

// "ok   connector       joined netlink connector group 26", "FAIL ... -- fix".
std::string FormatLine(const CheckResult& r);
// 0 when no check failed, 1 otherwise (skips never fail).
int ExitCodeOf(const std::vector<CheckResult>& results);

// connector: joining the CSI tool's netlink connector group. 'join_error' is the source's error, if any.
CheckResult ConnectorVerdict(uint32_t group, const std::optional<std::string>& join_error);

// records: 0xBB messages counted on the joined group during 'window_s'. 'other_messages' are the
// other codes (0xC1 ...); 'invalid' the datagrams the source rejected; 'stock_kernel' the config's
// kernel mode (stock kernels need 0xC1 too).
struct RecordFacts {
  bool joined = false;  // false: the connector check failed, nothing could be counted
  uint64_t csi_records = 0;
  uint64_t mpdu_messages = 0;  // 0xC1
  uint64_t other_messages = 0;
  uint64_t invalid = 0;
  double window_s = 0.0;
};
CheckResult RecordsVerdict(const RecordFacts& f, bool stock_kernel);

// The monitor interface as the kernel (SIOCGIFFLAGS) and nl80211 show it.
struct InterfaceFacts {
  std::string name;
  bool present = false;
  bool up = false;                        // IFF_UP
  bool wireless = false;                  // nl80211 knows it
  std::optional<uint32_t> iftype;         // nl80211 interface type, when known (6 = monitor)
  std::optional<uint32_t> frequency_mhz;  // nl80211 NL80211_ATTR_WIPHY_FREQ, when known
  std::string channel_error;              // why nl80211 gave nothing (not wireless, no cfg80211, ...)
};
// monitor-interface: present and up (and, when nl80211 says so, in monitor mode).
CheckResult InterfaceVerdict(const InterfaceFacts& f);
// channel: on the configured channel when it can be known; skip with "channel unknown" otherwise.
CheckResult ChannelVerdict(const InterfaceFacts& f, uint32_t channel);
// 5 GHz channels 32..177 → 5000 + 5·c MHz; 2.4 GHz 1..13 → 2407 + 5·c, 14 → 2484; 0 for others.
uint32_t ChannelFrequencyMhz(uint32_t channel);

// capabilities: 'needed' (names, "CAP_NET_ADMIN") against this process's effective set, else the
// csi-capture unit's AmbientCapabilities ('unit_path' empty when no unit file was found).
struct CapabilityFacts {
  std::vector<std::string> needed;
  std::vector<std::string> missing_effective;  // needed but not in this process's effective set
  std::string unit_path;
  std::vector<std::string> unit_ambient;  // AmbientCapabilities= of that unit
};
CheckResult CapabilityVerdict(const CapabilityFacts& f);
// The capability names of every AmbientCapabilities= line of a unit file's text ("~" resets, as systemd).
std::vector<std::string> ParseAmbientCapabilities(const std::string& unit_text);

// state-file: the requester's packet-id state file.
struct StateFileFacts {
  std::string path;
  bool directory_exists = false;
  bool directory_writable = false;  // the directory (or, when missing, 'creatable_from')
  std::string creatable_from;       // the nearest existing ancestor when the directory is missing
  bool file_exists = false;
  std::optional<std::string> file_error;  // the existing file is unreadable or malformed
  std::optional<uint32_t> next_id;        // what it holds, when it exists and is valid
};
CheckResult StateFileVerdict(const StateFileFacts& f);

// clock: CLOCK_REALTIME after 2020-01-01 and advancing with CLOCK_MONOTONIC between two samples.
struct ClockFacts {
  int64_t real0_ns = 0, mono0_ns = 0, real1_ns = 0, mono1_ns = 0;
};
inline constexpr int64_t kClockFloorNs = 1577836800LL * 1000000000LL;  // 2020-01-01T00:00:00Z
inline constexpr int64_t kClockJumpToleranceNs = 50'000'000;           // 50 ms between the two clocks
CheckResult ClockVerdict(const ClockFacts& f);

// dds-profile: 'file' loaded with the services' own call; 'error' its message. Empty file: the built-in
// loopback-only participant.
CheckResult ProfileVerdict(const std::string& file, const std::string& participant_profile,
                           const std::optional<std::string>& error);

// dds-security: 'enclave' (dds.security_enclave) checked as the services check it at start; 'problem' is
// that check's answer ("" = good). No enclave: skipped, saying what that leaves open.
CheckResult SecurityVerdict(const std::string& enclave, const std::string& profiles_file, const std::string& problem);

// team-discovery: the team's robots heard on rt/wsr/status within 'wait_s'.
CheckResult DiscoveryVerdict(const std::vector<std::string>& expected, const std::vector<std::string>& heard,
                             double wait_s);
// pose-source: poses received on rt/wsr/<robot>/pose within 'wait_s'.
CheckResult PoseVerdict(const std::string& topic, uint64_t poses, double wait_s);

// A check that this config does not need, or that this build cannot do.
CheckResult Skipped(const std::string& name, const std::string& why);

}  // namespace wsr::cli::doctor
