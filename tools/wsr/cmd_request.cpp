// wsr request — asks a robot's aoa-engine for its bearing to one or every neighbour and prints the answers.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <set>
#include <string>

#include "commands.hpp"
#include "dds_json.hpp"
#include "dds_options.hpp"
#include "exit_codes.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/core/error.hpp"
#include "wsr/dds/codes.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::cli {
namespace {

struct RequestArgs {
  DdsFlags dds;
  std::string robot, neighbour, mode = "latest";
  double timeout_s = 10.0;
  bool json = false;
};

void PrintAnswer(const wsr_msgs::msg::Bearing& b, int64_t rx_ns, bool json) {
  if (json) {
    nlohmann::json j = MessageJson(b);
    if (b.last_packet_received().sec() > 0) j["latency_ms"] = (rx_ns - dds::TimeToNs(b.last_packet_received())) * 1e-6;
    std::printf("%s\n", j.dump().c_str());
  } else if (b.status() == 0) {
    std::printf("%s -> %s: azimuth %.2f deg, elevation %.2f deg, variance %.3f (%s), %u packets used, window %u\n",
                b.robot().c_str(), b.neighbour().c_str(), RadToDeg(b.azimuth_rad()), RadToDeg(b.elevation_rad()),
                b.profile_variance(), b.accepted() ? "accepted" : "rejected", b.packets_used(), b.window_id());
  } else {
    std::printf("%s -> %s: %s: %s\n", b.robot().c_str(), b.neighbour().c_str(),
                dds::ToString(static_cast<dds::BearingCode>(b.status())), b.status_message().c_str());
  }
  std::fflush(stdout);
}

void RunRequest(const RequestArgs& a) {
  if (!dds::IsValidRobotName(a.robot)) throw InputError("--robot '" + a.robot + "' is not a robot name");
  dds::Participant participant(ParticipantOptionsOf(a.dds, "wsr/cli/request"));
  dds::Notifier notifier;
  auto answers = participant.CreateReader<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(
      dds::BearingTopic(a.robot), dds::TopicKind::kBearing, 1024, &notifier);
  auto writer = participant.CreateWriter<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(
      dds::kBearingRequestTopic, dds::TopicKind::kBearingRequest);
  const int64_t deadline_ns = MonotonicNs() + static_cast<int64_t>(a.timeout_s * 1e9);
  // The request is TRANSIENT_LOCAL, so an engine that matches later still receives it; waiting for a
  // match first only makes "no engine" diagnosable.
  writer->WaitForReaders(1, std::chrono::milliseconds(static_cast<int>(std::min(a.timeout_s, 5.0) * 1000)));
  wsr_msgs::msg::BearingRequest r;
  r.header().stamp(dds::WallClockNow());
  r.request_id(static_cast<uint32_t>(MonotonicNs() & 0x7fffffff));
  r.requester("wsr-cli-" + std::to_string(::getpid()));
  r.robot(a.robot);
  r.neighbour(a.neighbour);
  r.mode(static_cast<uint8_t>(a.mode == "next" ? dds::RequestMode::kNextMotion : dds::RequestMode::kLatest));
  r.timeout_s(a.timeout_s);
  writer->Write(r);
  std::set<std::string> waiting;
  const bool all = a.neighbour.empty();
  if (!all) waiting.insert(a.neighbour);
  int got = 0;
  while (MonotonicNs() < deadline_ns) {
    notifier.Wait(std::chrono::milliseconds(50));
    for (auto& [b, rx_ns] : answers->queue().TakeAll()) {
      if (b.requester() != r.requester() || b.request_id() != r.request_id()) continue;
      ++got;
      PrintAnswer(b, rx_ns, a.json);
      waiting.erase(b.neighbour());
      if (!all && waiting.empty()) return;
    }
  }
  if (got == 0) {
    Fail("request", "no answer from robot " + a.robot + "'s aoa-engine within " + std::to_string(a.timeout_s) + " s",
         kExitFailure);
  }
}

}  // namespace

void RegisterRequestCommand(CLI::App& app) {
  auto args = std::make_shared<RequestArgs>();
  auto* cmd = app.add_subcommand("request", "Ask a robot's aoa-engine for its bearing to a neighbour");
  cmd->add_option("--robot", args->robot, "The measuring (moving) robot")->required();
  cmd->add_option("--neighbour", args->neighbour, "Neighbour robot (default: all neighbours)");
  cmd->add_option("--timeout", args->timeout_s, "Seconds to wait for the answer (default 10)")
      ->check(CLI::Range(0.1, 3600.0));
  cmd->add_option("--mode", args->mode, "latest (complete window) or next (next motion window)")
      ->check(CLI::IsMember({"latest", "next"}));
  cmd->add_flag("--json", args->json, "One JSON object per answer");
  AddDdsFlags(cmd, args->dds);
  cmd->callback(Guarded("request", [args] { RunRequest(*args); }));
}

}  // namespace wsr::cli
