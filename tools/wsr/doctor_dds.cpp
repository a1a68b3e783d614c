// wsr doctor's DDS probes: the profiles file through the services' own loader, and a participant that
// listens for the team's status and this robot's poses.
#include <fastdds/dds/log/Log.hpp>

#include <algorithm>
#include <chrono>

#include "commands.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/core/error.hpp"
#include "wsr/dds/conversions.hpp"
#include "wsr/dds/participant.hpp"
#include "wsr/dds/security.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::cli {
namespace {

std::optional<std::string> LoadProfile(const std::string& file, const std::string& participant_profile) {
  try {
    dds::LoadProfilesFile(file, participant_profile);
  } catch (const dds::ProfilesError& e) {
    eprosima::fastdds::dds::Log::Flush();  // Fast DDS's own reasons first
    return std::string(e.what());
  }
  return std::nullopt;
}

doctor::TeamFacts Listen(const config::DdsConfig& dds, const std::string& domain, const std::string& robot,
                         double wait_s) {
  dds::ParticipantOptions o;
  o.domain_id = dds.domain_id;
  if (!domain.empty()) {
    const auto d = dds::ParseDomainId(domain);
    if (!d) throw InputError("--domain: '" + domain + "' is not a domain id 0.." + std::to_string(dds::kMaxDomainId));
    o.domain_id = *d;
  }
  o.name = "wsr/cli/doctor";
  o.profiles_file = dds.profiles_file;
  o.participant_profile = dds.participant_profile;
  o.max_initial_peers_range = dds.max_initial_peers_range;
  o.security_enclave = dds.security_enclave;  // the robot's own identity: a secured team hears no one else
  dds::Participant participant(o);
  dds::Notifier notifier;
  auto status = participant.CreateReader<wsr_msgs::msg::ServiceStatus, wsr_msgs::msg::ServiceStatusPubSubType>(
      dds::kStatusTopic, dds::TopicKind::kStatus, 10000, &notifier);
  doctor::TeamFacts t;
  t.pose_topic = dds::PoseTopic(robot);
  auto poses = participant.CreateReader<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>(
      t.pose_topic, dds::TopicKind::kPose, 10000, &notifier);
  const int64_t start_ns = MonotonicNs();
  while ((MonotonicNs() - start_ns) * 1e-9 < wait_s) {
    notifier.Wait(std::chrono::milliseconds(50));
    for (auto& [s, rx_ns] : status->queue().TakeAll()) {
      (void)rx_ns;
      if (std::find(t.heard.begin(), t.heard.end(), s.robot()) == t.heard.end()) t.heard.push_back(s.robot());
    }
    t.poses += poses->queue().TakeAll().size();
  }
  std::sort(t.heard.begin(), t.heard.end());
  t.wait_s = static_cast<double>(MonotonicNs() - start_ns) * 1e-9;
  return t;
}

}  // namespace

doctor::DdsProbes MakeDoctorDdsProbes() { return doctor::DdsProbes{LoadProfile, Listen, dds::CheckEnclave}; }

}  // namespace wsr::cli
