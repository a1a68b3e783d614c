// Near-field bearings and ranges on the real dev data (skipped without it), against the dataset's
// ground truth: the bearing from the mocap start pose and the distance from it.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "test_data.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/statistics.hpp"
#include "wsr/dataset/evaluation.hpp"

using namespace wsr;

TEST_CASE("Start-pose bearings from the near field beat the plane wave on the LOS dev runs with mocap") {
  const std::string root = test::RequireDevDataset();
  const dataset::DatasetConfig config = dataset::ReadDatasetConfig(root);
  dataset::EvalOptions options;
  options.displacement = trajectory::TrajectoryFormat::kMocap;
  options.bearing.origin = pipeline::BearingOrigin::kStartPose;
  std::vector<double> near_deg, plane_deg, resolved_rel;
  int resolved_in_2_sigma = 0;
  for (const dataset::RunFiles& run : dataset::FindRuns(root)) {
    if (run.nlos()) continue;
    for (const dataset::Sample& s : dataset::EvaluateRun(run, config, options).samples) {
      if (s.status != pipeline::BearingStatus::kOk) continue;
      CHECK(s.origin == pipeline::BearingOrigin::kStartPose);
      near_deg.push_back(std::abs(s.azimuth_error_deg));
      plane_deg.push_back(std::abs(WrapDeg180(s.groundtruth_azimuth_deg - s.plane_azimuth_deg)));
      if (s.range_resolved) {
        const double err = std::abs(s.estimated_range_m - s.groundtruth_range_m);
        resolved_rel.push_back(err / s.groundtruth_range_m);
        resolved_in_2_sigma += err <= 2.0 * s.range_sigma_m;
      }
    }
  }
  REQUIRE(near_deg.size() >= 30);
  // The target (median ≤ 2°) and a clear gain over the plane wave, whose bearing refers to
  // the aperture centroid (3–6° from the start pose at these 3–5 m).
  CHECK(Percentile(near_deg, 0.5) <= 2.0);
  CHECK(Percentile(near_deg, 0.5) <= Percentile(plane_deg, 0.5) - 1.0);
  // Ranges: some resolved (a 1 m semicircle at 3–5 m is at the edge of resolving), those within
  // 35 % of the truth at the median and mostly inside their 2σ interval.
  REQUIRE(resolved_rel.size() >= 6);
  CHECK(Percentile(resolved_rel, 0.5) <= 0.35);
  CHECK(resolved_in_2_sigma >= static_cast<int>(0.8 * resolved_rel.size()));
}

TEST_CASE("End-pose bearings from the near field match the truth from the end pose on the LOS dev runs") {
  const std::string root = test::RequireDevDataset();
  const dataset::DatasetConfig config = dataset::ReadDatasetConfig(root);
  dataset::EvalOptions options;
  options.displacement = trajectory::TrajectoryFormat::kMocap;
  options.bearing.origin = pipeline::BearingOrigin::kEndPose;
  std::vector<double> near_deg, plane_deg;
  for (const dataset::RunFiles& run : dataset::FindRuns(root)) {
    if (run.nlos()) continue;
    for (const dataset::Sample& s : dataset::EvaluateRun(run, config, options).samples) {
      if (s.status != pipeline::BearingStatus::kOk) continue;
      // The origin is the last packet's displacement: a semicircle's end, ~0.6 m from the start.
      CHECK(s.bearing_origin_m.norm() > 0.4);
      near_deg.push_back(std::abs(s.azimuth_error_deg));  // against the truth from the end pose
      plane_deg.push_back(std::abs(WrapDeg180(s.groundtruth_azimuth_deg - s.plane_azimuth_deg)));
    }
  }
  REQUIRE(near_deg.size() >= 30);
  CHECK(Percentile(near_deg, 0.5) <= 2.5);
  CHECK(Percentile(near_deg, 0.5) <= Percentile(plane_deg, 0.5) - 1.0);
}
