// A robot's config file (config/robots/*.yaml) on arbitrary text, loaded as the five services load it:
// robot and dds sections, every service section present with that service's loader, then the whole
// file closed. Bad text is a ConfigError (an InputError); anything else escaping is a finding.
#include <string>

#include "aoa_engine_config.hpp"
#include "csi_capture_config.hpp"
#include "fuzz_support.hpp"
#include "localizer_config.hpp"
#include "pairing_config.hpp"
#include "pose_provider_config.hpp"
#include "wsr/config/node.hpp"
#include "wsr/config/robot_config.hpp"
#include "wsr/core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const wsr::config::Node root = wsr::config::Node::Parse(text, "robot.yaml", wsr::fuzz::Scratch().path());
    const wsr::config::RobotConfig robot = wsr::config::LoadRobotConfig(root);
    wsr::config::LoadDdsConfig(root);
    if (root.Has("csi_capture")) wsr::csi_capture::LoadCsiCaptureConfig(root.Child("csi_capture"), robot);
    if (root.Has("pose_provider")) wsr::pose_provider::LoadPoseProviderConfig(root.Child("pose_provider"), robot);
    if (root.Has("pairing_service")) wsr::pairing_service::LoadPairingConfig(root.Child("pairing_service"));
    if (root.Has("aoa_engine")) wsr::aoa_engine::LoadAoaEngineConfig(root.Child("aoa_engine"));
    if (root.Has("localizer")) wsr::localizer::LoadLocalizerConfig(root.Child("localizer"), robot);
    root.Close();
  } catch (const wsr::InputError&) {
  }
  return 0;
}
