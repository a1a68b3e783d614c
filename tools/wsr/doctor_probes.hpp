#pragma once
// `wsr doctor`'s probes: thin adaptors that read this machine (sockets, sysfs, nl80211, capget, the
// clock) and return the facts doctor_checks.hpp judges. They only read: no file is written, no
// interface or module is changed. The netlink join and the capability test are csi-capture's own
// code (wsr_capture_os), so the doctor sees what the service will see.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "doctor_checks.hpp"
#include "wsr/config/robot_config.hpp"

namespace wsr::cli::doctor {

struct ConnectorProbe {
  std::optional<std::string> join_error;  // set when the group could not be joined
  RecordFacts records;
};
// Joins 'group' as csi-capture does, then counts what arrives for 'window_s' (0 = join only).
ConnectorProbe ProbeConnector(uint32_t group, double window_s);

// Presence and IFF_UP (SIOCGIFFLAGS in this network namespace), then nl80211's
// NL80211_CMD_GET_INTERFACE (type and frequency) over a generic-netlink socket: an interface nl80211
// does not know (a veth, or no cfg80211) is not wireless and its channel stays unknown.
InterfaceFacts ProbeInterface(const std::string& name);

// Capability names ("CAP_NET_ADMIN") of 'caps' that are not in this process's effective set.
std::vector<std::string> MissingEffectiveCapabilities(const std::vector<int>& caps);
std::string CapabilityNameOf(int cap);

// The csi-capture unit: 'given' when not empty (an explicit --unit), else the first installed one of
// /etc/systemd/system, /usr/local/lib/systemd/system, /usr/lib/systemd/system, /lib/systemd/system.
// Returns the path ("" when none) and fills 'text'.
std::string FindCsiCaptureUnit(const std::string& given, std::string* text);

// The state file's directory and (when it exists) the file, read only.
StateFileFacts ProbeStateFile(const std::string& path);

// Two samples of CLOCK_REALTIME and CLOCK_MONOTONIC 'gap_ms' apart.
ClockFacts ProbeClock(int gap_ms);

// What a DDS participant saw while listening.
struct TeamFacts {
  std::vector<std::string> heard;  // robots heard on rt/wsr/status
  std::string pose_topic;          // rt/wsr/<robot>/pose
  uint64_t poses = 0;
  double wait_s = 0.0;
};
// The DDS probes, given by the DDS build (doctor_dds.cpp); empty functions in a build without DDS.
struct DdsProbes {
  // The services' own call (wsr::dds::LoadProfilesFile): nullopt when the file loads, else why not.
  std::function<std::optional<std::string>(const std::string& file, const std::string& participant_profile)>
      load_profile;
  // A participant of 'dds' ('domain' overrides its domain when not empty) listens 'wait_s' seconds.
  std::function<TeamFacts(const config::DdsConfig& dds, const std::string& domain, const std::string& robot,
                          double wait_s)>
      listen;
  // The services' own enclave check (wsr::dds::CheckEnclave): "" when good, else what is wrong.
  std::function<std::string(const std::string& enclave)> check_enclave;
};

}  // namespace wsr::cli::doctor
