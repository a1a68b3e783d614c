#pragma once
// Each robot's service config for `wsr demo`, in the layout the services read (config/robots/<robot>.yaml,
// docs/configuration.md): `robot:`, `dds:` and one section per service, written with yaml-cpp's emitter.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "demo_team.hpp"

namespace wsr::cli {

// What every robot's config of one demo shares.
struct DemoSettings {
  int domain_id = 0;
  std::string profiles_file;  // absolute; "" = the built-in loopback participant
  // `wsr demo --secure`: each robot's DDS Security enclave (absolute); a robot not in it is open.
  std::map<std::string, std::string> security_enclaves;
  double speed = 2.0;  // replay (or simulation) speed factor
  // Built-in loopback discovery announces to this many participant indexes per host (docs/dds.md,
  // pitfall 7): every service of every robot is one, so the demo sizes it to its team.
  int max_initial_peers_range = 32;
  std::string subcarriers;                  // the aoa-engine's subcarriers; "" = its default
  std::optional<double> profile_tolerance;  // the aoa-engine's profile_tolerance; unset = its default
  std::optional<int> streaming_links;       // the aoa-engine's max_streaming_links; unset = its default
  std::optional<double> part_interval_s;    // the pairing-service's part_interval_s; unset = its default
  // Live simulation: every csi-capture and pose-provider steps this scenario (absolute path), as the
  // scenario robot DemoRobot::sim_name; "" = they replay the team's files.
  std::string scenario_file;
  // > 0: the pairing-service closes a window once the robot was still this long (every stop ends a
  // window, as on a live robot); 0: windows end when the logs go silent (one window per run).
  double settle_s = 0.0;
  // Team mode: every aoa-engine publishes a bearing per link after each of its robot's windows
  // (auto_publish) and the demo asks nothing; false: the engines answer requests only.
  bool auto_publish = false;
};

// The YAML of 'robot's config. 'start_at_unix_ms' is the common instant the producers start at (0 for
// the consumers' copy, which does not read it). Paths are written as given: pass absolute ones (a
// service resolves a relative path against the config file's own directory).
// The services the demo runs per robot: the consumers start first, the producers once they are up.
inline constexpr const char* kDemoConsumers[] = {"pairing-service", "aoa-engine", "localizer"};
inline constexpr const char* kDemoProducers[] = {"csi-capture", "pose-provider"};

// max_initial_peers_range for a team of 'robots' on one host: every service of every robot, the demo's own
// participant and room for a user's tools (wsr bearings, a ROS 2 node); at least the services' default
// 32, at most the key's 256. (With 32, the services of a 7th robot on the host were never discovered.)
int DemoPeersRange(std::size_t robots);

std::string DemoConfigYaml(const DemoTeam& team, const DemoRobot& robot, const DemoSettings& settings,
                           int64_t start_at_unix_ms);

// Writes 'yaml' to 'path'; throws std::runtime_error naming the file when it cannot.
void WriteTextFile(const std::string& path, const std::string& text);

}  // namespace wsr::cli
