// The one YAML reader (wsr::config::Node): every error names the file, the line and column of the
// offending node and the dotted key path; unknown keys are rejected at any depth. The expected lines
// and columns are those of the YAML texts below (1-based, as an editor shows them).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "wsr/config/bearing_config.hpp"
#include "wsr/config/node.hpp"

using wsr::config::ConfigError;
using wsr::config::ConfigErrorKind;
using wsr::config::Node;

namespace {

// The error a callable throws (fails the test when it throws none).
template <typename F>
ConfigError ErrorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError thrown");
  return ConfigError(ConfigErrorKind::kInvalidValue, "");
}

}  // namespace

TEST_CASE("An unknown key is rejected with its file, line, column and path, at any depth") {
  const Node root = Node::Parse(
      "engine:\n"
      "  rate_hz: 5\n"
      "  inner:\n"
      "    depth_m: 1\n"
      "    colour: blue\n",
      "t.yaml");
  const Node engine = root.Child("engine");
  CHECK(engine.Double("rate_hz", 0, 100) == 5.0);
  CHECK(engine.Child("inner").Double("depth_m", 0, 10) == 1.0);
  // 'colour' was never asked for: closing the outer section finds it two levels down.
  const ConfigError e = ErrorOf([&] { engine.Close(); });
  CHECK(e.kind() == ConfigErrorKind::kUnknownKey);
  CHECK_THAT(e.what(), Catch::StartsWith("t.yaml:5:5: engine.inner.colour: unknown key"));
  CHECK_THAT(e.what(), Catch::Contains("known here: depth_m"));
}

TEST_CASE("A key asked for with a default counts as known even when absent, and Skip accepts a section unread") {
  const Node root = Node::Parse("a: 1\nother_service:\n  anything: [1, 2]\n", "t.yaml");
  CHECK(root.Int("a", 0, 10) == 1);
  CHECK(root.Int("b", 7, 0, 10) == 7);  // absent: the default
  root.Skip("other_service");
  CHECK_NOTHROW(root.Close());
}

TEST_CASE("Keys inside list elements are checked, with the element's index in the path") {
  const Node root = Node::Parse("robots:\n  - name: a\n  - name: b\n    nmae: c\n", "t.yaml");
  for (const Node& r : root.List("robots")) r.String("name");
  const ConfigError e = ErrorOf([&] { root.Close(); });
  CHECK_THAT(e.what(), Catch::StartsWith("t.yaml:4:5: robots[1].nmae: unknown key"));
}

TEST_CASE("A word where a number is expected is a wrong type, at the value's position") {
  const Node root = Node::Parse("speed_mps: fast\n", "t.yaml");
  const ConfigError e = ErrorOf([&] { root.Double("speed_mps", 0, 10); });
  CHECK(e.kind() == ConfigErrorKind::kWrongType);
  CHECK(std::string(e.what()) == "t.yaml:1:12: speed_mps: 'fast' is not a number");
  const ConfigError b = ErrorOf([&] { Node::Parse("on: maybe\n", "t.yaml").Bool("on"); });
  CHECK(std::string(b.what()) == "t.yaml:1:5: on: 'maybe' is not true or false");
  const ConfigError l = ErrorOf([&] { Node::Parse("s: [1, 2]\n", "t.yaml").String("s"); });
  CHECK(l.kind() == ConfigErrorKind::kWrongType);
}

TEST_CASE("A number outside its range is named with the range") {
  const Node root = Node::Parse("x:\n  ratio: 1.5\n", "t.yaml");
  const ConfigError e = ErrorOf([&] { root.Child("x").Double("ratio", 0.0, 1.0); });
  CHECK(e.kind() == ConfigErrorKind::kOutOfRange);
  CHECK(std::string(e.what()) == "t.yaml:2:10: x.ratio: 1.5 is outside [0, 1]");
  CHECK(root.Child("x").Double("ratio", 0.0, 2.0) == 1.5);
}

TEST_CASE("Integers: a fraction is an error, a whole number written as a real is that number") {
  const Node root = Node::Parse("bins: 3.5\nwhole: 360.0\nbig: 1e3\n", "t.yaml");
  const ConfigError e = ErrorOf([&] { root.Int("bins", 1, 1000); });
  CHECK(e.kind() == ConfigErrorKind::kWrongType);
  CHECK(std::string(e.what()) == "t.yaml:1:7: bins: '3.5' is not a whole number");
  CHECK(root.Int("whole", 1, 1000) == 360);
  CHECK(root.Int("big", 1, 1000) == 1000);
  CHECK(ErrorOf([&] { root.Int("whole", 1, 100); }).kind() == ConfigErrorKind::kOutOfRange);
}

TEST_CASE("NaN and infinity are errors, alone and inside vectors") {
  const Node root = Node::Parse("a: .nan\nb: -.inf\nv: [1, .NaN, 0]\nw: [1, 2]\n", "t.yaml");
  const ConfigError a = ErrorOf([&] { root.Double("a", -1e9, 1e9); });
  CHECK(a.kind() == ConfigErrorKind::kNotFinite);
  CHECK(std::string(a.what()) == "t.yaml:1:4: a: '.nan' is not finite");
  CHECK(ErrorOf([&] { root.Double("b", -1e9, 1e9); }).kind() == ConfigErrorKind::kNotFinite);
  // Even with no range at all.
  CHECK(ErrorOf([&] { root.Double("b", -HUGE_VAL, HUGE_VAL); }).kind() == ConfigErrorKind::kNotFinite);
  const ConfigError v = ErrorOf([&] { root.Vector3("v"); });
  CHECK(v.kind() == ConfigErrorKind::kNotFinite);
  CHECK_THAT(v.what(), Catch::StartsWith("t.yaml:3:8: v[1]: "));
  const ConfigError w = ErrorOf([&] { root.Vector3("w"); });
  CHECK(w.kind() == ConfigErrorKind::kWrongType);
  CHECK_THAT(w.what(), Catch::Contains("w: must be a list of 3 numbers [x, y, z]"));
}

