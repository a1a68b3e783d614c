#include "wsr/config/robot_config.hpp"

#include <set>

#include "wsr/core/names.hpp"

namespace wsr::config {

const std::vector<std::string>& ServiceSections() {
  static const std::vector<std::string> sections{"csi_capture", "pose_provider", "pairing_service", "aoa_engine",
                                                 "localizer"};
  return sections;
}

std::string SectionOf(const std::string& service) {
  std::string s = service;
  for (char& c : s) {
    if (c == '-') c = '_';
  }
  return s;
}

const NeighbourConfig* RobotConfig::FindNeighbour(const std::string& n) const {
  for (const auto& nb : neighbours) {
    if (nb.name == n) return &nb;
  }
  return nullptr;
}

csi::MacAddress ReadMac(const Node& node, const std::string& key) {
  const std::string text = node.String(key);
  const auto mac = csi::ParseMac(text);
  if (!mac) node.Fail(key, "'" + text + "' is not a MAC address (six hex bytes: 00:21:6A:53:89:D2)");
  return *mac;
}

std::string ReadRobotName(const Node& node, const std::string& key) {
  const std::string name = node.String(key);
  if (!IsValidRobotName(name)) node.Fail(key, "'" + name + "' is not a robot name ([A-Za-z][A-Za-z0-9_]*)");
  return name;
}

RobotConfig LoadRobotConfig(const Node& root) {
  const Node r = root.Child("robot");
  RobotConfig c;
  c.name = ReadRobotName(r, "name");
  c.mac = ReadMac(r, "mac");
  std::set<std::string> names{c.name};
  for (const Node& n : r.List("neighbours")) {
    NeighbourConfig nb;
    nb.name = ReadRobotName(n, "name");
    nb.mac = ReadMac(n, "mac");
    if (n.Has("position_m")) nb.position_m = n.Vector3("position_m");
    if (!names.insert(nb.name).second) n.Fail("name", "'" + nb.name + "' appears twice (or is the robot itself)");
    if (nb.mac == c.mac) n.Fail("mac", "equals the robot's own MAC");
    c.neighbours.push_back(nb);
  }
  r.Close();
  return c;
}

DdsConfig LoadDdsConfig(const Node& root) {
  DdsConfig c;
  const auto d = root.OptionalChild("dds");
  if (!d) return c;
  c.domain_id = d->Int("domain_id", 0, 0, kMaxDdsDomainId);
  c.profiles_file = d->Path("profiles_file", "");
  c.participant_profile = d->String("participant_profile", c.participant_profile);
  c.max_initial_peers_range = d->Int("max_initial_peers_range", 32, 1, 256);
  c.security_enclave = d->Path("security_enclave", "");
  d->Close();
  return c;
}

}  // namespace wsr::config
