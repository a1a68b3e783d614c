#pragma once
// The DDS flags every DDS subcommand takes, and the participant they describe. Loopback-only unless
// --profiles (or $WSR_DDS_PROFILES_FILE) names another Fast DDS XML profile.

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "wsr/dds/participant.hpp"

namespace wsr::cli {

struct DdsFlags {
  std::string domain;            // --domain as given; "" = not given
  std::string profiles_file;     // --profiles; "" = $WSR_DDS_PROFILES_FILE, else the built-in participant
  std::string security_enclave;  // --security-enclave; "" = $WSR_DDS_SECURITY_ENCLAVE, else open
};

// Adds --domain, --profiles and --security-enclave.
void AddDdsFlags(CLI::App* cmd, DdsFlags& flags);

// --domain, else $WSR_DDS_DOMAIN (empty counts as unset, as for the services); nullopt when neither
// is set. Both go through dds::ParseDomainId: anything but 0..kMaxDomainId throws InputError naming
// the flag or the variable.
std::optional<int> ChosenDomain(const DdsFlags& flags);
// --domain alone (`wsr demo` keeps its team on a domain of its own unless told otherwise).
std::optional<int> DomainFlag(const DdsFlags& flags);
// --profiles, else $WSR_DDS_PROFILES_FILE (empty counts as unset), else "".
std::string ChosenProfiles(const DdsFlags& flags);

// --security-enclave, else $WSR_DDS_SECURITY_ENCLAVE (empty counts as unset), else "".
std::string ChosenSecurityEnclave(const DdsFlags& flags);

// Fast DDS's own log lines go to stderr: stdout carries the commands' output (JSON lines, `--json`), which
// Fast DDS's default consumer (stdout) would interleave with its warnings.
void RouteFastDdsLogToStderr();

// The participant: ChosenDomain (else 0), ChosenProfiles and ChosenSecurityEnclave, named 'name'.
dds::ParticipantOptions ParticipantOptionsOf(const DdsFlags& flags, const std::string& name);

}  // namespace wsr::cli
