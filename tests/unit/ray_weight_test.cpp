// RayWeight: 1 − profile variance, floored at 0.05 (the rule 'wsr eval' and the localizer share).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "wsr/core/angles.hpp"
#include "wsr/localization/ray_intersection.hpp"

TEST_CASE("RayWeight falls linearly with the profile variance down to the 0.05 floor") {
  CHECK(wsr::localization::RayWeight(0.0) == 1.0);  // a single sharp peak: full weight
  CHECK(wsr::localization::RayWeight(0.3) == Approx(0.7));
  CHECK(wsr::localization::RayWeight(0.89) == Approx(0.11));  // just under the default rejection threshold 0.9
  CHECK(wsr::localization::RayWeight(0.95) == Approx(0.05));  // 1 − 0.95 = 0.05: where the floor starts
  CHECK(wsr::localization::RayWeight(1.0) == 0.05);           // a flat profile still counts a little
  CHECK(wsr::localization::RayWeight(1.4) == 0.05);
}

TEST_CASE("A ray of a flat profile stays in the solve, with a twentieth of a clean ray's weight") {
  // Robot at the origin; exact bearings from three neighbours, the third from a flat profile.
  const Eigen::Vector2d robot(0, 0);
  const std::vector<Eigen::Vector2d> neighbours{{3, 0}, {0, 3}, {-2, -2}};
  const std::vector<double> variance{0.1, 0.1, 1.2};
  std::vector<wsr::localization::BearingRay> rays;
  for (std::size_t j = 0; j < neighbours.size(); ++j) {
    const Eigen::Vector2d d = neighbours[j] - robot;
    rays.push_back({neighbours[j], std::atan2(d.y(), d.x()), wsr::localization::RayWeight(variance[j])});
  }
  const auto exact = wsr::localization::IntersectRays(rays);
  REQUIRE(exact.ok);
  CHECK(exact.rays_used == 3);  // weight 0.05 > 0: used (1 − 1.2 < 0 would have been dropped)
  CHECK(exact.position_m.norm() < 1e-9);

  // Shift the first (clean) ray's line by 0.5 m along y: the solve follows the weights. With rays
  // along x (weight 0.9, line y = 0.5), along y (0.9, line x = 0) and the diagonal (0.05, line y = x),
  // the weighted normal equations are 0.9·x + 0.025·(x − y) = 0 and 0.9·(y − 0.5) + 0.025·(y − x) = 0,
  // whose solution is x = 0.025·y / 0.925 and y = (0.45 + 0.025·x) / 0.925.
  rays[0].neighbour_position_m = Eigen::Vector2d(3, 0.5);
  const auto shifted = wsr::localization::IntersectRays(rays);
  REQUIRE(shifted.ok);
  const double y = 0.45 / (0.925 - 0.025 * 0.025 / 0.925);
  const double x = 0.025 * y / 0.925;
  CHECK(shifted.position_m.x() == Approx(x).margin(1e-12));
  CHECK(shifted.position_m.y() == Approx(y).margin(1e-12));
}
