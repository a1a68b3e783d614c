// The bearing settings of 'wsr aoa' / 'wsr eval': defaults -> --config FILE -> flags, the flags being
// the bearing keys with '_' -> '-', read and checked by the same loader as the YAML. (The YAML files
// themselves, broken ones included, are tested with the loaders in tests/unit/service.)
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "bearing_options.hpp"
#include "run_command.hpp"
#include "wsr/config/bearing_config.hpp"
#include "wsr/config/node.hpp"

namespace {

// Parses 'args' as the flags of a subcommand that has the bearing flags.
wsr::cli::BearingFlags Parse(std::vector<std::string> args) {
  CLI::App app;
  wsr::cli::BearingFlags flags;
  wsr::cli::AddBearingFlags(&app, flags);
  std::reverse(args.begin(), args.end());  // CLI11 takes them last-first
  app.parse(args);
  return flags;
}

// A YAML file in a fresh directory, removed with the object.
struct TempYaml {
  explicit TempYaml(const std::string& text)
      : dir(wsr::test::MakeTempDir("wsr_cli_config")), path(dir + "/offline.yaml") {
    std::ofstream(path) << text;
  }
  ~TempYaml() { std::filesystem::remove_all(dir); }
  std::string dir, path;
};

}  // namespace

TEST_CASE("Every bearing key has its flag, named as the key with '_' -> '-'") {
  CLI::App app;
  wsr::cli::BearingFlags flags;
  wsr::cli::AddBearingFlags(&app, flags);
  for (const std::string& key : wsr::config::BearingKeys()) {
    INFO(key);
    CHECK(app.get_option_no_throw(wsr::cli::FlagOf(key)) != nullptr);
  }
  CHECK(wsr::cli::FlagOf("peaks.min_relative_magnitude") == "--peaks-min-relative-magnitude");
  CHECK(wsr::cli::FlagOf("variance_threshold") == "--variance-threshold");
}

TEST_CASE("Without a file or flags the settings are the core's defaults, and config/offline.yaml equals them") {
  const wsr::pipeline::BearingConfig d;
  for (const bool with_file : {false, true}) {
    INFO(with_file);
    wsr::cli::BearingFlags flags;
    if (with_file) flags.config_path = std::string(WSR_SOURCE_DIR) + "/config/offline.yaml";
    const auto s = wsr::cli::MakeOfflineConfig(flags);
    CHECK(s.bearing.method == d.method);
    CHECK(s.bearing.subcarriers == d.subcarriers);
    CHECK(s.bearing.grid.n_azimuth == d.grid.n_azimuth);
    CHECK(s.bearing.variance_threshold == d.variance_threshold);
    CHECK(s.bearing.peaks.max_count == d.peaks.max_count);
    CHECK_FALSE(s.channel_given);
  }
}

TEST_CASE("Precedence: defaults, then the YAML file, then the flags") {
  const TempYaml file("bearing:\n  variance_threshold: 0.7\n  polar_bins: 90\n  peaks:\n    max_count: 3\n");
  auto flags = Parse({"--config", file.path, "--variance-threshold", "0.5", "--method", "Spatial"});
  const auto s = wsr::cli::MakeOfflineConfig(flags);
  CHECK(s.bearing.variance_threshold == 0.5);                          // flag over file
  CHECK(s.bearing.grid.n_polar == 90);                                 // file over default
  CHECK(s.bearing.peaks.max_count == 3);                               // file over default
  CHECK(s.bearing.grid.n_azimuth == 360);                              // default
  CHECK(s.bearing.method == wsr::pipeline::SteeringMethod::kSpatial);  // enum values are case-insensitive
}

TEST_CASE("The compat flag starts from the published settings, the file and flags still win") {
  const TempYaml file("bearing:\n  polar_bins: 90\n  max_packets: 2500\n");
  const auto s = wsr::cli::MakeOfflineConfig(Parse({"--compat", "--config", file.path, "--channel", "104"}));
  CHECK(s.bearing.compat);
  CHECK(s.bearing.min_packets == 1);  // published (dataset.json): every packet counts
  CHECK(s.bearing.max_packets == 2500);
  CHECK(s.bearing.grid.n_polar == 90);
  CHECK(s.bearing.channel == 104);
  CHECK(s.channel_given);
  const auto plain = wsr::cli::MakeOfflineConfig(Parse({"--compat"}));
  CHECK(plain.bearing.max_packets == 1500);
}

TEST_CASE("A bad flag value is a config error naming the flag") {
  const auto make = wsr::cli::MakeOfflineConfig;
  CHECK_THROWS_WITH(make(Parse({"--variance-threshold", "-0.5"})), "--variance-threshold: -0.5 is outside [0, 10]");
  CHECK_THROWS_WITH(make(Parse({"--azimuth-bins", "360x180"})), "--azimuth-bins: '360x180' is not a whole number");
  CHECK_THROWS_WITH(make(Parse({"--subcarriers", "all"})),
                    "--subcarriers: 'all' is not one of: centre, all_slope_removed, all_true_frequency");
  CHECK_THROWS_AS(make(Parse({"--polar-bins", ".nan"})), wsr::config::ConfigError);
}

TEST_CASE("The second spellings of the flags are gone") {
  for (const char* old : {"--threshold", "--grid", "--mode"}) {
    INFO(old);
    CHECK_THROWS_AS(Parse({old, "1"}), CLI::ParseError);
  }
}

TEST_CASE("A broken --config file names the file, the line and the key") {
  const TempYaml file("bearing:\n  min_packets: 50\n  colour: blue\n");
  wsr::cli::BearingFlags flags;
  flags.config_path = file.path;
  CHECK_THROWS_WITH(wsr::cli::MakeOfflineConfig(flags),
                    Catch::StartsWith(file.path + ":3:3: bearing.colour: unknown key"));
}
