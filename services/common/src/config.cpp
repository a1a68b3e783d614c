#include "wsr/service/config.hpp"

#include <cmath>
#include <set>

#include "wsr/dds/participant.hpp"
#include "wsr/dds/topics.hpp"

namespace wsr::service {

namespace {
std::string Dir(const std::string& file) {
  const auto slash = file.find_last_of('/');
  return slash == std::string::npos ? "." : file.substr(0, slash);
}
}  // namespace

void ConfigNode::Fail(const std::string& key, const std::string& why) const {
  throw ConfigError(file_ + ": " + KeyPath(key) + ": " + why);
}

ConfigNode ConfigNode::Child(const std::string& key) const {
  if (!Has(key)) Fail(key, "missing section");
  if (!node_[key].IsMap()) Fail(key, "must be a map");
  return ConfigNode(node_[key], KeyPath(key), file_);
}

std::optional<ConfigNode> ConfigNode::OptionalChild(const std::string& key) const {
  if (!Has(key)) return std::nullopt;
  return Child(key);
}

std::vector<ConfigNode> ConfigNode::List(const std::string& key) const {
  std::vector<ConfigNode> out;
  if (!Has(key)) return out;
  if (!node_[key].IsSequence()) Fail(key, "must be a list");
  for (std::size_t i = 0; i < node_[key].size(); ++i) {
    out.emplace_back(node_[key][i], KeyPath(key) + "[" + std::to_string(i) + "]", file_);
  }
  return out;
}

std::string ConfigNode::String(const std::string& key) const {
  if (!Has(key)) Fail(key, "missing key");
  if (!node_[key].IsScalar()) Fail(key, "must be a string");
  return node_[key].as<std::string>();
}

std::string ConfigNode::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

double ConfigNode::Double(const std::string& key, double min, double max) const {
  if (!Has(key)) Fail(key, "missing key");
  double v = 0.0;
  try {
    v = node_[key].as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "'" + node_[key].as<std::string>("?") + "' is not a number");
  }
  if (!std::isfinite(v) || v < min || v > max) {
    Fail(key, std::to_string(v) + " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return v;
}

double ConfigNode::Double(const std::string& key, double fallback, double min, double max) const {
  return Has(key) ? Double(key, min, max) : fallback;
}

int ConfigNode::Int(const std::string& key, int fallback, int min, int max) const {
  if (!Has(key)) return fallback;
  long long v = 0;
  try {
    v = node_[key].as<long long>();
  } catch (const YAML::Exception&) {
    Fail(key, "'" + node_[key].as<std::string>("?") + "' is not an integer");
  }
  if (v < min || v > max) {
    Fail(key, std::to_string(v) + " is outside [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return static_cast<int>(v);
}

bool ConfigNode::Bool(const std::string& key, bool fallback) const {
  if (!Has(key)) return fallback;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "'" + node_[key].as<std::string>("?") + "' is not true/false");
  }
}

Eigen::Vector3d ConfigNode::Vector3(const std::string& key) const {
  if (!Has(key)) Fail(key, "missing key");
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() != 3) Fail(key, "must be a list of 3 numbers [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      Fail(key, "element " + std::to_string(i) + " is not a number");
    }
    if (!std::isfinite(v[i])) Fail(key, "element " + std::to_string(i) + " is not finite");
  }
  return v;
}

Eigen::Vector3d ConfigNode::Vector3(const std::string& key, const Eigen::Vector3d& fallback) const {
  return Has(key) ? Vector3(key) : fallback;
}

std::string ConfigNode::Enum(const std::string& key, const std::vector<std::string>& choices,
                             const std::string& fallback) const {
  const std::string v = String(key, fallback);
  for (const auto& c : choices) {
    if (c == v) return v;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  Fail(key, "'" + v + "' is not one of: " + list);
}

std::string ConfigNode::Path(const std::string& key) const {
  const std::string v = String(key);
  if (v.empty()) Fail(key, "empty path");
  return v[0] == '/' ? v : Dir(file_) + "/" + v;
}

std::string ConfigNode::Path(const std::string& key, const std::string& fallback) const {
  if (!Has(key) || String(key).empty()) return fallback;
  return Path(key);
}

ConfigNode LoadConfigFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open config file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": YAML error at line " + std::to_string(e.mark.line + 1) + ", column " +
                      std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(path + ": the top level must be a map");
  return ConfigNode(root, "", path);
}

const NeighbourConfig* RobotConfig::FindNeighbour(const std::string& n) const {
  for (const auto& nb : neighbours) {
    if (nb.name == n) return &nb;
  }
  return nullptr;
}

namespace {
MacAddress Mac(const ConfigNode& node, const std::string& key) {
  const std::string text = node.String(key);
  const auto mac = ParseMac(text);
  if (!mac) node.Fail(key, "'" + text + "' is not a MAC address (00:21:6A:53:89:D2)");
  return *mac;
}
std::string RobotName(const ConfigNode& node, const std::string& key) {
  const std::string name = node.String(key);
  if (!dds::IsValidRobotName(name)) node.Fail(key, "'" + name + "' is not a robot name ([A-Za-z][A-Za-z0-9_]*)");
  return name;
}
}  // namespace

RobotConfig LoadRobotConfig(const ConfigNode& root) {
  const ConfigNode r = root.Child("robot");
  RobotConfig c;
  c.name = RobotName(r, "name");
  c.mac = Mac(r, "mac");
  std::set<std::string> names{c.name};
  for (const ConfigNode& n : r.List("neighbours")) {
    NeighbourConfig nb;
    nb.name = RobotName(n, "name");
    nb.mac = Mac(n, "mac");
    if (n.Has("position_m")) nb.position_m = n.Vector3("position_m");
    if (!names.insert(nb.name).second) n.Fail("name", "'" + nb.name + "' appears twice (or is the robot itself)");
    if (nb.mac == c.mac) n.Fail("mac", "equals the robot's own MAC");
    c.neighbours.push_back(nb);
  }
  return c;
}

DdsConfig LoadDdsConfig(const ConfigNode& root) {
  DdsConfig c;
  const auto d = root.OptionalChild("dds");
  if (!d) return c;
  c.domain_id = d->Int("domain_id", 0, 0, dds::kMaxDomainId);
  c.profiles_file = d->Path("profiles_file", "");
  c.participant_profile = d->String("participant_profile", c.participant_profile);
  c.max_initial_peers_range = d->Int("max_initial_peers_range", 32, 1, 256);
  return c;
}

}  // namespace wsr::service
