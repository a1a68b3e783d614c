#include "doctor_checks.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace wsr::cli::doctor {
namespace {

CheckResult Make(Verdict v, const std::string& name, std::string found, std::string fix = "") {
  return CheckResult{v, name, std::move(found), std::move(fix)};
}

std::string Fixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, value);
  return buf;
}

std::string Join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

}  // namespace

const char* ToString(Verdict v) {
  switch (v) {
    case Verdict::kOk:
      return "ok";
    case Verdict::kFail:
      return "FAIL";
    case Verdict::kSkip:
      return "skip";
  }
  return "?";
}

std::string FormatLine(const CheckResult& r) {
  char head[64];
  std::snprintf(head, sizeof(head), "%-4s %-17s ", ToString(r.verdict), r.name.c_str());
  std::string line = head + r.found;
  if (r.verdict == Verdict::kFail && !r.fix.empty()) line += " -- " + r.fix;
  return line;
}

int ExitCodeOf(const std::vector<CheckResult>& results) {
  const bool failed =
      std::any_of(results.begin(), results.end(), [](const CheckResult& r) { return r.verdict == Verdict::kFail; });
  return failed ? 1 : 0;
}

CheckResult ConnectorVerdict(uint32_t group, const std::optional<std::string>& join_error) {
  const std::string g = std::to_string(group);
  if (!join_error) return Make(Verdict::kOk, "connector", "joined netlink connector group " + g);
  std::string fix;
  if (join_error->find("CAP_NET_ADMIN") != std::string::npos) {
    fix = "run as root or with CAP_NET_ADMIN (the csi-capture unit grants it)";
  } else if (join_error->find("does not exist") != std::string::npos) {
    fix =
        "csi_capture.netlink.group must be CN_NETLINK_USERS + 0xf of the kernel the CSI driver was built for "
        "(26 on 4.15)";
  } else {
    fix = "the kernel needs the netlink connector (CONFIG_CONNECTOR) and the CSI tool's driver loaded";
  }
  return Make(Verdict::kFail, "connector", "cannot join netlink connector group " + g + ": " + *join_error, fix);
}

CheckResult RecordsVerdict(const RecordFacts& f, bool stock_kernel) {
  if (!f.joined) return Skipped("csi-records", "not counted: the connector group could not be joined");
  const double rate = f.window_s > 0 ? static_cast<double>(f.csi_records) / f.window_s : 0.0;
  std::string found = std::to_string(f.csi_records) + " CSI records (0xBB) in " + Fixed(f.window_s, 1) + " s (" +
                      Fixed(rate, 1) + "/s)";
  if (f.mpdu_messages > 0) found += ", " + std::to_string(f.mpdu_messages) + " MPDUs (0xC1)";
  if (f.other_messages > 0) found += ", " + std::to_string(f.other_messages) + " other messages";
  if (f.invalid > 0) found += ", " + std::to_string(f.invalid) + " invalid";
  if (f.csi_records == 0) {
    return Make(Verdict::kFail, "csi-records", found,
                "load the CSI tool's driver with connector_log=" + std::string(stock_kernel ? "0x5" : "0x1 (or more)") +
                    ", make sure a neighbour (or this robot's requester) is transmitting on the channel, and that no "
                    "other driver owns the card");
  }
  if (stock_kernel && f.mpdu_messages == 0) {
    return Make(Verdict::kFail, "csi-records", found + ", but no 0xC1 MPDUs",
                "kernel: stock needs connector_log=0x5 (CSI + received MPDUs) to label records");
  }
  return Make(Verdict::kOk, "csi-records", found);
}

CheckResult InterfaceVerdict(const InterfaceFacts& f) {
  if (!f.present) {
    return Make(Verdict::kFail, "monitor-interface", f.name + " not found",
                "create it: iw phy <phy> interface add " + f.name + " type monitor (docs/robot-setup.md, step 4)");
  }
  if (!f.up) {
    return Make(Verdict::kFail, "monitor-interface", f.name + " present but down", "ip link set " + f.name + " up");
  }
  std::string found = f.name + " present and up";
  if (!f.wireless) return Make(Verdict::kOk, "monitor-interface", found + " (not a wireless interface)");
  if (f.iftype && *f.iftype != 6) {
    return Make(Verdict::kFail, "monitor-interface",
                found + ", but nl80211 type " + std::to_string(*f.iftype) + " is not monitor (6)",
                "iw dev " + f.name + " del; iw phy <phy> interface add " + f.name + " type monitor");
  }
  return Make(Verdict::kOk, "monitor-interface", found + (f.iftype ? ", monitor mode" : ""));
}

