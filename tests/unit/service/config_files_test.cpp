// The shipped config files load with every loader that reads them (unknown keys rejected), the offline
// config documents the core's defaults, and every file under tests/data/bad_config fails with an error
// that names the file, the line and the key.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "aoa_engine_config.hpp"
#include "csi_capture_config.hpp"
#include "localizer_config.hpp"
#include "pairing_config.hpp"
#include "pose_provider_config.hpp"
#include "wsr/config/bearing_config.hpp"
#include "wsr/config/node.hpp"
#include "wsr/config/offline_config.hpp"
#include "wsr/config/robot_config.hpp"
#include "wsr/config/scenario_loader.hpp"

namespace fs = std::filesystem;
using wsr::config::Node;

namespace {

const std::string kSource = WSR_SOURCE_DIR;

// Loads a robot's config as the five services do: robot and dds, every service section present with
// that service's loader, then the whole file closed. Returns the sections loaded.
std::set<std::string> LoadAsServices(const Node& root) {
  const wsr::config::RobotConfig robot = wsr::config::LoadRobotConfig(root);
  wsr::config::LoadDdsConfig(root);
  std::set<std::string> loaded;
  if (root.Has("csi_capture")) {
    wsr::csi_capture::LoadCsiCaptureConfig(root.Child("csi_capture"), robot);
    loaded.insert("csi_capture");
  }
  if (root.Has("pose_provider")) {
    wsr::pose_provider::LoadPoseProviderConfig(root.Child("pose_provider"), robot);
    loaded.insert("pose_provider");
  }
  if (root.Has("pairing_service")) {
    wsr::pairing_service::LoadPairingConfig(root.Child("pairing_service"));
    loaded.insert("pairing_service");
  }
  if (root.Has("aoa_engine")) {
    wsr::aoa_engine::LoadAoaEngineConfig(root.Child("aoa_engine"));
    loaded.insert("aoa_engine");
  }
  if (root.Has("localizer")) {
    wsr::localizer::LoadLocalizerConfig(root.Child("localizer"), robot);
    loaded.insert("localizer");
  }
  root.Close();
  return loaded;
}

std::vector<fs::path> Files(const std::string& dir, const std::string& extension) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.size() > extension.size() &&
        name.compare(name.size() - extension.size(), extension.size(), extension) == 0)
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("Every shipped robot config loads with the loader of every service that reads it") {
  const auto files = Files(kSource + "/config/robots", ".yaml");
  REQUIRE(files.size() == 8);
  for (const auto& f : files) {
    INFO(f.string());
    const Node root = Node::LoadFile(f.string());
    const auto loaded = LoadAsServices(root);
    const std::string name = f.stem().string();
    // rx, tx2 and the robot-netlink pair run all five services; the loopback robots only csi-capture.
    CHECK(loaded.size() == (name.rfind("loopback-", 0) == 0 ? 1u : 5u));
  }
  // The settings rx.yaml spells out are the ones the engine gets (a section read at all).
  const Node rx = Node::LoadFile(kSource + "/config/robots/rx.yaml");
  const auto engine = wsr::aoa_engine::LoadAoaEngineConfig(rx.Child("aoa_engine"));
  CHECK(engine.bearing.planar_polar_min_deg == 50.0);
  CHECK(engine.bearing.planar_polar_max_deg == 130.0);
  CHECK(engine.bearing.threads == 2);
  CHECK(engine.bearing.method == wsr::pipeline::SteeringMethod::kPlanarFreeScale);
  CHECK(engine.bearing.subcarriers == wsr::pipeline::SubcarrierMode::kAllSlopeRemoved);
}

TEST_CASE("The compose team's config templates load with every service's loader") {
  const auto files = Files(kSource + "/deploy/compose/team", ".yaml.in");
  REQUIRE(files.size() == 4);
  for (const auto& f : files) {
    INFO(f.string());
    std::ifstream in(f);
    std::stringstream text;
    text << in.rdbuf();
    const std::string yaml = std::regex_replace(text.str(), std::regex("@START_MS@"), "0");
    CHECK(LoadAsServices(Node::Parse(yaml, f.string())).size() == 5);
  }
}

TEST_CASE("Every shipped scenario loads") {
  const auto files = Files(kSource + "/config/scenarios", ".yaml");
  REQUIRE(files.size() == 6);  // default, nlos_office, drone_3d, team7, team20, team4_all_ask
  for (const auto& f : files) {
    INFO(f.string());
    const wsr::sim::Scenario s = wsr::config::LoadScenarioFile(f.string());
    CHECK(s.name == f.stem().string());
  }
}