TEST_CASE("Enum values are case-insensitive, and the error lists the choices") {
  const auto& choices = wsr::config::SteeringMethodChoices();
  const Node root = Node::Parse("m1: Planar_Free_Scale\nm2: SPATIAL\nm3: planar-free-scale\n", "t.yaml");
  CHECK(root.Enum("m1", choices) == wsr::pipeline::SteeringMethod::kPlanarFreeScale);
  CHECK(root.Enum("m2", choices) == wsr::pipeline::SteeringMethod::kSpatial);
  CHECK(root.Enum("absent", choices, wsr::pipeline::SteeringMethod::kPlanar) == wsr::pipeline::SteeringMethod::kPlanar);
  const ConfigError e = ErrorOf([&] { root.Enum("m3", choices); });
  CHECK(e.kind() == ConfigErrorKind::kInvalidValue);
  CHECK(std::string(e.what()) ==
        "t.yaml:3:5: m3: 'planar-free-scale' is not one of: planar_free_scale, planar, spatial");
}

TEST_CASE("Relative paths resolve against the config file's directory") {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "wsr_config_node_test";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "robot.yaml").string();
  std::ofstream(file) << "rel: data/run.csv\nabs: /var/log/x.dat\nempty: \"\"\n";
  const Node root = Node::LoadFile(file);
  CHECK(root.Path("rel") == dir.string() + "/data/run.csv");
  CHECK(root.Path("abs") == "/var/log/x.dat");
  CHECK(root.Path("empty", "fallback") == "fallback");
  CHECK(root.Path("absent", "") == "");
  CHECK(ErrorOf([&] { root.Path("empty"); }).kind() == ConfigErrorKind::kInvalidValue);
  std::filesystem::remove_all(dir);
}

TEST_CASE("A YAML syntax error names the file and the line of the fault") {
  const ConfigError e = ErrorOf([] { Node::Parse("a: 1\nb: c: d\n", "broken.yaml"); });
  CHECK(e.kind() == ConfigErrorKind::kYamlSyntax);
  CHECK_THAT(e.what(), Catch::StartsWith("broken.yaml:2:"));
  CHECK_THAT(e.what(), Catch::Contains("not valid YAML"));
  // A key given twice is rejected too (YAML requires unique keys; yaml-cpp would keep one silently).
  const ConfigError d = ErrorOf([] { Node::Parse("a: 1\nb: 2\na: 3\n", "dup.yaml"); });
  CHECK(d.kind() == ConfigErrorKind::kYamlSyntax);
  CHECK(std::string(d.what()) == "dup.yaml:3:1: 'a' is given twice (first at line 1)");
}

TEST_CASE("A missing file, a missing key and a missing section are named") {
  const ConfigError f = ErrorOf([] { Node::LoadFile("/nonexistent/wsr.yaml"); });
  CHECK(f.kind() == ConfigErrorKind::kFileNotFound);
  CHECK_THAT(f.what(), Catch::StartsWith("/nonexistent/wsr.yaml: cannot open the file"));
  const Node root = Node::Parse("robot:\n  mac: x\nempty:\n", "t.yaml");
  const ConfigError k = ErrorOf([&] { root.Child("robot").String("name"); });
  CHECK(k.kind() == ConfigErrorKind::kMissingKey);
  CHECK(std::string(k.what()) == "t.yaml:1:1: robot.name: required key is missing");
  CHECK(ErrorOf([&] { root.Child("dds"); }).kind() == ConfigErrorKind::kMissingKey);
  CHECK_FALSE(root.Has("empty"));  // `key:` with no value is absent
  CHECK_FALSE(root.OptionalChild("empty").has_value());
  CHECK(ErrorOf([&] { root.Child("robot").Child("mac"); }).kind() == ConfigErrorKind::kWrongType);
}

TEST_CASE("Command-line values are read like YAML scalars and named by their flag") {
  const Node flags = Node::FromFlags({{"variance_threshold", "0.5"}, {"peaks.max_count", "3"}});
  const wsr::pipeline::BearingConfig b = wsr::config::LoadBearingConfig(flags);
  CHECK(b.variance_threshold == 0.5);
  CHECK(b.peaks.max_count == 3);
  const ConfigError e = ErrorOf([] { wsr::config::LoadBearingConfig(Node::FromFlags({{"peaks.max_count", "0"}})); });
  CHECK(std::string(e.what()) == "--peaks-max-count: 0 is outside [1, 100]");
  const ConfigError m = ErrorOf([] { wsr::config::LoadBearingConfig(Node::FromFlags({{"method", "3d"}})); });
  CHECK(std::string(m.what()) == "--method: '3d' is not one of: planar_free_scale, planar, spatial");
}
