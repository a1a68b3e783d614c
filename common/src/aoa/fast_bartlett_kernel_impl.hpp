// The fast Bartlett kernels, written once over GCC/Clang vector extensions and instantiated by
// each per-ISA file with its own WSR_FAST_AOA_LANES and target flags. Everything here has internal
// linkage (anonymous namespace) so that objects compiled for different ISAs never share a symbol.
// Deliberately includes no headers but the plain kernel interface.
//
// sin/cos of a phase in turns: r = a − round(a) ∈ [−½, ½] is exact in float, then the half angle
// πr ∈ [−π/2, π/2] takes short polynomials (√2·sin πr = r·P(r²), √2·cos πr = Q(r²), near-minimax
// fits with |error| < 5e-9 and 7e-8), and the double-angle formulas give
//   sin 2πr = (√2 sin πr)(√2 cos πr),  cos 2πr = (√2 cos πr)² − 1,
// with an absolute error ≈ 2e-7, i.e. float rounding level.

#ifndef WSR_FAST_AOA_LANES
#error "define WSR_FAST_AOA_LANES before including fast_bartlett_kernel_impl.hpp"
#endif

#include "fast_bartlett_kernel.hpp"

#if defined(__AVX__)
#include <immintrin.h>  // rounding instructions (inline intrinsics only)
#endif

namespace wsr::fast_aoa {
namespace {

#ifndef WSR_FAST_AOA_UNROLL
#define WSR_FAST_AOA_UNROLL 2
#endif

constexpr int kLanes = WSR_FAST_AOA_LANES;
typedef float Vf __attribute__((vector_size(sizeof(float) * WSR_FAST_AOA_LANES)));

static_assert(kPacketPad % kLanes == 0, "the packet padding must be a multiple of the lanes");

inline Vf Load(const float* p) {
  Vf v;
  __builtin_memcpy(&v, p, sizeof(v));
  return v;
}
inline void Store(float* p, Vf v) { __builtin_memcpy(p, &v, sizeof(v)); }
inline Vf Splat(float s) { return Vf{} + s; }

// Rounds to the nearest integer for |a| < 2^22 (the driver keeps phases far below that). Needs IEEE
// semantics: this code is never compiled with -ffast-math.
constexpr float kRoundMagic = 12582912.0f;  // 1.5·2^23

inline Vf RoundNearest(Vf a) {
#if defined(__AVX512F__) && WSR_FAST_AOA_LANES == 16
  // The masked form: the plain one trips a GCC 12 -Wmaybe-uninitialized false positive.
  return _mm512_mask_roundscale_ps(a, static_cast<__mmask16>(0xFFFF), a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
#elif defined(__AVX__) && WSR_FAST_AOA_LANES == 8
  return _mm256_round_ps(a, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
#else
  return (a + kRoundMagic) - kRoundMagic;
#endif
}

inline void SinCos2Pi(Vf a_turns, Vf& sin_out, Vf& cos_out) {
  const Vf r = a_turns - RoundNearest(a_turns);
  const Vf u = r * r;
  const Vf s = r * (4.442882834150e+00f +
                    u * (-7.308241154546e+00f +
                         u * (3.606288958221e+00f + u * (-8.457635961254e-01f + u * 1.092057536007e-01f))));
  const Vf c = 1.414213496565e+00f +
               u * (-6.978850988240e+00f +
                    u * (5.739461170702e+00f + u * (-1.883562987434e+00f + u * 3.106981920769e-01f)));
  sin_out = s * c;
  cos_out = c * c - 1.0f;
}

// Vectorized over azimuth jobs (lanes = consecutive j), looping over packets: no horizontal sums,
// and the per-packet values enter as broadcasts. kBlocks vectors of jobs per pass share those
// broadcasts and give the out-of-order core independent sin/cos chains.
template <bool kMirror, int kBlocks>
inline void RowBlocks(const RowArgs& p, int j) {
  constexpr int kPlanes = kMirror ? 8 : 4;
  Vf coef_a[kBlocks], coef_b[kBlocks], acc[kBlocks][kPlanes];
  for (int b = 0; b < kBlocks; ++b) {
    coef_a[b] = Load(p.coef_a + j + b * kLanes);
    coef_b[b] = Load(p.coef_b + j + b * kLanes);
    for (int q = 0; q < kPlanes; ++q) acc[b][q] = Vf{};
  }
  const int n = p.n_packets;
  for (int t = 0; t < n; ++t) {
    const float x = p.x_turns[t], y = p.y_turns[t];
    const float g_re = p.g_re[t], g_im = p.g_im[t];
    const float m_re = kMirror ? p.g_mirror_re[t] : 0.0f, m_im = kMirror ? p.g_mirror_im[t] : 0.0f;
    for (int b = 0; b < kBlocks; ++b) {
      Vf sn, cs;
      SinCos2Pi(x * coef_a[b] + y * coef_b[b], sn, cs);
      acc[b][0] += g_re * cs;
      acc[b][1] += g_im * cs;
      acc[b][2] += g_re * sn;
      acc[b][3] += g_im * sn;
      if (kMirror) {
        acc[b][4 % kPlanes] += m_re * cs;
        acc[b][5 % kPlanes] += m_im * cs;
        acc[b][6 % kPlanes] += m_re * sn;
        acc[b][7 % kPlanes] += m_im * sn;
      }
    }
  }
  const long plane = p.n_phi_padded;
  for (int b = 0; b < kBlocks; ++b) {
    float* out = p.sums + j + b * kLanes;
    for (int q = 0; q < kPlanes; ++q) Store(out + q * plane, Load(out + q * plane) + acc[b][q]);
  }
}

template <bool kMirror>
void RowImpl(const RowArgs& p) {
  constexpr int kUnroll = WSR_FAST_AOA_UNROLL;
  int j = 0;
  for (; j + kUnroll * kLanes <= p.n_phi_padded; j += kUnroll * kLanes) RowBlocks<kMirror, kUnroll>(p, j);
  for (; j < p.n_phi_padded; j += kLanes) RowBlocks<kMirror, 1>(p, j);
}

void Row(const RowArgs& p) {
  if (p.g_mirror_re != nullptr) {
    RowImpl<true>(p);
  } else {
    RowImpl<false>(p);
  }
}

void ZFactor(const ZFactorArgs& p) {
  const Vf c = Splat(p.c);
  for (int t = 0; t < p.n_packets_padded; t += kLanes) {
    Vf sn, cs;
    SinCos2Pi(Load(p.z_turns + t) * c, sn, cs);
    const Vf h_re = Load(p.h_re + t);
    const Vf h_im = Load(p.h_im + t);
    // h·e^{−jβ} and h·e^{+jβ}, β = 2π z c.
    Store(p.g_re + t, h_re * cs + h_im * sn);
    Store(p.g_im + t, h_im * cs - h_re * sn);
    if (p.g_mirror_re != nullptr) {
      Store(p.g_mirror_re + t, h_re * cs - h_im * sn);
      Store(p.g_mirror_im + t, h_im * cs + h_re * sn);
    }
  }
}

}  // namespace
}  // namespace wsr::fast_aoa
