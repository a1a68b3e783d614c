// Ray intersection against exact geometry: rays cast from known neighbours through a known point.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "wsr/core/angles.hpp"
#include "wsr/localization/ray_intersection.hpp"

namespace {

wsr::localization::BearingRay RayTo(const Eigen::Vector2d& robot, const Eigen::Vector2d& neighbour,
                                    double error_deg = 0.0) {
  const Eigen::Vector2d d = neighbour - robot;
  return {neighbour, std::atan2(d.y(), d.x()) + wsr::DegToRad(error_deg), 1.0};
}

}  // namespace

TEST_CASE("Exact bearings from three neighbours intersect at the robot") {
  const Eigen::Vector2d robot(0.5, -0.4);
  const std::vector<wsr::localization::BearingRay> rays = {RayTo(robot, {-2.42, 2.65}), RayTo(robot, {2.53, -2.65}),
                                                           RayTo(robot, {-3.73, -1.49})};
  const auto r = wsr::localization::IntersectRays(rays);
  REQUIRE(r.ok);
  CHECK(r.rays_used == 3);
  CHECK((r.position_m - robot).norm() < 1e-9);
  CHECK(r.rms_residual_m < 1e-9);
}

TEST_CASE("A bearing pointing away from its neighbour is not used") {
  const Eigen::Vector2d robot(0, 0);
  std::vector<wsr::localization::BearingRay> rays = {RayTo(robot, {3, 0}), RayTo(robot, {0, 3}),
                                                     RayTo(robot, {-3, -3})};
  // A fourth neighbour whose bearing is reversed: its line passes through the robot, but the ray
  // (from the neighbour backwards) points away from it. With 3 consistent rays, it must be dropped.
  wsr::localization::BearingRay flipped = RayTo(robot, {3, 3});
  flipped.azimuth_rad += wsr::kPi;
  flipped.neighbour_position_m = Eigen::Vector2d(3, 3) + 2.0 * Eigen::Vector2d(1, 1).normalized();
  rays.push_back(flipped);
  const auto r = wsr::localization::IntersectRays(rays);
  REQUIRE(r.ok);
  CHECK(r.rays_used == 3);
  CHECK(r.position_m.norm() < 1e-9);
}

TEST_CASE("Fewer than two usable rays, parallel rays and NaN bearings give a clear failure") {
  const Eigen::Vector2d robot(0, 0);
  auto one = wsr::localization::IntersectRays({RayTo(robot, {3, 0})});
  CHECK_FALSE(one.ok);
  CHECK(one.status.find("fewer than 2") != std::string::npos);
  auto parallel = wsr::localization::IntersectRays({RayTo(robot, {3, 0}), RayTo(robot, {6, 0.001})});
  CHECK_FALSE(parallel.ok);
  CHECK(parallel.status.find("parallel") != std::string::npos);
  wsr::localization::BearingRay nan_ray = RayTo(robot, {0, 3});
  nan_ray.azimuth_rad = std::nan("");
  auto with_nan = wsr::localization::IntersectRays({RayTo(robot, {3, 0}), nan_ray});
  CHECK_FALSE(with_nan.ok);
}

TEST_CASE("Noisy bearings: error scales with range times angle error and the covariance is calibrated") {
  // Monte Carlo: 2° Gaussian bearing noise at ~3.5 m moves each line by ~12 cm. The predicted
  // covariance (normal equations scaled by the residual variance) must match the empirical scatter
  // of the estimates to within a factor of two.
  const Eigen::Vector2d robot(0.2, 0.1);
  const std::vector<Eigen::Vector2d> neighbours = {
      {-2.42, 2.65}, {2.53, -2.65}, {-3.73, -1.49}, {3.0, 2.0}, {0.5, 4.0}};
  std::mt19937 rng(11);
  std::normal_distribution<double> noise_deg(0.0, 2.0);
  Eigen::Matrix2d empirical = Eigen::Matrix2d::Zero();
  double predicted_trace = 0.0;
  const int trials = 2000;
  int ok = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<wsr::localization::BearingRay> rays;
    for (const auto& n : neighbours) rays.push_back(RayTo(robot, n, noise_deg(rng)));
    const auto r = wsr::localization::IntersectRays(rays);
    if (!r.ok) continue;
    ++ok;
    const Eigen::Vector2d e = r.position_m - robot;
    empirical += e * e.transpose();
    predicted_trace += r.covariance_m2.trace();
  }
  REQUIRE(ok == trials);
  const double emp = empirical.trace() / trials, pred = predicted_trace / trials;
  CHECK(std::sqrt(emp) < 0.15);
  CHECK(std::sqrt(emp) > 0.02);
  CHECK(pred > 0.5 * emp);
  CHECK(pred < 2.0 * emp);
}

