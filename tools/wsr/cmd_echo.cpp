// wsr echo — prints the samples of one wsr topic as JSON lines.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "dds_json.hpp"
#include "dds_options.hpp"
#include "exit_codes.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/core/error.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::cli {
namespace {

struct EchoArgs {
  DdsFlags dds;
  std::string topic;
  int count = 0;           // 0 = no limit
  double timeout_s = 0.0;  // 0 = no limit
};

template <typename T, typename PubSub>
void Echo(const EchoArgs& a, dds::TopicKind kind) {
  dds::Participant participant(ParticipantOptionsOf(a.dds, "wsr/cli/echo"));
  dds::Notifier notifier;
  auto reader = participant.CreateReader<T, PubSub>(a.topic, kind, 100000, &notifier);
  const int64_t start_ns = MonotonicNs();
  int n = 0;
  while (a.timeout_s <= 0 || (MonotonicNs() - start_ns) * 1e-9 < a.timeout_s) {
    notifier.Wait(std::chrono::milliseconds(50));
    for (auto& [msg, rx_ns] : reader->queue().TakeAll()) {
      (void)rx_ns;
      std::printf("%s\n", MessageJson(msg).dump().c_str());
      std::fflush(stdout);
      if (a.count > 0 && ++n >= a.count) return;
    }
  }
}

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

void RunEcho(const EchoArgs& a) {
  const std::string& t = a.topic;
  if (t == dds::kBearingRequestTopic) {
    Echo<wsr_msgs::msg::BearingRequest, wsr_msgs::msg::BearingRequestPubSubType>(a, dds::TopicKind::kBearingRequest);
  } else if (t == dds::kStatusTopic) {
    Echo<wsr_msgs::msg::ServiceStatus, wsr_msgs::msg::ServiceStatusPubSubType>(a, dds::TopicKind::kStatus);
  } else if (EndsWith(t, "/bearing")) {
    Echo<wsr_msgs::msg::Bearing, wsr_msgs::msg::BearingPubSubType>(a, dds::TopicKind::kBearing);
  } else if (EndsWith(t, "/localization")) {
    Echo<wsr_msgs::msg::Localization, wsr_msgs::msg::LocalizationPubSubType>(a, dds::TopicKind::kLocalization);
  } else if (EndsWith(t, "/aoa_profile")) {
    Echo<wsr_msgs::msg::AoaProfile, wsr_msgs::msg::AoaProfilePubSubType>(a, dds::TopicKind::kAoaProfile);
  } else if (EndsWith(t, "/csi")) {
    Echo<wsr_msgs::msg::CsiFrame, wsr_msgs::msg::CsiFramePubSubType>(a, dds::TopicKind::kCsi);
  } else if (EndsWith(t, "/pose")) {
    Echo<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(a, dds::TopicKind::kPose);
  } else if (EndsWith(t, "/pose_estimate")) {
    Echo<geometry_msgs::msg::PoseWithCovarianceStamped, geometry_msgs::msg::PoseWithCovarianceStampedPubSubType>(
        a, dds::TopicKind::kPoseEstimate);
  } else if (EndsWith(t, "/link_window")) {
    Echo<wsr_msgs::msg::LinkWindow, wsr_msgs::msg::LinkWindowPubSubType>(a, dds::TopicKind::kLinkWindow);
  } else {
    throw InputError("unknown topic '" + t +
                     "' (rt/wsr/bearing_request, rt/wsr/status, "
                     "rt/wsr/<robot>/{bearing,localization,aoa_profile,csi,pose,pose_estimate,link_window})");
  }
}

}  // namespace

void RegisterEchoCommand(CLI::App& app) {
  auto args = std::make_shared<EchoArgs>();
  auto* cmd = app.add_subcommand("echo", "Print the samples of a wsr topic as JSON lines");
  cmd->add_option("topic", args->topic, "DDS topic, e.g. rt/wsr/rx/bearing or rt/wsr/rx/pose")->required();
  cmd->add_option("--count", args->count, "Stop after N samples");
  cmd->add_option("--timeout", args->timeout_s, "Stop after S seconds");
  AddDdsFlags(cmd, args->dds);
  cmd->callback(Guarded("echo", [args] { RunEcho(*args); }));
}

}  // namespace wsr::cli
