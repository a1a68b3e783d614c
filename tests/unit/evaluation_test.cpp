// Localization rays: a plane-wave fit measures each bearing from the aperture centroid; casting the
// rays from there must give back the start pose, whatever the geometry.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "wsr/core/angles.hpp"
#include "wsr/core/error.hpp"
#include "wsr/dataset/dataset_layout.hpp"
#include "wsr/dataset/evaluation.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

using namespace wsr;

namespace {

// A sample whose bearing is exact as seen from start + centroid.
dataset::Sample SampleFrom(const Eigen::Vector3d& start, const Eigen::Vector3d& centroid,
                           const Eigen::Vector3d& neighbour) {
  dataset::Sample s;
  s.set = "S";
  s.run = "r";
  s.status = pipeline::BearingStatus::kOk;
  s.rejected = false;
  s.profile_variance = 0.2;
  s.rx_start_position_m = start;
  s.neighbour_position_m = neighbour;
  s.aperture_centroid_m = centroid;
  const Eigen::Vector3d d = neighbour - (start + centroid);
  s.estimated_azimuth_deg = RadToDeg(std::atan2(d.y(), d.x()));
  return s;
}

}  // namespace

TEST_CASE("Rays from the aperture centroid localize the start pose") {
  const Eigen::Vector3d start(0.05, -0.48, 0.2);
  const Eigen::Vector3d centroid(0.2, 0.25, 0.0);  // a 1 m semicircle's centroid is ~0.2 m across, 0.2 m ahead
  std::vector<dataset::Sample> samples = {SampleFrom(start, centroid, {-2.42, 2.65, 0.72}),
                                          SampleFrom(start, centroid, {2.53, -2.65, 0.85}),
                                          SampleFrom(start, centroid, {-3.73, -1.49, 0.35})};
  std::vector<const dataset::Sample*> ptrs;
  for (const auto& s : samples) ptrs.push_back(&s);

  const auto from_centroid =
      dataset::LocalizeFromSamples(ptrs, localization::LocalizationOptions{}, dataset::RayOrigin::kApertureCentroid);
  REQUIRE(from_centroid.ok);
  CHECK((from_centroid.rx_est_m - start.head<2>()).norm() < 1e-9);
  CHECK(from_centroid.error_m < 1e-9);

  // The published rule casts them from the start: the exact bearings then meet at the centroid.
  const auto from_start =
      dataset::LocalizeFromSamples(ptrs, localization::LocalizationOptions{}, dataset::RayOrigin::kStartPose);
  REQUIRE(from_start.ok);
  CHECK((from_start.rx_est_m - (start + centroid).head<2>()).norm() < 1e-9);
}

TEST_CASE("The aperture centroid is the mean displacement of the packets used") {
  pipeline::LinkAperture a;
  CHECK(pipeline::ApertureCentroidM(a).norm() == 0.0);  // no packets: no offset, never NaN
  // A semicircle of radius r starting at the origin heading +x, turning left: centroid (0, r) + the
  // mean of (r sin t, −r cos t) over t ∈ [0, π] = (2r/π, 0) → (2r/π, r).
  const double r = 0.32;
  const int n = 20001;
  for (int i = 0; i < n; ++i) {
    const double t = M_PI * i / (n - 1);
    a.data.displacement_m.emplace_back(r * std::sin(t), r - r * std::cos(t), 0.0);
  }
  const Eigen::Vector3d c = pipeline::ApertureCentroidM(a);
  CHECK(c.x() == Approx(2 * r / M_PI).epsilon(1e-4));
  CHECK(c.y() == Approx(r).epsilon(1e-4));
  CHECK(c.z() == 0.0);
}

