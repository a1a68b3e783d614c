// The shipped offline config loads to the code defaults; every broken config fails with a named error.
#include <catch2/catch.hpp>

#include <filesystem>

#include "bearing_options.hpp"
#include "test_data.hpp"
#include "wsr/core/error.hpp"

TEST_CASE("config/offline.yaml loads and equals the built-in defaults") {
  wsr::cli::BearingFlags flags;
  flags.config_path = std::string(WSR_SOURCE_DIR) + "/config/offline.yaml";
  const auto loaded = wsr::cli::MakeOfflineConfig(flags).bearing;
  const wsr::BearingConfig d;
  CHECK(loaded.channel == d.channel);
  CHECK(loaded.method == d.method);
  CHECK(loaded.subcarriers == d.subcarriers);
  CHECK(loaded.grid.n_azimuth == d.grid.n_azimuth);
  CHECK(loaded.grid.n_polar == d.grid.n_polar);
  CHECK(loaded.planar_polar_min_deg == d.planar_polar_min_deg);
  CHECK(loaded.planar_polar_max_deg == d.planar_polar_max_deg);
  CHECK(loaded.variance_threshold == d.variance_threshold);
  CHECK(loaded.variance_domain == d.variance_domain);
  CHECK(loaded.min_packets == d.min_packets);
  CHECK(loaded.max_packets == d.max_packets);
  CHECK(loaded.peaks.max_peaks == d.peaks.max_peaks);
  CHECK(loaded.peaks.min_relative_magnitude == d.peaks.min_relative_magnitude);
  CHECK(loaded.peaks.min_separation_deg == d.peaks.min_separation_deg);
}

TEST_CASE("Each broken config under tests/data/bad_config fails with an error naming file and key") {
  // file → the text the error must contain
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"channel_out_of_range.yaml", "bearing.channel"},
      {"unknown_method.yaml", "unknown steering method 'music'"},
      {"unknown_subcarriers.yaml", "unknown subcarrier mode 'half'"},
      {"negative_threshold.yaml", "bearing.variance_threshold"},
      {"fractional_bins.yaml", "bearing.azimuth_bins: must be an integer"},
      {"peak_magnitude_above_one.yaml", "bearing.peaks.min_relative_magnitude"},
      {"offset_not_three_values.yaml", "bearing.antenna_offset_m: must be [x, y, z]"},
      {"unknown_key.yaml", "bearing.colour: unknown key"},
      {"invalid_yaml.yaml", "invalid YAML"},
      {"missing_bearing_section.yaml", "missing top-level section 'bearing'"},
      {"not_a_number.yaml", "bearing.min_packets: must be a number"},
  };
  const std::string dir = std::string(WSR_SOURCE_DIR) + "/tests/data/bad_config/";
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.path().extension() == ".yaml";
  CHECK(files == cases.size());  // one case per file, none forgotten
  for (const auto& [file, text] : cases) {
    INFO(file);
    wsr::cli::BearingFlags flags;
    flags.config_path = dir + file;
    CHECK_THROWS_WITH(wsr::cli::MakeOfflineConfig(flags), Catch::Contains(file) && Catch::Contains(text));
  }
}

TEST_CASE("Command-line grid and threshold are validated") {
  wsr::cli::BearingFlags flags;
  flags.grid = "360by180";
  CHECK_THROWS_AS(wsr::cli::MakeOfflineConfig(flags), wsr::InputError);
  flags.grid = "720x360";
  const auto cfg = wsr::cli::MakeOfflineConfig(flags);
  CHECK(cfg.bearing.grid.n_azimuth == 720);
  CHECK(cfg.bearing.grid.n_polar == 360);
  flags.threshold = -0.5;
  CHECK_THROWS_AS(wsr::cli::MakeOfflineConfig(flags), wsr::InputError);
}