TEST_CASE("Weights pull the solution toward the trusted rays") {
  const Eigen::Vector2d robot(0, 0);
  std::vector<wsr::localization::BearingRay> rays = {RayTo(robot, {3, 0}), RayTo(robot, {0, 3}),
                                                     RayTo(robot, {-3, -3}, 10.0)};
  const auto even = wsr::localization::IntersectRays(rays);
  rays[2].weight = 0.01;
  const auto weighted = wsr::localization::IntersectRays(rays);
  REQUIRE(even.ok);
  REQUIRE(weighted.ok);
  CHECK(weighted.position_m.norm() < even.position_m.norm());
}

TEST_CASE("One neighbour with a bearing and a range gives the position on its own") {
  const Eigen::Vector2d robot(0.5, -0.4), neighbour(-2.42, 2.65);
  wsr::localization::BearingRay ray = RayTo(robot, neighbour);
  // Without its range a single ray is a line, not a point.
  CHECK_FALSE(wsr::localization::IntersectRays({ray}).ok);
  ray.range_m = (neighbour - robot).norm();
  ray.range_sigma_m = 0.5;
  const auto r = wsr::localization::IntersectRays({ray});
  REQUIRE(r.ok);
  CHECK(r.ranges_used == 1);
  CHECK((r.position_m - robot).norm() < 1e-9);
  // A range 1 m too long moves the estimate 1 m back along the ray.
  ray.range_m += 1.0;
  const auto longer = wsr::localization::IntersectRays({ray});
  REQUIRE(longer.ok);
  const Eigen::Vector2d away = (robot - neighbour).normalized();
  CHECK((longer.position_m - (robot + away)).norm() < 1e-9);
}

TEST_CASE("Ranges weigh against bearings by their uncertainties") {
  // Two perpendicular rays fix the point exactly; a third neighbour's range off by 1 m pulls the
  // solution along its ray by the share of its weight. Its perpendicular 1σ at range ρ is ρ·σ_b
  // (σ_b = 2°, ρ its range), its range 1σ is s: along its ray the range counts (ρσ_b/s)² times a bearing.
  const Eigen::Vector2d robot(0.0, 0.0);
  std::vector<wsr::localization::BearingRay> rays = {RayTo(robot, {4.0, 0.0}), RayTo(robot, {0.0, 4.0})};
  wsr::localization::BearingRay ranged = RayTo(robot, {4.0, 0.0});
  ranged.range_m = 5.0;
  for (double sigma_m : {0.05, 0.5}) {
    INFO(sigma_m);
    ranged.range_sigma_m = sigma_m;
    std::vector<wsr::localization::BearingRay> all = rays;
    all.push_back(ranged);
    const auto r = wsr::localization::IntersectRays(all);
    REQUIRE(r.ok);
    // Along x: the ray towards (0, 4) has weight 1 (its perpendicular is x), the range w_r; the
    // solution is the weighted mean of x = 0 and x = −1.
    const double w_r = std::pow(ranged.range_m * wsr::DegToRad(2.0) / sigma_m, 2);
    CHECK(r.position_m.x() == Approx(-w_r / (1.0 + w_r)).margin(1e-9));
    CHECK(r.position_m.y() == Approx(0.0).margin(1e-9));
  }
}
