#include "dds_options.hpp"

#include <cstdlib>

#include "wsr/core/error.hpp"

namespace wsr::cli {
namespace {

int ParseDomainOrThrow(const std::string& text, const std::string& what) {
  const auto d = dds::ParseDomainId(text);
  if (!d) throw InputError(what + ": '" + text + "' is not a domain id 0.." + std::to_string(dds::kMaxDomainId));
  return *d;
}

// A variable's value; nullptr when unset or empty.
const char* Env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

}  // namespace

void AddDdsFlags(CLI::App* cmd, DdsFlags& flags) {
  cmd->add_option("--domain", flags.domain,
                  "DDS domain id 0.." + std::to_string(dds::kMaxDomainId) + " (default $WSR_DDS_DOMAIN or 0)");
  cmd->add_option("--profiles", flags.profiles_file,
                  "Fast DDS XML profiles (default $WSR_DDS_PROFILES_FILE, else a built-in loopback-only participant)");
}

std::optional<int> DomainFlag(const DdsFlags& flags) {
  if (flags.domain.empty()) return std::nullopt;
  return ParseDomainOrThrow(flags.domain, "--domain");
}

std::optional<int> ChosenDomain(const DdsFlags& flags) {
  if (const auto d = DomainFlag(flags)) return d;
  if (const char* env = Env("WSR_DDS_DOMAIN")) return ParseDomainOrThrow(env, "$WSR_DDS_DOMAIN");
  return std::nullopt;
}

std::string ChosenProfiles(const DdsFlags& flags) {
  if (!flags.profiles_file.empty()) return flags.profiles_file;
  const char* env = Env("WSR_DDS_PROFILES_FILE");
  return env ? env : "";
}

dds::ParticipantOptions ParticipantOptionsOf(const DdsFlags& flags, const std::string& name) {
  dds::ParticipantOptions o;
  o.domain_id = ChosenDomain(flags).value_or(0);
  o.profiles_file = ChosenProfiles(flags);
  o.name = name;
  return o;
}

}  // namespace wsr::cli
