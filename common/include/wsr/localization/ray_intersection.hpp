#pragma once
// Localization from bearings: the point closest, in the weighted least-squares sense, to a set of
// rays cast from neighbours with known positions along the reversed bearings.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace wsr::localization {

struct BearingRay {
  Eigen::Vector2d neighbour_position_m{0, 0};  // known position of neighbour j (world frame)
  double azimuth_rad = 0.0;                    // bearing from the robot to j, CCW from +x (world frame)
  double weight = 1.0;                         // quality weight (RayWeight of the bearing), > 0
  // Where the bearing was measured from, relative to the position solved for: a synthetic aperture's
  // bearing starts at its centroid, δ from the start pose. The ray from x + δ towards j is the ray
  // from x towards j − δ, so the solution stays x.
  Eigen::Vector2d origin_offset_m{0, 0};
  Eigen::Vector2d AnchorM() const { return neighbour_position_m - origin_offset_m; }
};

// The weight of a bearing in the solve, from its profile variance v (0 = one sharp peak, ≈ 1 = a
// flat profile): 1 − v, a confidence falling linearly from a clean peak to no information. It is a
// score, not an inverse error variance (v is a normalised spread in grid cells, not degrees²).
// The floor 0.05 (a twentieth of a perfect bearing: it counts, it cannot dominate) keeps in the solve
// every bearing that passed the variance threshold: with the threshold raised to 1 or more, 1 − v
// reaches 0 or below, and IntersectRays drops a ray of weight ≤ 0.
double RayWeight(double profile_variance);

struct LocalizationResult {
  bool ok = false;
  std::string status;  // why it failed, when !ok
  Eigen::Vector2d position_m{0, 0};
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Zero();
  int rays_used = 0;
  double rms_residual_m = 0.0;  // perpendicular distance of the solution to the rays
};

struct LocalizationOptions {
  int min_rays = 2;
  // A ray is usable only where the solution lies in front of the neighbour along the reversed
  // bearing (a bearing never points away): rays behind are dropped and the solve repeated.
  double max_behind_m = 0.0;
  double min_angle_spread_deg = 5.0;  // reject nearly parallel ray sets (ill-conditioned)
};

LocalizationResult IntersectRays(const std::vector<BearingRay>& rays, const LocalizationOptions& options = {});

}  // namespace wsr::localization