uint32_t ChannelFrequencyMhz(uint32_t channel) {
  if (channel >= 1 && channel <= 13) return 2407 + 5 * channel;
  if (channel == 14) return 2484;
  if (channel >= 32 && channel <= 177) return 5000 + 5 * channel;
  return 0;
}

CheckResult ChannelVerdict(const InterfaceFacts& f, uint32_t channel) {
  const std::string want =
      "channel " + std::to_string(channel) + " (" + std::to_string(ChannelFrequencyMhz(channel)) + " MHz)";
  if (!f.present) return Skipped("channel", "channel unknown: " + f.name + " not found");
  if (!f.wireless) {
    return Skipped("channel", "channel unknown: " + f.name + " is not a wireless interface (" +
                                  (f.channel_error.empty() ? "nl80211 does not know it" : f.channel_error) +
                                  "); wanted " + want);
  }
  if (!f.frequency_mhz) {
    return Skipped("channel", "channel unknown: nl80211 gave no frequency for " + f.name +
                                  (f.channel_error.empty() ? "" : " (" + f.channel_error + ")") + "; wanted " + want);
  }
  const std::string found = f.name + " on " + std::to_string(*f.frequency_mhz) + " MHz";
  if (*f.frequency_mhz != ChannelFrequencyMhz(channel)) {
    return Make(Verdict::kFail, "channel", found + ", config wants " + want,
                "iw dev " + f.name + " set channel " + std::to_string(channel) + " HT20");
  }
  return Make(Verdict::kOk, "channel", found + " = " + want);
}

std::vector<std::string> ParseAmbientCapabilities(const std::string& unit_text) {
  std::vector<std::string> caps;
  std::istringstream in(unit_text);
  std::string line;
  const std::string key = "AmbientCapabilities=";
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line.compare(first, key.size(), key) != 0) continue;
    std::istringstream values(line.substr(first + key.size()));
    std::string v;
    bool any = false;
    while (values >> v) {
      any = true;
      if (v.rfind('~', 0) == 0) {
        caps.clear();  // an inverted list: treat as "not granted" (csi-capture's unit never uses it)
        break;
      }
      caps.push_back(v);
    }
    if (!any) caps.clear();  // an empty assignment resets the list
  }
  return caps;
}

CheckResult CapabilityVerdict(const CapabilityFacts& f) {
  const std::string needed = Join(f.needed, ", ");
  if (f.missing_effective.empty()) return Make(Verdict::kOk, "capabilities", needed + " in the effective set");
  std::vector<std::string> not_granted;
  for (const auto& cap : f.missing_effective) {
    if (std::find(f.unit_ambient.begin(), f.unit_ambient.end(), cap) == f.unit_ambient.end()) {
      not_granted.push_back(cap);
    }
  }
  const std::string missing = Join(f.missing_effective, ", ");
  if (not_granted.empty()) {
    return Make(
        Verdict::kOk, "capabilities",
        missing + " not in this process's effective set, but granted by " + f.unit_path + " (AmbientCapabilities)");
  }
  const std::string where = f.unit_path.empty() ? "no csi-capture unit file found"
                                                : f.unit_path + " does not grant " + Join(not_granted, ", ");
  return Make(Verdict::kFail, "capabilities", "missing " + missing + " (effective set); " + where,
              "install the shipped wsr-csi-capture unit (AmbientCapabilities=CAP_NET_ADMIN CAP_NET_RAW) or run "
              "csi-capture with them");
}

CheckResult StateFileVerdict(const StateFileFacts& f) {
  if (f.file_error) {
    return Make(Verdict::kFail, "state-file", *f.file_error,
                "move the file away only if you know no ids from it are in use (reused ids break pairing)");
  }
  if (!f.directory_exists) {
    if (!f.creatable_from.empty() && f.directory_writable) {
      return Make(Verdict::kOk, "state-file",
                  f.path + ": its directory is missing and will be created under " + f.creatable_from);
    }
    return Make(Verdict::kFail, "state-file",
                f.path + ": its directory is missing and cannot be created" +
                    (f.creatable_from.empty() ? std::string() : " (" + f.creatable_from + " is not writable)"),
                "point csi_capture.requester.packet_id_state_file into /var/lib/wsr (the unit's StateDirectory)");
  }
  if (!f.directory_writable) {
    return Make(Verdict::kFail, "state-file", f.path + ": its directory is not writable",
                "make it writable for the service's user (under systemd /var/lib/wsr is)");
  }
  if (f.file_exists && f.next_id) {
    return Make(Verdict::kOk, "state-file",
                f.path + ": directory writable, next packet id " + std::to_string(*f.next_id));
  }
  return Make(Verdict::kOk, "state-file", f.path + ": directory writable (no state yet: ids start afresh)");
}

