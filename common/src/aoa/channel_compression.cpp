#include "wsr/aoa/channel_compression.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/Eigenvalues>

#include "wsr/aoa/fast_bartlett.hpp"

namespace wsr::aoa {
namespace {

// max B / (N·λ_0): 1 for one plane wave; 0.06–0.3 on the real data's windows (mocap and odometry).
constexpr double kTypicalCoherence = 0.1;
constexpr int kGuessMargin = 6;

struct Decomposition {
  double scale = 1.0;          // h = input / scale: largest |value| 1, whatever the input's units
  Eigen::MatrixXcd h;          // packets × channels, scaled
  Eigen::MatrixXcd basis;      // v_i, strongest first
  std::vector<double> energy;  // λ_i, descending, ≥ 0
};

Decomposition Decompose(const ApertureData& data) {
  const Eigen::Index n = static_cast<Eigen::Index>(data.displacement_m.size());
  const Eigen::Index k = static_cast<Eigen::Index>(data.channels.size());
  Decomposition d;
  d.h.resize(n, k);
  for (Eigen::Index c = 0; c < k; ++c) {
    d.h.col(c) = Eigen::Map<const Eigen::VectorXcd>(data.channels[c].values.data(), n);
  }
  const double max_abs = d.h.cwiseAbs().maxCoeff();
  if (max_abs > 0.0) {
    d.scale = max_abs;
    d.h /= max_abs;
  }
  Eigen::MatrixXcd gram = Eigen::MatrixXcd::Zero(k, k);
  gram.selfadjointView<Eigen::Lower>().rankUpdate(d.h.adjoint());      // HᴴH, lower half
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> solver(gram);  // reads the lower half
  d.basis = solver.eigenvectors().rowwise().reverse();                 // Eigen sorts ascending
  d.energy.resize(static_cast<std::size_t>(k));
  for (Eigen::Index i = 0; i < k; ++i) d.energy[i] = std::max(0.0, solver.eigenvalues()(k - 1 - i));
  return d;
}

// The exact engines over eigen-channels [begin, end), raw power.
AoaProfile RawProfile(const ApertureData& data, const Decomposition& d, int begin, int end, const AngleGrid& grid,
                      const ProfileOptions& options) {
  const Eigen::MatrixXcd g = d.h * d.basis.middleCols(begin, end - begin);
  ApertureData part;
  part.displacement_m = data.displacement_m;
  part.channels.resize(static_cast<std::size_t>(end - begin));
  for (int i = 0; i < end - begin; ++i) {
    part.channels[i].wavenumber_rad_per_m = data.channels[0].wavenumber_rad_per_m;
    part.channels[i].values.assign(g.col(i).data(), g.col(i).data() + g.rows());
  }
  ProfileOptions raw = options;
  raw.normalize_max = false;
  raw.tolerance = 0.0;
  return FastEngineSupports(part, grid, raw) ? ComputeProfileFast(part, grid, raw)
                                             : ComputeProfileDirect(part, grid, raw);
}

// The fewest leading eigen-channels whose dropped rest is within 'bound' in every cell: N·λ_r ≤ bound.
int RankFor(const std::vector<double>& energy, double n_packets, double bound) {
  int r = 1;
  while (r < static_cast<int>(energy.size()) && n_packets * energy[r] > bound) ++r;
  return r;
}

}  // namespace

bool CompressionApplies(const ApertureData& data, const ProfileOptions& options) {
  if (!(options.tolerance > 0.0) || options.combine != ChannelCombine::kSum) return false;
  if (data.channels.size() < 2 || data.displacement_m.empty()) return false;
  const std::size_t n = data.displacement_m.size();
  for (const SubcarrierChannel& c : data.channels) {
    if (std::memcmp(&c.wavenumber_rad_per_m, &data.channels[0].wavenumber_rad_per_m, sizeof(double)) != 0) {
      return false;
    }
    if (c.values.size() != n) return false;
    for (const std::complex<double>& v : c.values) {
      if (!std::isfinite(v.real()) || !std::isfinite(v.imag())) return false;
    }
  }
  return true;
}

std::vector<double> EigenChannelEnergies(const ApertureData& data) {
  const Decomposition d = Decompose(data);
  std::vector<double> energy = d.energy;
  for (double& e : energy) e *= d.scale * d.scale;
  return energy;
}

AoaProfile ComputeProfileCompressed(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options) {
  const Decomposition d = Decompose(data);
  const double n = static_cast<double>(data.displacement_m.size());
  // First guess: the rank for max B = kTypicalCoherence·N·λ_0, but at most kGuessMargin channels more
  // than one plane wave (max B = N·λ_0) needs: under a noise floor λ stops falling and the guess would
  // take every channel. Too low a guess costs a second pass (the packets' sin/cos again).
  const int plane_wave_rank = RankFor(d.energy, n, options.tolerance * n * d.energy[0]);
  int rank = std::min(plane_wave_rank + kGuessMargin,
                      RankFor(d.energy, n, options.tolerance * kTypicalCoherence * n * d.energy[0]));
  AoaProfile profile = RawProfile(data, d, 0, rank, grid, options);
  const double max_b = *std::max_element(profile.values.begin(), profile.values.end());
  // A less coherent profile has a lower maximum: add the eigen-channels the test still needs. Once is
  // enough: max B only grows with channels, so a rank chosen against this maximum passes.
  const int needed = RankFor(d.energy, n, options.tolerance * max_b);
  if (needed > rank) {
    const AoaProfile rest = RawProfile(data, d, rank, needed, grid, options);
    for (std::size_t c = 0; c < profile.values.size(); ++c) profile.values[c] += rest.values[c];
    rank = needed;
  }
  profile.channels_computed = rank;
  const double power_scale = d.scale * d.scale;
  for (double& v : profile.values) v *= power_scale;
  FinishProfile(profile, options.normalize_max);
  return profile;
}

}  // namespace wsr::aoa
