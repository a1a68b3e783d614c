// wsr status — lists the live services and their counters, from what they publish on rt/wsr/status.
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <tuple>

#include "commands.hpp"
#include "dds_json.hpp"
#include "dds_options.hpp"
#include "exit_codes.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/dds/codes.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::cli {
namespace {

struct StatusArgs {
  DdsFlags dds;
  double listen_s = 2.5;
  bool json = false;
};

void PrintRow(const wsr_msgs::msg::ServiceStatus& s) {
  std::printf("%-8s %-16s %7u %-9s %9llu %9llu %7llu %8llu %6llu  %s\n", s.robot().c_str(), s.service().c_str(),
              s.pid(), dds::ToString(static_cast<dds::ServiceState>(s.state())),
              static_cast<unsigned long long>(s.received()), static_cast<unsigned long long>(s.published()),
              static_cast<unsigned long long>(s.dropped()), static_cast<unsigned long long>(s.rejected()),
              static_cast<unsigned long long>(s.errors()), s.detail().c_str());
}

void RunStatus(const StatusArgs& a) {
  const dds::ParticipantOptions options = ParticipantOptionsOf(a.dds, "wsr/cli/status");
  dds::Participant participant(options);
  dds::Notifier notifier;
  auto reader = participant.CreateReader<wsr_msgs::msg::ServiceStatus, wsr_msgs::msg::ServiceStatusPubSubType>(
      dds::kStatusTopic, dds::TopicKind::kStatus, 10000, &notifier);
  // The latest status of each (robot, service, pid).
  std::map<std::tuple<std::string, std::string, uint32_t>, wsr_msgs::msg::ServiceStatus> latest;
  const int64_t start_ns = MonotonicNs();
  while ((MonotonicNs() - start_ns) * 1e-9 < a.listen_s) {
    notifier.Wait(std::chrono::milliseconds(50));
    for (auto& [s, rx_ns] : reader->queue().TakeAll()) {
      (void)rx_ns;
      latest[{s.robot(), s.service(), s.pid()}] = s;
    }
  }
  if (a.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& [key, s] : latest) out.push_back(StatusJson(s));
    std::printf("%s\n", out.dump(2).c_str());
    return;
  }
  std::printf("%-8s %-16s %7s %-9s %9s %9s %7s %8s %6s  %s\n", "robot", "service", "pid", "state", "received",
              "published", "dropped", "rejected", "errors", "detail");
  for (const auto& [key, s] : latest) PrintRow(s);
  if (latest.empty()) std::printf("(no service heard on domain %d within %.1f s)\n", options.domain_id, a.listen_s);
}

}  // namespace

void RegisterStatusCommand(CLI::App& app) {
  auto args = std::make_shared<StatusArgs>();
  auto* cmd = app.add_subcommand("status", "List live services and their counters (from rt/wsr/status)");
  cmd->add_option("--listen", args->listen_s, "Seconds to listen (default 2.5)")->check(CLI::Range(0.1, 600.0));
  cmd->add_flag("--json", args->json, "JSON output");
  AddDdsFlags(cmd, args->dds);
  cmd->callback(Guarded("status", [args] { RunStatus(*args); }));
}

}  // namespace wsr::cli