CheckResult ClockVerdict(const ClockFacts& f) {
  if (f.real0_ns < kClockFloorNs || f.real1_ns < kClockFloorNs) {
    return Make(Verdict::kFail, "clock",
                "CLOCK_REALTIME is before 2020 (" + std::to_string(f.real1_ns / 1000000000) + " s)",
                "set the clock (timedatectl set-ntp true, or date -s); record times and the logs' host times use it");
  }
  const int64_t skew = (f.real1_ns - f.real0_ns) - (f.mono1_ns - f.mono0_ns);
  const std::string gap = Fixed(static_cast<double>(f.mono1_ns - f.mono0_ns) * 1e-6, 0);
  if (skew > kClockJumpToleranceNs || skew < -kClockJumpToleranceNs) {
    return Make(Verdict::kFail, "clock",
                "CLOCK_REALTIME jumped " + Fixed(static_cast<double>(skew) * 1e-6, 1) +
                    " ms against CLOCK_MONOTONIC in " + gap + " ms",
                "let the time sync settle (timedatectl timesync-status) before capturing");
  }
  return Make(Verdict::kOk, "clock",
              "CLOCK_REALTIME after 2020 and steady (" + std::to_string((skew < 0 ? -skew : skew) / 1000) +
                  " us off over " + gap + " ms)");
}

CheckResult SecurityVerdict(const std::string& enclave, const std::string& profiles_file, const std::string& problem) {
  if (enclave.empty()) {
    return Skipped("dds-security", profiles_file.empty()
                                       ? "dds.security_enclave is empty: an open participant (loopback only here)"
                                       : "dds.security_enclave is empty: an open participant, so any host on the "
                                         "network can read and write this robot's topics (docs/security.md)");
  }
  if (!problem.empty()) {
    return Make(Verdict::kFail, "dds-security", problem,
                "re-issue the enclave (wsr security add --keystore K --robot NAME) and copy it whole");
  }
  return Make(Verdict::kOk, "dds-security", enclave + " checks (certificate, key, governance, permissions)");
}

CheckResult ProfileVerdict(const std::string& file, const std::string& participant_profile,
                           const std::optional<std::string>& error) {
  if (file.empty()) {
    return Skipped("dds-profile",
                   "dds.profiles_file is empty: the built-in loopback-only participant (this host only)");
  }
  if (error && error->find("cannot read") != std::string::npos) {
    return Make(Verdict::kFail, "dds-profile", *error,
                "install it (cmake --install puts robot.xml in share/wsr/dds) or correct dds.profiles_file");
  }
  if (error) {
    return Make(Verdict::kFail, "dds-profile", *error,
                "fix the XML (the lines above name Fast DDS's reasons) or point dds.profiles_file at the shipped "
                "robot.xml");
  }
  return Make(Verdict::kOk, "dds-profile", file + " loads, participant profile " + participant_profile);
}

CheckResult DiscoveryVerdict(const std::vector<std::string>& expected, const std::vector<std::string>& heard,
                             double wait_s) {
  std::vector<std::string> missing;
  for (const auto& r : expected) {
    if (std::find(heard.begin(), heard.end(), r) == heard.end()) missing.push_back(r);
  }
  const std::string found = "heard " + (heard.empty() ? std::string("nobody") : Join(heard, ", ")) +
                            " on rt/wsr/status in " + Fixed(wait_s, 1) + " s";
  if (!missing.empty()) {
    return Make(Verdict::kFail, "team-discovery", found + "; missing " + Join(missing, ", "),
                "start wsr.target on those robots; same dds.domain_id and a profile that reaches them");
  }
  return Make(Verdict::kOk, "team-discovery", found);
}

CheckResult PoseVerdict(const std::string& topic, uint64_t poses, double wait_s) {
  const std::string found = std::to_string(poses) + " poses on " + topic + " in " + Fixed(wait_s, 1) + " s";
  if (poses == 0) {
    return Make(Verdict::kFail, "pose-source", found,
                "start wsr-pose-provider and check its source (pose_provider.source and its topic or file)");
  }
  return Make(Verdict::kOk, "pose-source", found);
}

CheckResult Skipped(const std::string& name, const std::string& why) { return Make(Verdict::kSkip, name, why); }

}  // namespace wsr::cli::doctor
