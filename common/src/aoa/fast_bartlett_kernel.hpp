#pragma once
// The interface between the fast Bartlett driver (fast_bartlett.cpp) and its per-ISA kernels
// (fast_bartlett_{portable,avx2,avx512}.cpp). The kernel files are compiled with different target
// flags, so this header holds plain data and function-pointer types only: no inline functions and
// no standard-library templates, which would otherwise be instantiated with AVX-512 code in one
// object and could be picked by the linker for code that runs on any x86-64.

namespace wsr::aoa::kernels {

// Packet and azimuth-job arrays are zero-padded to a multiple of this (the widest vector).
constexpr int kPacketPad = 16;

// One polar row job: the complex sums over packets for the azimuth jobs of polar angle θ_k and,
// when g_mirror_re is not null, of its mirror 180° − θ_k.
//   a_t(j) = x_t·A_j + y_t·B_j   (turns; A_j = sinθ cosφ_j, B_j = sinθ sinφ_j)
//   C = Σ g_t cos 2πa_t,  S = Σ g_t sin 2πa_t   (complex, g_t the z-weighted channel)
// so that Σ g_t e^{−j2πa_t} = C − jS (cell φ_j) and Σ g_t e^{+j2πa_t} = C + jS (cell φ_j + 180°).
struct RowArgs {
  int n_packets = 0;
  const float* x_turns = nullptr;  // κ·x_t/2π
  const float* y_turns = nullptr;  // κ·y_t/2π
  const float* g_re = nullptr;     // h_t·e^{−j2π b_t}, b_t = κ·s_z·cosθ·z_t/2π
  const float* g_im = nullptr;
  const float* g_mirror_re = nullptr;  // h_t·e^{+j2π b_t} (θ mirrored), or null
  const float* g_mirror_im = nullptr;
  int n_phi_padded = 0;           // multiple of kPacketPad; padded jobs have A = B = 0
  const float* coef_a = nullptr;  // A_j
  const float* coef_b = nullptr;  // B_j
  // Accumulated (+=) planes of n_phi_padded floats: C.re, C.im, S.re, S.im, then the same for the
  // mirror row (8 planes with a mirror, 4 without).
  float* sums = nullptr;
};

// g_t = h_t·e^{−j2π z_t c}, and the mirror h_t·e^{+j2π z_t c} (when g_mirror_re is not null). g may
// be h itself (each h_t is read before g_t is written).
struct ZFactorArgs {
  int n_packets_padded = 0;
  const float* z_turns = nullptr;  // κ·z_t/2π
  float c = 0.0f;                  // s_z·cosθ
  const float* h_re = nullptr;
  const float* h_im = nullptr;
  float* g_re = nullptr;
  float* g_im = nullptr;
  float* g_mirror_re = nullptr;
  float* g_mirror_im = nullptr;
};

// The most azimuth jobs (lanes × blocks) one pass of row_multi takes: sizes MultiRowArgs::scratch.
constexpr int kMaxPassJobs = 64;

// One polar row for several weight sets that share the phases a_t(j): the channels of one
// wavenumber (bitwise equal, so identical x/y turns) and, as further sets, their mirror rows. The
// sin/cos of each phase is computed once for all of them; each set gets exactly the sums (and the
// rounding) that 'row' would give it.
struct MultiRowArgs {
  int n_packets = 0;
  const float* x_turns = nullptr;
  const float* y_turns = nullptr;
  int n_phi_padded = 0;
  const float* coef_a = nullptr;
  const float* coef_b = nullptr;
  int n_weights = 0;
  const float* const* w_re = nullptr;  // [n_weights] → n_packets floats: g (or g_mirror) of one channel
  const float* const* w_im = nullptr;
  // [n_weights] → 4 accumulated (+=) planes of n_phi_padded floats: C.re, C.im, S.re, S.im.
  float* const* sums = nullptr;
  float* scratch = nullptr;  // n_weights · 4 · kMaxPassJobs floats, kernel workspace
};

// Spherical-wave (near-field) steering at arbitrary cells (the jobs), several weight sets sharing
// each sin/cos as in row_multi. Cell j is the point R_j·U_j from the packets' origin (U_j a unit
// vector, R_j in turns, s_j = 1/R_j, 0 for the plane wave); the phase of packet t (turns) is
//   a_t(j) = R_j − |R_j U_j − X_t| = (2 U_j·X_t − s_j |X_t|²) / (√(1 − 2 s_j U_j·X_t + s_j² |X_t|²) + 1)
// (the cancellation-free form; s_j = 0 gives the plane wave's U_j·X_t), and the sums are those of
// row_multi: C = Σ g_t cos 2πa_t, S = Σ g_t sin 2πa_t, so that Σ g_t e^{−j2πa_t} = C − jS.
struct NearFieldArgs {
  int n_packets = 0;
  const float* x_turns = nullptr;  // κ·(d_t − origin)/2π, per axis
  const float* y_turns = nullptr;
  const float* z_turns = nullptr;
  const float* norm2_turns = nullptr;  // |X_t|²
  int n_jobs_padded = 0;               // multiple of kPacketPad; padded jobs have U = 0, s = 0
  const float* ux = nullptr;
  const float* uy = nullptr;
  const float* uz = nullptr;
  const float* inverse_range = nullptr;  // s_j, 1/turns
  int n_weights = 0;
  const float* const* w_re = nullptr;  // [n_weights] → n_packets floats (h of one channel)
  const float* const* w_im = nullptr;
  float* const* sums = nullptr;  // [n_weights] → 4 accumulated (+=) planes of n_jobs_padded floats
  float* scratch = nullptr;      // n_weights · 4 · kMaxPassJobs floats
};

// One polar row for a ladder of channels of distinct wavenumbers κ_k = κ_a + m_k·Δκ (m_k integers
// relative to the last anchor a): the phase of channel k is a_t + m_k·δ_t with a_t the anchor's own
// x_t·A_j + y_t·B_j and δ_t = dx_t·A_j + dy_t·B_j (Δκ turns), so e^{j2π(a_t + m_k δ_t)} =
// e^{j2πa_t}·(e^{j2πδ_t})^{m_k}: per packet and job one sin/cos for the step and one per anchor, and
// per other channel a complex rotation by the step or its square (conjugated for a negative step)
// instead of a sin/cos. Sums as row_multi's, per weight set. The rotations round differently from
// 'row' (the bound is derived in fast_bartlett.cpp, at Ladder), so these sums are close to, not
// bitwise, those of 'row'.
struct LadderRowArgs {
  int n_packets = 0;
  const float* const* x_turns = nullptr;  // [n_channels] → κ_k·x_t/2π (read for anchors only)
  const float* const* y_turns = nullptr;
  const float* dx_turns = nullptr;  // Δκ·x_t/2π
  const float* dy_turns = nullptr;
  int n_phi_padded = 0;
  const float* coef_a = nullptr;
  const float* coef_b = nullptr;
  int n_channels = 0;
  const int* steps = nullptr;  // [n_channels]: m_k − m_{k−1} ∈ {−2, −1, 1, 2}, or 0: an anchor (always for k = 0)
  int sets_per_channel = 1;  // 1, or 2: the channel's row weights, then its mirror row's
  // [n_channels · sets_per_channel] → n_packets floats, and → 4 accumulated (+=) planes of
  // n_phi_padded floats (C.re, C.im, S.re, S.im), in the order channel 0 set 0, channel 0 set 1, ...
  const float* const* w_re = nullptr;
  const float* const* w_im = nullptr;
  float* const* sums = nullptr;
  float* scratch = nullptr;  // n_channels · sets_per_channel · 4 · kMaxPassJobs floats
};

struct KernelTable {
  const char* name;
  void (*row)(const RowArgs& args);
  void (*row_multi)(const MultiRowArgs& args);
  void (*row_ladder)(const LadderRowArgs& args);
  void (*z_factor)(const ZFactorArgs& args);
  void (*near_field)(const NearFieldArgs& args);
};

// Each returns its table, or null when that kernel was not compiled into this build.
const KernelTable* PortableKernels();
const KernelTable* Avx2Kernels();
const KernelTable* Avx512Kernels();

}  // namespace wsr::aoa::kernels
