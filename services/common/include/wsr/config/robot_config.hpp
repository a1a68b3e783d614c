#pragma once
// The sections every service of a robot reads from the robot's config file (config/robots/<robot>.yaml):
// `robot:` (who I am, who my neighbours are) and `dds:` (how to reach them). Each service also reads
// its own section; the other services' sections are not its business (docs/configuration.md).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wsr/config/node.hpp"
#include "wsr/csi/csi_record.hpp"

namespace wsr::config {

// The section names of the five services, the keys next to `robot:` and `dds:` at the top level.
const std::vector<std::string>& ServiceSections();
// "csi-capture" -> "csi_capture".
std::string SectionOf(const std::string& service);

struct NeighbourConfig {
  std::string name;
  csi::MacAddress mac{};
  std::optional<Eigen::Vector3d> position_m;  // known position (world frame), for the localizer
};

struct RobotConfig {
  std::string name;
  csi::MacAddress mac{};
  std::vector<NeighbourConfig> neighbours;
  const NeighbourConfig* FindNeighbour(const std::string& name) const;
};

struct DdsConfig {
  int domain_id = 0;
  std::string profiles_file;  // "" = built-in loopback-only participant
  std::string participant_profile = "wsr_participant";
  int max_initial_peers_range = 32;
  std::string security_enclave;  // DDS Security enclave directory (docs/security.md); "" = open participant
};

RobotConfig LoadRobotConfig(const Node& root);  // section `robot:` (required)
DdsConfig LoadDdsConfig(const Node& root);      // section `dds:` (optional)

// A MAC address "00:21:6A:53:89:D2" at 'key'.
csi::MacAddress ReadMac(const Node& section, const std::string& key);
// A robot name ([A-Za-z][A-Za-z0-9_]*, wsr/core/names.hpp) at 'key'.
std::string ReadRobotName(const Node& section, const std::string& key);

}  // namespace wsr::config
