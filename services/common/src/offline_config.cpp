#include "wsr/config/offline_config.hpp"

#include "wsr/config/bearing_config.hpp"
#include "wsr/config/node.hpp"

namespace wsr::config {

OfflineConfig LoadOfflineConfigFile(const std::string& path, const pipeline::BearingConfig& base) {
  const Node root = Node::LoadFile(path);
  OfflineConfig c;
  c.bearing = LoadBearingConfig(root.Child("bearing"), base);
  if (root.Has("antenna_offset_m")) {
    const Eigen::Vector3d v = root.Vector3("antenna_offset_m");
    if ((v.array().abs() > 10.0).any()) {
      root.Fail("antenna_offset_m", "each coordinate must be within [-10, 10] m", ConfigErrorKind::kOutOfRange);
    }
    c.antenna_offset_m = v;
  }
  root.Close();
  return c;
}

}  // namespace wsr::config
