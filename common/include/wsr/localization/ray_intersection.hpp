#pragma once
// Localization from bearings: the point closest, in the weighted least-squares sense, to a set of
// rays cast from neighbours with known positions along the reversed bearings, and, for rays with a
// range, to the point at that range along the ray.

#include <cmath>
#include <limits>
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
  // Horizontal distance from the bearing's origin to j and its 1σ (m), when the bearing came with a
  // resolved range (near-field SAR); NaN otherwise. With it, one ray fixes a position on its own.
  double range_m = std::numeric_limits<double>::quiet_NaN();
  double range_sigma_m = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector2d AnchorM() const { return neighbour_position_m - origin_offset_m; }
  bool HasRange() const { return std::isfinite(range_m) && std::isfinite(range_sigma_m) && range_sigma_m > 0.0; }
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
  int ranges_used = 0;          // rays whose range entered the solve
  double rms_residual_m = 0.0;  // perpendicular distance of the solution to the rays
};

struct LocalizationOptions {
  int min_rays = 2;
  // A ray is usable only where the solution lies in front of the neighbour along the reversed
  // bearing (a bearing never points away): rays behind are dropped and the solve repeated.
  double max_behind_m = 0.0;
  double min_angle_spread_deg = 5.0;  // reject nearly parallel ray sets (ill-conditioned; not checked
                                      // when a ray has a range, which constrains the along-ray direction)
  // The 1σ bearing error of a ray of weight 1, rad: it puts the perpendicular and the range residuals
  // of a ray in the same units. The ray's perpendicular 1σ is then range·σ/√weight, and its range
  // residual gets weight · (range·σ / range_sigma_m)² beside the perpendicular's weight.
  double bearing_sigma_rad = 2.0 * 3.14159265358979323846 / 180.0;
};

LocalizationResult IntersectRays(const std::vector<BearingRay>& rays, const LocalizationOptions& options = {});

}  // namespace wsr::localization
