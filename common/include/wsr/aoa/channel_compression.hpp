#pragma once
// Eigen-channels: the sum of K channel profiles of one wavenumber over fewer channels.
//
// With a_t = e^{+jκ d_t·u} and H the packets × channels matrix, the summed profile is
//   B(u) = Σ_k |aᴴh_k|² = ‖Hᴴa‖²,
// which no unitary mix of the channels changes: with HᴴH = V Λ Vᴴ (λ_0 ≥ λ_1 ≥ …) the eigen-channels
// g_i = H v_i (orthogonal, ‖g_i‖² = λ_i) give B = Σ_i |aᴴg_i|² exactly. The subcarriers of one packet
// see one smooth frequency response (a few paths), so λ_i falls by ≈ 3× per index on real data.
// Dropping i ≥ r lowers every cell by
//   0 ≤ B − B_r = aᴴ(Σ_{i≥r} g_i g_iᴴ)a ≤ ‖a‖²·λ_r = N·λ_r      (N packets, |a_t| = 1),
// so when N·λ_r ≤ ε·max B_r, the two profiles normalized to their maxima differ by at most ε in
// every cell (max B_r ≤ max B ≤ max B_r + N·λ_r). That a-posteriori test decides the rank r.

#include <vector>

#include "wsr/aoa/bartlett_profile.hpp"

namespace wsr::aoa {

// True when ComputeProfile compresses this request: tolerance > 0, a sum of ≥ 2 channels, every
// wavenumber bitwise equal, one finite value per packet in every channel, at least one packet.
bool CompressionApplies(const ApertureData& data, const ProfileOptions& options);

// λ_i of HᴴH, descending: the energy of each eigen-channel ('data' as CompressionApplies accepts).
std::vector<double> EigenChannelEnergies(const ApertureData& data);

// ComputeProfile's compressed path: the leading eigen-channels until N·λ_r ≤ tolerance·max B_r
// (with 'options' as CompressionApplies accepts). The result has channels_computed = r.
AoaProfile ComputeProfileCompressed(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options);

}  // namespace wsr::aoa
