#include "dds_options.hpp"

#include <cstdlib>
#include <memory>

#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>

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
  cmd->add_option("--security-enclave", flags.security_enclave,
                  "DDS Security enclave directory, from `wsr security add` (default $WSR_DDS_SECURITY_ENCLAVE, "
                  "else an open participant)");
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

std::string ChosenSecurityEnclave(const DdsFlags& flags) {
  if (!flags.security_enclave.empty()) return flags.security_enclave;
  const char* env = Env("WSR_DDS_SECURITY_ENCLAVE");
  return env ? env : "";
}

void RouteFastDdsLogToStderr() {
  namespace fdds = eprosima::fastdds::dds;
  auto consumer = std::make_unique<fdds::StdoutErrConsumer>();
  consumer->stderr_threshold(fdds::Log::Kind::Info);  // every kind, not only warnings and errors
  fdds::Log::ClearConsumers();
  fdds::Log::RegisterConsumer(std::move(consumer));
}

dds::ParticipantOptions ParticipantOptionsOf(const DdsFlags& flags, const std::string& name) {
  dds::ParticipantOptions o;
  o.domain_id = ChosenDomain(flags).value_or(0);
  o.profiles_file = ChosenProfiles(flags);
  o.security_enclave = ChosenSecurityEnclave(flags);
  o.name = name;
  return o;
}

}  // namespace wsr::cli