TEST_CASE("config/offline.yaml loads and equals the core's defaults (it documents them)") {
  const wsr::config::OfflineConfig loaded = wsr::config::LoadOfflineConfigFile(kSource + "/config/offline.yaml");
  const wsr::pipeline::BearingConfig& b = loaded.bearing;
  const wsr::pipeline::BearingConfig d;
  CHECK(b.compat == d.compat);
  CHECK(b.channel == d.channel);
  CHECK(b.method == d.method);
  CHECK(b.subcarriers == d.subcarriers);
  CHECK(b.grid.n_azimuth == d.grid.n_azimuth);
  CHECK(b.grid.n_polar == d.grid.n_polar);
  CHECK(b.planar_polar_min_deg == d.planar_polar_min_deg);
  CHECK(b.planar_polar_max_deg == d.planar_polar_max_deg);
  CHECK(b.variance_threshold == d.variance_threshold);
  CHECK(b.profile_tolerance == d.profile_tolerance);
  CHECK(b.variance_domain == d.variance_domain);
  CHECK(b.min_packets == d.min_packets);
  CHECK(b.max_packets == d.max_packets);
  CHECK(b.motion_threshold_m == d.motion_threshold_m);
  CHECK(b.peaks.max_count == d.peaks.max_count);
  CHECK(b.peaks.min_relative_magnitude == d.peaks.min_relative_magnitude);
  CHECK(b.peaks.min_separation_deg == d.peaks.min_separation_deg);
  CHECK(b.threads == d.threads);
  CHECK(b.origin == d.origin);
  CHECK(b.near_field.range_min_m == d.near_field.range_min_m);
  CHECK(b.near_field.range_max_m == d.near_field.range_max_m);
  CHECK(b.near_field.range_bins == d.near_field.range_bins);
  CHECK_FALSE(loaded.antenna_offset_m.has_value());  // commented out: the dataset's offsets
}

TEST_CASE("The bearing origin and the near-field range grid load, and a bad grid names its key") {
  const auto b = wsr::config::LoadBearingConfig(Node::Parse(
      "origin: Start_Pose\nnear_field:\n  range_min_m: 2\n  range_max_m: 20\n  range_bins: 12\n", "t.yaml"));
  CHECK(b.origin == wsr::pipeline::BearingOrigin::kStartPose);
  CHECK(b.near_field.range_min_m == 2.0);
  CHECK(b.near_field.range_max_m == 20.0);
  CHECK(b.near_field.range_bins == 12);
  CHECK(wsr::config::LoadBearingConfig(Node::Parse("origin: end_pose\n", "t.yaml")).origin ==
        wsr::pipeline::BearingOrigin::kEndPose);
  CHECK_THROWS_WITH(wsr::config::LoadBearingConfig(Node::Parse("origin: centre\n", "t.yaml")),
                    Catch::Contains("origin"));
  CHECK_THROWS_WITH(
      wsr::config::LoadBearingConfig(Node::Parse("near_field:\n  range_min_m: 5\n  range_max_m: 4\n", "t.yaml")),
      Catch::Contains("range_max_m"));
}

TEST_CASE("The pairing-service sends parts only when part_interval_s asks for them") {
  using wsr::pairing_service::LoadPairingConfig;
  // The core's default is off (a replay's or a test's assembler sends whole windows); the service's is on.
  CHECK(wsr::pairing::AssemblerOptions{}.part_interval_s == 0.0);
  CHECK(LoadPairingConfig(Node::Parse("idle_close_s: 1\n", "t.yaml")).assembler.part_interval_s == 0.0);
  CHECK(LoadPairingConfig(Node::Parse("part_interval_s: 0\n", "t.yaml")).assembler.part_interval_s == 0.0);
  CHECK(LoadPairingConfig(Node::Parse("part_interval_s: 0.2\n", "t.yaml")).assembler.part_interval_s == 0.2);
}

TEST_CASE("compat true starts from the published settings, and keys given still win") {
  const auto only = wsr::config::LoadBearingConfig(Node::Parse("compat: true\n", "t.yaml"));
  CHECK(only.compat);
  CHECK(only.max_packets == 1500);  // the published dataset.json's cap
  CHECK(only.min_packets == 1);
  const auto given = wsr::config::LoadBearingConfig(Node::Parse("compat: true\nmax_packets: 2500\n", "t.yaml"));
  CHECK(given.max_packets == 2500);
  CHECK(given.min_packets == 1);
}

