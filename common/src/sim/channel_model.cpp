#include "wsr/sim/channel_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace wsr::sim {

namespace {

// Image of coordinate 'x' in cell 'k' of the unfolded box axis [lo, hi].
double ImageCoordinate(double x, double lo, double hi, int k) {
  const double L = hi - lo;
  const double u = x - lo;
  return lo + ((k % 2 == 0) ? k * L + u : (k + 1) * L - u);
}

// Folds an unfolded coordinate back into [lo, hi] (the real point of a specular path).
double FoldCoordinate(double x, double lo, double hi) {
  const double L = hi - lo;
  double r = std::fmod(x - lo, 2.0 * L);
  if (r < 0) r += 2.0 * L;
  return lo + (r <= L ? r : 2.0 * L - r);
}

// Parameters s ∈ (0, 1) where the unfolded line from 'a' (coordinate in cell k) to 'b' (cell 0)
// crosses a cell boundary of the axis.
void AxisCrossings(double a, double b, double lo, double hi, int k, std::vector<double>* s_out) {
  const double L = hi - lo;
  if (k == 0 || a == b) return;
  if (k > 0) {
    for (int m = 1; m <= k; ++m) s_out->push_back((lo + m * L - a) / (b - a));
  } else {
    for (int m = 0; m >= k + 1; --m) s_out->push_back((lo + m * L - a) / (b - a));
  }
}

bool SegmentsCross(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                   const Eigen::Vector2d& b) {
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const Eigen::Vector2d r = q - p, s = b - a;
  const double denom = cross(r, s);
  if (std::abs(denom) < 1e-15) return false;  // parallel: a grazing path does not go through
  const double t = cross(a - p, s) / denom;
  const double u = cross(a - p, r) / denom;
  return t > 0.0 && t < 1.0 && u >= 0.0 && u <= 1.0;
}

}  // namespace

ChannelModel::ChannelModel(const RoomSpec& room, const std::vector<Wall>& walls, int channel)
    : room_(room), walls_(walls), centre_hz_(ChannelCentreHz(channel)) {}

double ChannelModel::WallLossDb(const Eigen::Vector3d& p_m, const Eigen::Vector3d& q_m, int* crossings) const {
  double loss = 0.0;
  int n = 0;
  for (const Wall& w : walls_) {
    if (SegmentsCross(p_m.head<2>(), q_m.head<2>(), w.from_m, w.to_m)) {
      loss += w.attenuation_db;
      ++n;
    }
  }
  if (crossings) *crossings = n;
  return loss;
}

std::vector<PropagationPath> ChannelModel::Paths(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m) const {
  const double lambda = kSpeedOfLightMps / centre_hz_;
  std::vector<PropagationPath> paths;
  const int order = room_.enabled ? std::max(room_.reflection_order, 0) : 0;
  const int kz_max = room_.enabled && room_.floor_and_ceiling_reflect ? order : 0;
  const double lo[3] = {room_.x_min_m, room_.y_min_m, room_.floor_z_m};
  const double hi[3] = {room_.x_max_m, room_.y_max_m, room_.ceiling_z_m};
  for (int total = 0; total <= order; ++total) {
    for (int kx = -total; kx <= total; ++kx) {
      for (int ky = -(total - std::abs(kx)); ky <= total - std::abs(kx); ++ky) {
        const int rest = total - std::abs(kx) - std::abs(ky);
        if (rest > kz_max) continue;
        for (int kz_sign = (rest == 0 ? 1 : -1); kz_sign <= 1; kz_sign += 2) {
          const int kz = kz_sign * rest;
          const int k[3] = {kx, ky, kz};
          Eigen::Vector3d image;
          for (int ax = 0; ax < 3; ++ax) image[ax] = ImageCoordinate(a_m[ax], lo[ax], hi[ax], k[ax]);
          PropagationPath path;
          path.length_m = (image - b_m).norm();
          path.reflections = total;
          std::vector<double> s_values;
          for (int ax = 0; ax < 3; ++ax) {
            AxisCrossings(image[ax], b_m[ax], lo[ax], hi[ax], k[ax], &s_values);
          }
          std::sort(s_values.begin(), s_values.end());
          path.points_m.push_back(a_m);
          for (double s : s_values) {
            Eigen::Vector3d p = image + s * (b_m - image);
            for (int ax = 0; ax < 3; ++ax) {
              if (k[ax] != 0) p[ax] = FoldCoordinate(p[ax], lo[ax], hi[ax]);
            }
            path.points_m.push_back(p);
          }
          path.points_m.push_back(b_m);
          double loss_db = 0.0;
          for (std::size_t i = 0; i + 1 < path.points_m.size(); ++i) {
            int n = 0;
            loss_db += WallLossDb(path.points_m[i], path.points_m[i + 1], &n);
            path.walls_crossed += n;
          }
          const int side = std::abs(kx) + std::abs(ky);
          path.amplitude = lambda / (4.0 * kPi * std::max(path.length_m, 1e-3)) *
                           std::pow(room_.wall_reflection_coefficient, side) *
                           std::pow(room_.floor_reflection_coefficient, std::abs(kz)) * std::pow(10.0, -loss_db / 20.0);
          paths.push_back(std::move(path));
        }
      }
    }
  }
  return paths;
}

SubcarrierResponse ChannelModel::ResponseOfPaths(const std::vector<PropagationPath>& paths, double centre_hz) {
  SubcarrierResponse h{};
  for (int s = 0; s < kNumSubcarriers; ++s) {
    const double f = centre_hz + SubcarrierOffsetHz(s);
    std::complex<double> sum = 0.0;
    for (const PropagationPath& p : paths) {
      sum += p.amplitude * std::polar(1.0, -2.0 * kPi * f * p.length_m / kSpeedOfLightMps);
    }
    h[s] = sum;
  }
  return h;
}

SubcarrierResponse ChannelModel::Response(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m) const {
  return ResponseOfPaths(Paths(a_m, b_m), centre_hz_);
}

}  // namespace wsr::sim
