// wsr doctor — checks this machine against a robot's config: one line per check, exit 0 only when
// every check the config needs passes. It reads and listens only; it never changes the system.
#include <linux/capability.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "aoa_engine_config.hpp"
#include "commands.hpp"
#include "csi_capture_config.hpp"
#include "doctor_checks.hpp"
#include "doctor_probes.hpp"
#include "exit_codes.hpp"
#include "localizer_config.hpp"
#include "pairing_config.hpp"
#include "pose_provider_config.hpp"
#include "wsr/config/node.hpp"
#include "wsr/config/robot_config.hpp"
#include "wsr/core/error.hpp"

namespace wsr::cli {
namespace {

using doctor::CheckResult;
using doctor::Skipped;

struct DoctorArgs {
  std::string config;
  std::string unit;
  std::string domain;    // as given (--domain or $WSR_DDS_DOMAIN); "" = the config's
  std::string profiles;  // as given (--profiles or $WSR_DDS_PROFILES_FILE); "" = the config's
  double records_s = 2.0;
  double team_wait_s = 0.0;
};

const char* Env(const char* name) {
  const char* v = std::getenv(name);
  return v && *v ? v : nullptr;
}

// --config, else $WSR_CONFIG_DIR/$WSR_ROBOT.yaml as the units build it (docs/deploy.md).
std::string ConfigPath(const DoctorArgs& a) {
  if (!a.config.empty()) return a.config;
  const char* robot = Env("WSR_ROBOT");
  if (!robot) throw InputError("no --config and no $WSR_ROBOT: say which robot config to check");
  const char* dir = Env("WSR_CONFIG_DIR");
  return std::string(dir ? dir : "/etc/wsr/robots") + "/" + robot + ".yaml";
}

const char* SourceName(csi_capture::CsiSourceKind k) {
  for (const auto& [name, kind] : csi_capture::CsiSourceChoices()) {
    if (kind == k) return name.c_str();
  }
  return "?";
}

void RunDoctor(const DoctorArgs& a, const doctor::DdsProbes& dds_probes) {
  const std::string path = ConfigPath(a);
  // The whole file, with every service's own loader, as the services read it: a bad config is exit 2.
  const config::Node root = config::Node::LoadFile(path);
  const config::RobotConfig robot = config::LoadRobotConfig(root);
  config::DdsConfig dds = config::LoadDdsConfig(root);
  std::optional<csi_capture::CsiCaptureConfig> capture;
  if (root.Has("csi_capture")) capture = csi_capture::LoadCsiCaptureConfig(root.Child("csi_capture"), robot);
  if (root.Has("pose_provider")) pose_provider::LoadPoseProviderConfig(root.Child("pose_provider"), robot);
  if (root.Has("pairing_service")) pairing_service::LoadPairingConfig(root.Child("pairing_service"));
  if (root.Has("aoa_engine")) aoa_engine::LoadAoaEngineConfig(root.Child("aoa_engine"));
  if (root.Has("localizer")) localizer::LoadLocalizerConfig(root.Child("localizer"), robot);
  root.Close();
  if (!a.profiles.empty()) dds.profiles_file = a.profiles;

  const bool netlink = capture && capture->source.kind == csi_capture::CsiSourceKind::kNetlink;
  const std::string not_netlink =
      capture ? std::string("csi_capture.source is ") + SourceName(capture->source.kind) + ": not needed"
              : std::string("no csi_capture section: not needed");
  const bool injects = netlink && (capture->radio.requester.enabled || capture->radio.responder.enabled);

  std::printf("wsr doctor: %s (robot %s, source %s%s)\n", path.c_str(), robot.name.c_str(),
              capture ? SourceName(capture->source.kind) : "none",
              netlink ? (capture->radio.stock_kernel ? ", stock kernel" : ", WSR kernel") : "");
  std::fflush(stdout);
  std::vector<CheckResult> results;
  const auto report = [&results](CheckResult r) {
    std::printf("%s\n", doctor::FormatLine(r).c_str());
    std::fflush(stdout);
    results.push_back(std::move(r));
  };

  report(CheckResult{doctor::Verdict::kOk, "config", path + " loads with every service's loader", ""});
  if (netlink) {
    const uint32_t group = capture->source.netlink.group;
    const doctor::ConnectorProbe c = doctor::ProbeConnector(group, a.records_s);
    report(doctor::ConnectorVerdict(group, c.join_error));
    report(doctor::RecordsVerdict(c.records, capture->radio.stock_kernel));
    const doctor::InterfaceFacts i = doctor::ProbeInterface(capture->radio.mon0_interface);
    report(doctor::InterfaceVerdict(i));
    report(doctor::ChannelVerdict(i, capture->radio.channel));
    std::vector<int> caps{CAP_NET_ADMIN};
    if (injects) caps.push_back(CAP_NET_RAW);
    doctor::CapabilityFacts cf;
    for (int cap : caps) cf.needed.push_back(doctor::CapabilityNameOf(cap));
    cf.missing_effective = doctor::MissingEffectiveCapabilities(caps);
    std::string unit_text;
    cf.unit_path = doctor::FindCsiCaptureUnit(a.unit, &unit_text);
    cf.unit_ambient = doctor::ParseAmbientCapabilities(unit_text);
    report(doctor::CapabilityVerdict(cf));
    if (capture->radio.requester.enabled) {
      report(doctor::StateFileVerdict(doctor::ProbeStateFile(capture->radio.requester.id_state_file)));
    } else {
      report(Skipped("state-file", "no requester: no packet ids to persist"));
    }
  } else {
    for (const char* name :
         {"connector", "csi-records", "monitor-interface", "channel", "capabilities", "state-file"}) {
      report(Skipped(name, not_netlink));
    }
  }
  report(doctor::ClockVerdict(doctor::ProbeClock(200)));

  if (!dds_probes.load_profile) {
    report(Skipped("dds-profile", "this wsr was built without DDS"));
    report(Skipped("dds-security", "this wsr was built without DDS"));
    report(Skipped("team-discovery", "this wsr was built without DDS"));
    report(Skipped("pose-source", "this wsr was built without DDS"));
  } else {
    if (dds.profiles_file.empty()) {
      report(doctor::ProfileVerdict("", dds.participant_profile, std::nullopt));
    } else {
      report(doctor::ProfileVerdict(dds.profiles_file, dds.participant_profile,
                                    dds_probes.load_profile(dds.profiles_file, dds.participant_profile)));
    }
    const bool profile_failed = results.back().verdict == doctor::Verdict::kFail;
    report(doctor::SecurityVerdict(dds.security_enclave, dds.profiles_file,
                                   dds.security_enclave.empty() ? "" : dds_probes.check_enclave(dds.security_enclave)));
    const bool security_failed = results.back().verdict == doctor::Verdict::kFail;
    if (a.team_wait_s <= 0) {
      report(Skipped("team-discovery", "not asked (--team-wait-s S listens S seconds)"));
      report(Skipped("pose-source", "not asked (--team-wait-s S listens S seconds)"));
    } else if (profile_failed || security_failed) {
      const char* why = profile_failed ? "the DDS profile does not load" : "the security enclave does not check";
      report(Skipped("team-discovery", why));
      report(Skipped("pose-source", why));
    } else {
      std::vector<std::string> team;
      for (const auto& n : robot.neighbours) team.push_back(n.name);
      const doctor::TeamFacts t = dds_probes.listen(dds, a.domain, robot.name, a.team_wait_s);
      report(team.empty() ? Skipped("team-discovery", "robot.neighbours is empty")
                          : doctor::DiscoveryVerdict(team, t.heard, t.wait_s));
      report(doctor::PoseVerdict(t.pose_topic, t.poses, t.wait_s));
    }
  }

  int ok = 0, failed = 0, skipped = 0;
  for (const auto& r : results) {
    (r.verdict == doctor::Verdict::kOk ? ok : r.verdict == doctor::Verdict::kFail ? failed : skipped)++;
  }
  std::printf("%d ok, %d FAIL, %d skip\n", ok, failed, skipped);
  std::fflush(stdout);
  if (doctor::ExitCodeOf(results) != kExitOk) throw CLI::RuntimeError(kExitFailure);
}

}  // namespace

void RegisterDoctorCommand(CLI::App& app, doctor::DdsProbes dds_probes) {
  auto args = std::make_shared<DoctorArgs>();
  auto* cmd = app.add_subcommand("doctor", "Check this machine against a robot config (one line per check)");
  cmd->add_option("--config", args->config,
                  "Robot config (default $WSR_CONFIG_DIR/$WSR_ROBOT.yaml, as the systemd units use)");
  cmd->add_option(
      "--unit", args->unit,
      "csi-capture unit file whose AmbientCapabilities count (default: the installed wsr-csi-capture.service)");
  cmd->add_option("--records-s", args->records_s, "Seconds to count CSI records on the connector (default 2)")
      ->check(CLI::Range(0.1, 60.0));
  cmd->add_option("--team-wait-s", args->team_wait_s,
                  "Listen this long for the team on rt/wsr/status and for this robot's poses (default 0 = skip)")
      ->check(CLI::Range(0.0, 120.0));
  cmd->add_option("--domain", args->domain, "DDS domain id, overrides dds.domain_id")->envname("WSR_DDS_DOMAIN");
  cmd->add_option("--profiles", args->profiles, "Fast DDS XML profiles, overrides dds.profiles_file")
      ->envname("WSR_DDS_PROFILES_FILE");
  cmd->callback(Guarded("doctor", [args, dds_probes] { RunDoctor(*args, dds_probes); }));
}

}  // namespace wsr::cli
