#include "demo_config.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace wsr::cli {
namespace {

constexpr double kDemoReaderWaitS = 60.0;  // producers' wait for their readers (csi-capture, pose-provider)

void Vec(YAML::Emitter& o, const Eigen::Vector3d& v) {
  o << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << v.z() << YAML::EndSeq;
}

void RobotSection(YAML::Emitter& o, const DemoTeam& team, const DemoRobot& robot) {
  o << YAML::Key << "robot" << YAML::Value << YAML::BeginMap;
  o << YAML::Key << "name" << YAML::Value << robot.name;
  o << YAML::Key << "mac" << YAML::Value << YAML::DoubleQuoted << csi::FormatMac(robot.mac);
  o << YAML::Key << "neighbours" << YAML::Value << YAML::BeginSeq;
  for (const DemoRobot& nb : team.robots) {
    if (nb.name == robot.name) continue;
    o << YAML::BeginMap;
    o << YAML::Key << "name" << YAML::Value << nb.name;
    o << YAML::Key << "mac" << YAML::Value << YAML::DoubleQuoted << csi::FormatMac(nb.mac);
    // A moving robot's localizer is given where each neighbour stands during its first motion; a still
    // robot's, the positions of the robots that never move.
    const std::optional<Eigen::Vector3d> position_m =
        robot.moving ? team.NeighbourTruthM(robot.name, nb.name) : nb.position_m;
    if (position_m) {
      o << YAML::Key << "position_m" << YAML::Value;
      Vec(o, *position_m);
    }
    o << YAML::EndMap;
  }
  o << YAML::EndSeq << YAML::EndMap;
}

void DdsSection(YAML::Emitter& o, const DemoSettings& s, const DemoRobot& robot) {
  o << YAML::Key << "dds" << YAML::Value << YAML::BeginMap;
  o << YAML::Key << "domain_id" << YAML::Value << s.domain_id;
  o << YAML::Key << "max_initial_peers_range" << YAML::Value << s.max_initial_peers_range;
  if (!s.profiles_file.empty()) {
    o << YAML::Key << "profiles_file" << YAML::Value << YAML::DoubleQuoted << s.profiles_file;
  }
  const auto enclave = s.security_enclaves.find(robot.name);
  if (enclave != s.security_enclaves.end()) {
    o << YAML::Key << "security_enclave" << YAML::Value << YAML::DoubleQuoted << enclave->second;
  }
  o << YAML::EndMap;
}

// The simulated sources' shared keys: the scenario and which of its robots.
void SimulatedKeys(YAML::Emitter& o, const DemoSettings& s, const std::string& sim_robot) {
  o << YAML::Key << "scenario_file" << YAML::Value << YAML::DoubleQuoted << s.scenario_file;
  o << YAML::Key << "robot" << YAML::Value << sim_robot;
}

void Producers(YAML::Emitter& o, const DemoTeam& team, const DemoRobot& r, const DemoSettings& s, int64_t start_ms) {
  const bool live = !s.scenario_file.empty();
  o << YAML::Key << "csi_capture" << YAML::Value << YAML::BeginMap;
  o << YAML::Key << "source" << YAML::Value << (live ? "simulated" : "dat_replay");
  // The whole team's readers (its own pairing-service and each neighbour's, on the link topics) before the
  // first frame: a frame written before its reader matched is lost (VOLATILE). A large team's discovery
  // can outlast the start time (20 robots: ~12 s through the Discovery Server); the source then catches up
  // on the frames due meanwhile, late but complete. The timeout only ends a wait for a team that never forms.
  o << YAML::Key << "wait_for_readers" << YAML::Value << team.robots.size();
  o << YAML::Key << "wait_for_readers_timeout_s" << YAML::Value << kDemoReaderWaitS;
  if (live) {
    o << YAML::Key << "simulated" << YAML::Value << YAML::BeginMap;
    SimulatedKeys(o, s, r.sim_name);
    o << YAML::Key << "speed_factor" << YAML::Value << s.speed;
    o << YAML::Key << "start_at_unix_ms" << YAML::Value << start_ms << YAML::EndMap;
  } else {
    o << YAML::Key << "dat_replay" << YAML::Value << YAML::BeginMap;
    o << YAML::Key << "file" << YAML::Value << YAML::DoubleQuoted << r.csi_path;
    o << YAML::Key << "speed_factor" << YAML::Value << s.speed;
    o << YAML::Key << "reference_time_s" << YAML::Value << team.ReferenceTimeOf(r);
    o << YAML::Key << "start_at_unix_ms" << YAML::Value << start_ms << YAML::EndMap;
  }
  o << YAML::EndMap;

  o << YAML::Key << "pose_provider" << YAML::Value << YAML::BeginMap;
  o << YAML::Key << "wait_for_readers" << YAML::Value << 1;
  o << YAML::Key << "wait_for_readers_timeout_s" << YAML::Value << kDemoReaderWaitS;
  if (live) {
    o << YAML::Key << "source" << YAML::Value << "simulated";
    if (r.moving) {
      o << YAML::Key << "antenna_offset_m" << YAML::Value;
      Vec(o, team.antenna_offset_m);
    }
    o << YAML::Key << "simulated" << YAML::Value << YAML::BeginMap;
    SimulatedKeys(o, s, r.sim_name);
    o << YAML::Key << "sensor" << YAML::Value << ToString(team.displacement);
    o << YAML::Key << "speed_factor" << YAML::Value << s.speed;
    o << YAML::Key << "start_at_unix_ms" << YAML::Value << start_ms << YAML::EndMap;
  } else if (r.moving) {
    o << YAML::Key << "source" << YAML::Value << "trajectory_file";
    o << YAML::Key << "antenna_offset_m" << YAML::Value;
    Vec(o, team.antenna_offset_m);
    o << YAML::Key << "trajectory_file" << YAML::Value << YAML::BeginMap;
    o << YAML::Key << "file" << YAML::Value << YAML::DoubleQuoted << team.trajectory_path;
    o << YAML::Key << "format" << YAML::Value << ToString(team.displacement);
    o << YAML::Key << "speed_factor" << YAML::Value << s.speed;
    o << YAML::Key << "reference_time_s" << YAML::Value << team.rx_reference_time_s;
    o << YAML::Key << "start_at_unix_ms" << YAML::Value << start_ms << YAML::EndMap;
  } else {
    o << YAML::Key << "source" << YAML::Value << "static";
    o << YAML::Key << "static" << YAML::Value << YAML::BeginMap << YAML::Key << "position_m" << YAML::Value;
    Vec(o, r.position_m.value_or(Eigen::Vector3d::Zero()));
    o << YAML::Key << "rate_hz" << YAML::Value << 2 << YAML::EndMap;
  }
  o << YAML::EndMap;
}

void Consumers(YAML::Emitter& o, const DemoTeam& team, const DemoSettings& s) {
  // Margins wider than the services' defaults (0.5, 2.0, 1.0 s).
  o << YAML::Key << "pairing_service" << YAML::Value << YAML::BeginMap;
  o << YAML::Key << "idle_close_s" << YAML::Value << 1.0;
  o << YAML::Key << "reverse_wait_s" << YAML::Value << 3.0;
  o << YAML::Key << "stale_neighbour_s" << YAML::Value << 2.0;
  if (s.settle_s > 0) o << YAML::Key << "settle_s" << YAML::Value << s.settle_s;
  if (s.part_interval_s) o << YAML::Key << "part_interval_s" << YAML::Value << *s.part_interval_s;
  o << YAML::EndMap;
  o << YAML::Key << "aoa_engine" << YAML::Value << YAML::BeginMap;
  o << YAML::Key << "auto_publish" << YAML::Value << s.auto_publish;
  if (s.streaming_links) o << YAML::Key << "max_streaming_links" << YAML::Value << *s.streaming_links;
  o << YAML::Key << "bearing" << YAML::Value << YAML::BeginMap;
  o << YAML::Key << "channel" << YAML::Value << team.channel;
  o << YAML::Key << "threads" << YAML::Value << 2;
  if (team.spatial) o << YAML::Key << "method" << YAML::Value << "spatial";
  if (!s.subcarriers.empty()) o << YAML::Key << "subcarriers" << YAML::Value << s.subcarriers;
  if (s.profile_tolerance) o << YAML::Key << "profile_tolerance" << YAML::Value << *s.profile_tolerance;
  o << YAML::EndMap << YAML::EndMap;
  o << YAML::Key << "localizer" << YAML::Value << YAML::BeginMap;
  o << YAML::Key << "neighbour_positions" << YAML::Value << "config" << YAML::EndMap;
}

}  // namespace

int DemoPeersRange(std::size_t robots) {
  constexpr std::size_t kServicesPerRobot = std::size(kDemoConsumers) + std::size(kDemoProducers);
  constexpr std::size_t kSpareParticipants = 16;
  return static_cast<int>(std::clamp<std::size_t>(kServicesPerRobot * robots + kSpareParticipants, 32, 256));
}

std::string DemoConfigYaml(const DemoTeam& team, const DemoRobot& robot, const DemoSettings& settings,
                           int64_t start_at_unix_ms) {
  YAML::Emitter o;
  o.SetDoublePrecision(17);  // round-trips every double
  o << YAML::Comment("generated by wsr demo for " + team.location + "/" + team.run);
  o << YAML::BeginMap;
  RobotSection(o, team, robot);
  DdsSection(o, settings, robot);
  Producers(o, team, robot, settings, start_at_unix_ms);
  Consumers(o, team, settings);
  o << YAML::EndMap;
  if (!o.good()) throw std::logic_error("wsr demo: YAML emitter: " + o.GetLastError());
  return std::string(o.c_str()) + "\n";
}

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace wsr::cli
