#pragma once
// Geometric radio channel between two antennas: the direct path plus image-source reflections of a
// rectangular room (exact for a box: the image method unfolds every specular path), each path
// attenuated by the walls (obstacle segments) it crosses. Evaluated at the true HT20 subcarrier
// frequencies f_c + k·312.5 kHz.
//   H(f) = Σ_p a_p · exp(−j 2π f d_p / c),  a_p = λ_c/(4π d_p) · Π Γ · Π 10^(−A_wall/20)
// The channel is reciprocal: H(a→b) = H(b→a).

#include <array>
#include <complex>
#include <vector>

#include <Eigen/Core>

#include "wsr/core/constants.hpp"
#include "wsr/sim/scenario.hpp"

namespace wsr::sim {

struct PropagationPath {
  double length_m = 0.0;
  double amplitude = 0.0;  // linear field amplitude (free space × reflections × walls)
  int reflections = 0;
  int walls_crossed = 0;
  std::vector<Eigen::Vector3d> points_m;  // tx, reflection points..., rx
};

using SubcarrierResponse = std::array<std::complex<double>, kNumSubcarriers>;

class ChannelModel {
 public:
  ChannelModel(const RoomSpec& room, const std::vector<Wall>& walls, int channel);

  // All paths from 'a' to 'b', direct first.
  std::vector<PropagationPath> Paths(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m) const;
  // H at the 30 reported subcarriers (NIC order), linear amplitude (1 = 0 dB path gain).
  SubcarrierResponse Response(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m) const;
  static SubcarrierResponse ResponseOfPaths(const std::vector<PropagationPath>& paths, double centre_hz);
  // Number of walls the segment p→q crosses and their total attenuation in dB.
  double WallLossDb(const Eigen::Vector3d& p_m, const Eigen::Vector3d& q_m, int* crossings) const;

  double centre_hz() const { return centre_hz_; }

 private:
  RoomSpec room_;
  std::vector<Wall> walls_;
  double centre_hz_;
};

}  // namespace wsr::sim
