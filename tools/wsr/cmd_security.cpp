// wsr security — the team's DDS Security keystore (security_keystore.hpp, docs/security.md).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "security_keystore.hpp"
#include "wsr/core/error.hpp"
#include "wsr/dds/security.hpp"

namespace wsr::cli {
namespace {

struct SecurityArgs {
  std::string keystore;
  std::string team = "wsr";
  std::string domains = "0-101";
  int ca_days = 3650;
  std::vector<std::string> robots;
  std::vector<std::string> operators;
  int days = 365;
  std::string enclave;
};

security::DomainRange ParseDomains(const std::string& text) {
  security::DomainRange d;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d-%d%c", &d.min, &d.max, &tail) != 2 || d.min < 0 || d.max < d.min) {
    throw InputError("--domains '" + text + "': expected MIN-MAX with 0 <= MIN <= MAX, e.g. 0-101");
  }
  return d;
}

void RunAdd(const SecurityArgs& a) {
  if (a.robots.empty() && a.operators.empty()) throw InputError("give at least one --robot or --operator");
  for (const auto& [names, role] :
       {std::pair{&a.robots, security::Role::kRobot}, std::pair{&a.operators, security::Role::kOperator}}) {
    for (const std::string& name : *names) {
      const std::string dir = security::AddMember(a.keystore, name, {role, a.days});
      std::printf("%s %s: %s\n", role == security::Role::kRobot ? "robot" : "operator", name.c_str(), dir.c_str());
    }
  }
}

}  // namespace

void RegisterSecurityCommand(CLI::App& app) {
  auto args = std::make_shared<SecurityArgs>();
  auto* cmd = app.add_subcommand("security", "DDS Security keystore: team CAs, member identities, permissions");
  cmd->require_subcommand(1);

  auto* init = cmd->add_subcommand("init", "Create the team's identity and permissions CAs and the signed governance");
  init->add_option("--keystore", args->keystore, "Keystore directory (created)")->required();
  init->add_option("--team", args->team, "Team name, the O= of every certificate (default wsr)");
  init->add_option("--domains", args->domains, "DDS domain ids the team may use, MIN-MAX (default 0-101)");
  init->add_option("--days", args->ca_days, "CA validity in days (default 3650)")->check(CLI::Range(1, 36500));
  init->callback(Guarded("security init", [args] {
    security::InitKeystore(args->keystore, {args->team, ParseDomains(args->domains), args->ca_days});
    std::printf("keystore: %s\n", args->keystore.c_str());
  }));

  auto* add = cmd->add_subcommand(
      "add", "Issue (or re-issue with a new key) the enclave of robots and operators; re-running it rotates keys");
  add->add_option("--keystore", args->keystore, "Keystore directory (from `wsr security init`)")->required();
  add->add_option("--robot", args->robots, "A robot: publishes only its own topics (repeatable)");
  add->add_option("--operator", args->operators,
                  "An operator tool or ROS 2 node: requests bearings, reads everything (repeatable)");
  add->add_option("--days", args->days, "Certificate and permissions validity in days (default 365)")
      ->check(CLI::Range(1, 3650));
  add->callback(Guarded("security add", [args] { RunAdd(*args); }));

  auto* check = cmd->add_subcommand("check", "Check an enclave as Fast DDS will (files, chain, validity, signatures)");
  check->add_option("--enclave", args->enclave, "Enclave directory (KEYSTORE/enclaves/NAME)")->required();
  check->callback(Guarded("security check", [args] {
    const std::string problem = dds::CheckEnclave(args->enclave);
    if (!problem.empty()) throw InputError(problem);
    std::printf("ok: %s\n", args->enclave.c_str());
  }));
}

}  // namespace wsr::cli
