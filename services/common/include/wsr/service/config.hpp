#pragma once
// Config loading shared by the services: one YAML file per robot (config/robots/<robot>.yaml) with a
// `robot:` and a `dds:` section plus one section per service. Every key carries its unit; every
// problem throws ConfigError naming the file and the key path ("pairing_service.idle_close_s: ...").

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "wsr/csi/csi_record.hpp"

namespace wsr::service {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A YAML node with its dotted path, for error messages.
class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::string path, std::string file)
      : node_(std::move(node)), path_(std::move(path)), file_(std::move(file)) {}

  bool Has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull(); }
  ConfigNode Child(const std::string& key) const;  // required map
  std::optional<ConfigNode> OptionalChild(const std::string& key) const;
  std::vector<ConfigNode> List(const std::string& key) const;  // required sequence (may be empty)

  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  double Double(const std::string& key, double min, double max) const;
  double Double(const std::string& key, double fallback, double min, double max) const;
  int Int(const std::string& key, int fallback, int min, int max) const;
  bool Bool(const std::string& key, bool fallback) const;
  Eigen::Vector3d Vector3(const std::string& key) const;
  Eigen::Vector3d Vector3(const std::string& key, const Eigen::Vector3d& fallback) const;
  // One of 'choices' (error lists them).
  std::string Enum(const std::string& key, const std::vector<std::string>& choices, const std::string& fallback) const;
  // A path; relative paths are resolved against the config file's directory.
  std::string Path(const std::string& key) const;
  std::string Path(const std::string& key, const std::string& fallback) const;

  [[noreturn]] void Fail(const std::string& key, const std::string& why) const;
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }

 private:
  std::string KeyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  YAML::Node node_;
  std::string path_;
  std::string file_;
};

// Loads and parses a YAML file; throws ConfigError with the file name and yaml-cpp's line/column.
ConfigNode LoadConfigFile(const std::string& path);

struct NeighbourConfig {
  std::string name;
  MacAddress mac{};
  std::optional<Eigen::Vector3d> position_m;  // known position (world frame), for the localizer
};

struct RobotConfig {
  std::string name;
  MacAddress mac{};
  std::vector<NeighbourConfig> neighbours;
  const NeighbourConfig* FindNeighbour(const std::string& name) const;
};

struct DdsConfig {
  int domain_id = 0;
  std::string profiles_file;  // "" = built-in loopback-only participant
  std::string participant_profile = "wsr_participant";
  int max_initial_peers_range = 32;
};

RobotConfig LoadRobotConfig(const ConfigNode& root);  // section `robot:`
DdsConfig LoadDdsConfig(const ConfigNode& root);      // section `dds:` (optional)

}  // namespace wsr::service