TEST_CASE("Every broken config under tests/data/bad_config fails naming file, line and key") {
  struct Case {
    std::string file;
    bool service;      // a robot's config (the services' loaders), else config/offline.yaml's layout
    int line;          // of the offending node
    std::string text;  // key path and why
  };
  const std::vector<Case> cases = {
      // config/offline.yaml layout
      {"channel_out_of_range.yaml", false, 2, "bearing.channel: 0 is outside [1, 196]"},
      {"fractional_bins.yaml", false, 2, "bearing.azimuth_bins: '3.5' is not a whole number"},
      {"invalid_yaml.yaml", false, 2, "not valid YAML"},
      {"missing_bearing_section.yaml", false, 1, "bearing: required section is missing"},
      {"negative_threshold.yaml", false, 2, "bearing.variance_threshold: -1 is outside [0, 10]"},
      {"nan_threshold.yaml", false, 2, "bearing.variance_threshold: '.nan' is not finite"},
      {"not_a_number.yaml", false, 2, "bearing.min_packets: 'many' is not a whole number"},
      {"offset_not_three_values.yaml", false, 3, "antenna_offset_m: must be a list of 3 numbers [x, y, z]"},
      {"offset_in_bearing_section.yaml", false, 3, "bearing.antenna_offset_m: unknown key"},
      {"old_method_spelling.yaml", false, 2,
       "bearing.method: 'planar-free-scale' is not one of: planar_free_scale, planar, spatial"},
      {"peak_magnitude_above_one.yaml", false, 3, "bearing.peaks.min_relative_magnitude: 1.5 is outside [0, 1]"},
      {"unknown_key.yaml", false, 5, "bearing.colour: unknown key"},
      {"unknown_method.yaml", false, 2, "bearing.method: 'music' is not one of: planar_free_scale, planar, spatial"},
      {"unknown_subcarriers.yaml", false, 2,
       "bearing.subcarriers: 'half' is not one of: centre, all_slope_removed, all_true_frequency"},
      // a robot's config
      {"unknown_key_in_service.yaml", true, 9, "localizer.min_rayz: unknown key"},
      {"unknown_top_level_section.yaml", true, 6, "aoa_engin: unknown key"},
      {"unknown_key_in_list.yaml", true, 7, "robot.neighbours[0].postion_m: unknown key"},
      {"unknown_key_in_unused_source.yaml", true, 10, "csi_capture.netlink.gruop: unknown key"},
      {"engine_old_grid_layout.yaml", true, 7, "aoa_engine.grid: unknown key"},
      {"engine_unknown_method.yaml", true, 8,
       "aoa_engine.bearing.method: 'foo' is not one of: planar_free_scale, planar, spatial"},
      {"engine_motion_threshold_out_of_range.yaml", true, 8,
       "aoa_engine.bearing.motion_threshold_m: 5 is outside [0, 1]"},
      {"engine_profile_tolerance_out_of_range.yaml", true, 8,
       "aoa_engine.bearing.profile_tolerance: 0.5 is outside [0, 0.1]"},
      {"bad_robot_name.yaml", true, 2, "robot.name: '1rx' is not a robot name"},
      {"domain_out_of_range.yaml", true, 5, "dds.domain_id: 200 is outside [0, 101]"},
      {"pairing_negative_idle.yaml", true, 5, "pairing_service.idle_close_s: -3 is outside [0, 3600]"},
      {"pairing_part_interval_out_of_range.yaml", true, 5, "pairing_service.part_interval_s: 120 is outside [0, 60]"},
      {"pose_unknown_source.yaml", true, 5,
       "pose_provider.source: 'gps' is not one of: trajectory_file, odometry_topic, static, simulated"},
  };
  const std::string dir = kSource + "/tests/data/bad_config/";
  CHECK(Files(dir, ".yaml").size() == cases.size());  // one case per file, none forgotten
  for (const Case& c : cases) {
    const std::string path = dir + c.file;
    INFO(path);
    try {
      if (c.service) {
        LoadAsServices(Node::LoadFile(path));
      } else {
        wsr::config::LoadOfflineConfigFile(path);
      }
      FAIL("loaded without an error");
    } catch (const wsr::config::ConfigError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK_THAT(what, Catch::StartsWith(path + ":" + std::to_string(c.line) + ":"));
      CHECK_THAT(what, Catch::Contains(c.text));
    }
  }
}
