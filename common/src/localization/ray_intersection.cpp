#include "wsr/localization/ray_intersection.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "wsr/core/angles.hpp"

namespace wsr::localization {
namespace {

// The robot sits at p_j − s·b_j (s > 0) for each neighbour j with bearing b_j from robot to j.
// Least squares over the perpendicular distances: Σ w_j |P_j (x − p_j)|², P_j = I − b_j b_jᵀ.
struct Solve {
  bool ok = false;
  Eigen::Vector2d x{0, 0};
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
};

// The weight of ray j's range residual bᵀ(anchor − x) − range beside its perpendicular residual.
double RangeWeight(const BearingRay& r, const LocalizationOptions& options) {
  if (!r.HasRange()) return 0.0;
  const double perp_sigma_m = r.range_m * options.bearing_sigma_rad;
  return r.weight * (perp_sigma_m * perp_sigma_m) / (r.range_sigma_m * r.range_sigma_m);
}

Solve SolveRays(const std::vector<BearingRay>& rays, const std::vector<bool>& use, const LocalizationOptions& options) {
  Eigen::Matrix2d a = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs(0, 0);
  for (std::size_t j = 0; j < rays.size(); ++j) {
    if (!use[j]) continue;
    const Eigen::Vector2d b(std::cos(rays[j].azimuth_rad), std::sin(rays[j].azimuth_rad));
    const Eigen::Matrix2d p = Eigen::Matrix2d::Identity() - b * b.transpose();
    a += rays[j].weight * p;
    rhs += rays[j].weight * p * rays[j].AnchorM();
    // Range: bᵀx = bᵀ·anchor − range (the robot is 'range' before the anchor along the ray).
    const double wr = RangeWeight(rays[j], options);
    if (wr > 0.0) {
      a += wr * b * b.transpose();
      rhs += wr * b * (b.dot(rays[j].AnchorM()) - rays[j].range_m);
    }
  }
  Solve s;
  s.normal = a;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(a);
  if (eig.eigenvalues().minCoeff() <= 1e-9 * std::max(1.0, eig.eigenvalues().maxCoeff())) return s;
  s.x = a.ldlt().solve(rhs);
  s.ok = true;
  return s;
}

// Signed distance of 'x' along the reversed bearing from neighbour j (positive = in front).
double AlongRay(const BearingRay& r, const Eigen::Vector2d& x) {
  const Eigen::Vector2d b(std::cos(r.azimuth_rad), std::sin(r.azimuth_rad));
  return (r.AnchorM() - x).dot(b);
}

double MaxAngleSpreadDeg(const std::vector<BearingRay>& rays, const std::vector<bool>& use) {
  double spread = 0.0;
  for (std::size_t a = 0; a < rays.size(); ++a) {
    for (std::size_t b = a + 1; b < rays.size(); ++b) {
      if (!use[a] || !use[b]) continue;
      // Lines, not directions: 0° and 180° are parallel.
      double d = std::abs(WrapDeg180(RadToDeg(rays[a].azimuth_rad - rays[b].azimuth_rad)));
      d = std::min(d, 180.0 - d);
      spread = std::max(spread, d);
    }
  }
  return spread;
}

}  // namespace

double RayWeight(double profile_variance) { return std::max(0.05, 1.0 - profile_variance); }

LocalizationResult IntersectRays(const std::vector<BearingRay>& rays, const LocalizationOptions& options) {
  LocalizationResult out;
  std::vector<bool> use(rays.size(), false);
  int usable = 0;
  for (std::size_t j = 0; j < rays.size(); ++j) {
    const BearingRay& r = rays[j];
    use[j] = std::isfinite(r.azimuth_rad) && r.AnchorM().allFinite() && std::isfinite(r.weight) && r.weight > 0.0;
    usable += use[j];
  }
  // A range is a second constraint of its ray.
  const auto ranges_in_use = [&] {
    int n = 0;
    for (std::size_t j = 0; j < rays.size(); ++j) n += use[j] && rays[j].HasRange();
    return n;
  };
  // Drop rays the solution lies behind (the bearing would point away from the neighbour), the worst
  // first, and solve again.
  while (true) {
    const int ranged = ranges_in_use();
    if (usable + ranged < options.min_rays) {
      out.status = "fewer than " + std::to_string(options.min_rays) + " usable rays (" + std::to_string(usable) + ")";
      return out;
    }
    if (ranged == 0 && MaxAngleSpreadDeg(rays, use) < options.min_angle_spread_deg) {
      out.status = "rays are nearly parallel (spread < " + std::to_string(options.min_angle_spread_deg) + " deg)";
      return out;
    }
    const Solve s = SolveRays(rays, use, options);
    if (!s.ok) {
      out.status = "ray geometry is degenerate";
      return out;
    }
    std::size_t worst = rays.size();
    double worst_along = -options.max_behind_m;
    for (std::size_t j = 0; j < rays.size(); ++j) {
      if (!use[j]) continue;
      const double along = AlongRay(rays[j], s.x);
      if (along < worst_along) {
        worst_along = along;
        worst = j;
      }
    }
    if (worst != rays.size()) {
      use[worst] = false;
      --usable;
      continue;
    }
    out.ok = true;
    out.position_m = s.x;
    out.rays_used = usable;
    out.ranges_used = ranged;
    double sse = 0.0, wsum = 0.0;
    for (std::size_t j = 0; j < rays.size(); ++j) {
      if (!use[j]) continue;
      const Eigen::Vector2d b(std::cos(rays[j].azimuth_rad), std::sin(rays[j].azimuth_rad));
      const Eigen::Vector2d d = s.x - rays[j].AnchorM();
      const double perp = d.x() * b.y() - d.y() * b.x();
      sse += rays[j].weight * perp * perp;
      wsum += rays[j].weight;
      const double wr = RangeWeight(rays[j], options);
      if (wr > 0.0) {
        const double along = AlongRay(rays[j], s.x) - rays[j].range_m;
        sse += wr * along * along;
      }
    }
    out.rms_residual_m = std::sqrt(sse / wsum);
    // Covariance from the weighted normal equations scaled by the residual variance; with exactly
    // two constraints there are no residual degrees of freedom, so a 0.05 m floor per ray stands in.
    const int dof = usable + ranged - 2;
    const double sigma2 = dof > 0 ? sse / dof : 0.0025 * wsum / usable;
    out.covariance_m2 = sigma2 * s.normal.inverse();
    return out;
  }
}

}  // namespace wsr::localization