TEST_CASE("A ground-truth file whose location number is not a whole number is an error naming file and key") {
  // Found by fuzz/ground_truth_json_fuzzer.cpp: 1e300 was cast to int (undefined behaviour).
  const std::string path =
      (std::filesystem::temp_directory_path() / ("wsr-gt-rx-" + std::to_string(::getpid()) + ".json")).string();
  auto write = [&](const std::string& rx) {
    std::ofstream(path) << R"({"channel": {"value": 108}, "true_rx_position": {"value": )" << rx
                        << R"(}, "true_tx_positions": {"value": {}}})";
  };
  write("7");
  CHECK(dataset::ReadGroundTruth(path).rx_id == 7);
  for (const std::string bad : {"1e300", "-1", "2.5", "3000000000"}) {
    INFO(bad);
    write(bad);
    try {
      dataset::ReadGroundTruth(path);
      FAIL("accepted true_rx_position " << bad);
    } catch (const InputError& e) {
      const std::string what = e.what();
      CHECK(what.find(path) != std::string::npos);
      CHECK(what.find("true_rx_position.value") != std::string::npos);
    }
  }
  std::filesystem::remove(path);
}

TEST_CASE("A ground-truth file whose channel is not a 5 GHz channel number is an error naming file and key") {
  // ChannelCentreHz is 5000 + 5·c MHz for c in kMinChannel..kMaxChannel only: channel 0 would steer at
  // 5.000 GHz "ok", 100000 at 505 GHz (phases far beyond the fast engine: a 30 s direct sum per link).
  const std::string path =
      (std::filesystem::temp_directory_path() / ("wsr-gt-channel-" + std::to_string(::getpid()) + ".json")).string();
  auto write = [&](const std::string& channel) {
    std::ofstream(path) << R"({"channel": {"value": )" << channel
                        << R"(}, "true_rx_position": {"value": 1}, "true_tx_positions": {"value": {"tx2": )"
                        << R"({"position": {"x": 1.0, "y": 2.0, "z": 0.5}}}}})";
  };
  write("108");
  CHECK(dataset::ReadGroundTruth(path).channel == 108);
  for (const std::string bad : {"0", "100000", "108.5", "-36"}) {
    INFO(bad);
    write(bad);
    try {
      dataset::ReadGroundTruth(path);
      FAIL("accepted channel " << bad);
    } catch (const InputError& e) {
      const std::string what = e.what();
      CHECK(what.find(path) != std::string::npos);
      CHECK(what.find("channel.value") != std::string::npos);
    }
  }
  std::filesystem::remove(path);
}

TEST_CASE("rx_mac_by_location gives a location's moving robot, and a bad entry is an error naming file and key") {
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() / ("wsr-ds-rxloc-" + std::to_string(::getpid()));
  std::filesystem::create_directories(root / "config_files");
  const std::string path = (root / "config_files" / "dataset.json").string();
  auto write = [&](const std::string& entry) {
    std::ofstream(path) << R"({"input_RX_channel_csi_fn": {"value": {"mac_id": "00:21:6A:53:89:D2"}},)"
                        << R"( "rx_mac_by_location": {"value": {"S/L_b": )" << entry << "}}}";
  };
  write(R"("02:57:53:00:00:0b")");
  const dataset::DatasetConfig cfg = dataset::ReadDatasetConfig(root.string());
  dataset::RunFiles run;
  run.set = "S";
  run.location = "L_b";
  CHECK(csi::FormatMac(*dataset::RxMacOf(cfg, run)) == "02:57:53:00:00:0B");
  run.location = "L";  // not listed: the file's one moving robot
  CHECK(csi::FormatMac(*dataset::RxMacOf(cfg, run)) == "00:21:6A:53:89:D2");
  for (const std::string bad : {R"("02:57:53")", "7"}) {
    INFO(bad);
    write(bad);
    try {
      dataset::ReadDatasetConfig(root.string());
      FAIL("accepted " << bad);
    } catch (const InputError& e) {
      const std::string what = e.what();
      CHECK(what.find(path) != std::string::npos);
      CHECK(what.find("rx_mac_by_location.value.S/L_b") != std::string::npos);
    }
  }
  std::filesystem::remove_all(root);
}
