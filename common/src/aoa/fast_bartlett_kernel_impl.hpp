// The fast Bartlett kernels, written once over GCC/Clang vector extensions and instantiated by
// each per-ISA file with its own WSR_FAST_AOA_LANES and target flags. Everything here has internal
// linkage (anonymous namespace) so that objects compiled for different ISAs never share a symbol.
// Includes only the plain kernel interface and the vector intrinsics (for the square root).
//
// sin/cos of a phase in half-turns h: r = h − round(h) ∈ [−½, ½] is exact in float, πr ∈ [−π/2, π/2]
// takes short polynomials (sin πr = r·P(r²), cos πr = Q(r²), minimax fits), and the parity of
// round(h) gives the sign. Two pairs: the hot loops take degree 7/6 (|error| ≤ 5.9e-7 / 7.9e-6, with
// cos 0 = 1 exactly so that short apertures, whose phases are all near 0, lose nothing; two
// FMAs fewer per packet and cell, which is 10 % of the single-channel kernel: it is bound by the FMA
// ports); where an error is multiplied — the ladder's step phasor, rotated up to 31 times — or where
// the cost is per row rather than per cell (the z-factors), degree 9/8 (≤ 3.4e-9 / 4.7e-8).

#ifndef WSR_FAST_AOA_LANES
#error "define WSR_FAST_AOA_LANES before including fast_bartlett_kernel_impl.hpp"
#endif

#include "fast_bartlett_kernel.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#elif defined(__ARM_NEON)
#include <arm_neon.h>
#endif

namespace wsr::aoa::kernels {
namespace {

#ifndef WSR_FAST_AOA_UNROLL
#define WSR_FAST_AOA_UNROLL 2
#endif
// row_multi: lane blocks per pass, weight sets whose accumulators stay in registers together, and
// packets per chunk of stored sin/cos (per ISA file; the register file sets the first two).
#ifndef WSR_FAST_AOA_MULTI_BLOCKS
#define WSR_FAST_AOA_MULTI_BLOCKS 1
#endif
#ifndef WSR_FAST_AOA_MULTI_WEIGHTS
#define WSR_FAST_AOA_MULTI_WEIGHTS 3
#endif
#ifndef WSR_FAST_AOA_MULTI_CHUNK
#define WSR_FAST_AOA_MULTI_CHUNK 64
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

typedef int Vi __attribute__((vector_size(sizeof(float) * WSR_FAST_AOA_LANES)));

// sin 2πa and cos 2πa from h = 2a in half-turns: h = n + r with n = round(h), r ∈ [−½, ½], so
// sin/cos 2πa = (−1)^n · sin/cos πr. The magic-number rounding leaves n's parity in the lowest
// mantissa bit of (h + 1.5·2^23), which becomes the sign bit; only adds, a shift and xors besides
// the two polynomials, so the FMA units are left for the sums. kFine picks the degree 9/8 pair.
template <bool kFine>
inline void SinCosHalfTurnsOf(Vf h, Vf& sin_out, Vf& cos_out) {
  const Vf shifted = h + kRoundMagic;
  const Vf r = h - (shifted - kRoundMagic);
  const Vi sign = (Vi)shifted << 31;
  const Vf u = r * r;
  Vf s, c;
  if (kFine) {
    s = r *
        (3.141592580045e+00f +
         u * (-5.167706878926e+00f + u * (2.550031377276e+00f + u * (-5.980451741010e-01f + u * 7.722012891564e-02f))));
    c = 9.999999534666e-01f +
        u * (-4.934792858675e+00f + u * (4.058411914160e+00f + u * (-1.331880161207e+00f + u * 2.196967985200e-01f)));
  } else {
    s = r * (3.141582022151e+00f + u * (-5.167142796391e+00f + u * (2.541899027774e+00f + u * -5.546361975267e-01f)));
    c = 1.0f + u * (-4.934166901334e+00f + u * (4.043165653549e+00f + u * -1.226494172206e+00f));
  }
  const Vi s_bits = (Vi)s ^ sign;
  const Vi c_bits = (Vi)c ^ sign;
  sin_out = (Vf)s_bits;
  cos_out = (Vf)c_bits;
}

inline void SinCosHalfTurns(Vf h, Vf& sin_out, Vf& cos_out) { SinCosHalfTurnsOf<false>(h, sin_out, cos_out); }
inline void SinCosHalfTurnsFine(Vf h, Vf& sin_out, Vf& cos_out) { SinCosHalfTurnsOf<true>(h, sin_out, cos_out); }

inline void SinCos2PiFine(Vf a_turns, Vf& sin_out, Vf& cos_out) {
  SinCosHalfTurnsFine(a_turns + a_turns, sin_out, cos_out);
}

// Vectorized over azimuth jobs (lanes = consecutive j), looping over packets: no horizontal sums,
// and the per-packet values enter as broadcasts. kBlocks vectors of jobs per pass share those
// broadcasts and give the out-of-order core independent sin/cos chains.
template <bool kMirror, int kBlocks>
inline void RowBlocks(const RowArgs& p, int j) {
  constexpr int kPlanes = kMirror ? 8 : 4;
  Vf coef_a[kBlocks], coef_b[kBlocks], acc[kBlocks][kPlanes];
  for (int b = 0; b < kBlocks; ++b) {
    coef_a[b] = 2.0f * Load(p.coef_a + j + b * kLanes);  // exact: a power of two
    coef_b[b] = 2.0f * Load(p.coef_b + j + b * kLanes);
    for (int q = 0; q < kPlanes; ++q) acc[b][q] = Vf{};
  }
  const int n = p.n_packets;
  for (int t = 0; t < n; ++t) {
    const float x = p.x_turns[t], y = p.y_turns[t];
    const float g_re = p.g_re[t], g_im = p.g_im[t];
    const float m_re = kMirror ? p.g_mirror_re[t] : 0.0f, m_im = kMirror ? p.g_mirror_im[t] : 0.0f;
    for (int b = 0; b < kBlocks; ++b) {
      Vf sn, cs;
      SinCosHalfTurns(x * coef_a[b] + y * coef_b[b], sn, cs);  // coefficients ×2: half-turns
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

// row_multi. Per pass of kBlocks lane blocks: the packets go in chunks; the sin/cos of a chunk is
// written once to a small buffer (L1), then every weight set sweeps it, kWeights sets at a time
// with their accumulators in registers (per packet: 2·kBlocks loads, 2·kWeights broadcasts,
// 4·kBlocks·kWeights FMAs). Each accumulator sees the same operations in the same order as in
// RowBlocks (from 0, then added to the planes), so the sums are bitwise those of 'row'.
constexpr int kMultiBlocks = WSR_FAST_AOA_MULTI_BLOCKS;
constexpr int kMultiWeights = WSR_FAST_AOA_MULTI_WEIGHTS;
constexpr int kChunkPackets = WSR_FAST_AOA_MULTI_CHUNK;
static_assert(kMultiBlocks * kLanes <= kMaxPassJobs, "MultiRowArgs::scratch holds kMaxPassJobs per plane");

// trig: per packet t of the chunk, kJobs cosines then kJobs sines. acc_mem: per weight set, 4 planes
// of kJobs accumulators (the running sums of this pass).
template <int kBlocks, int kWeights>
inline void SweepChunk(const float* trig, int n_t, const float* const* w_re, const float* const* w_im, int t0,
                       float* acc_mem) {
  constexpr int kJobs = kBlocks * kLanes;
  Vf acc[kWeights][kBlocks][4];
  const float* re[kWeights];
  const float* im[kWeights];
  for (int w = 0; w < kWeights; ++w) {
    re[w] = w_re[w] + t0;
    im[w] = w_im[w] + t0;
    for (int b = 0; b < kBlocks; ++b) {
      for (int q = 0; q < 4; ++q) acc[w][b][q] = Load(acc_mem + (w * 4 + q) * kJobs + b * kLanes);
    }
  }
  for (int t = 0; t < n_t; ++t) {
    const float* row = trig + t * 2 * kJobs;
    Vf cs[kBlocks], sn[kBlocks];
    for (int b = 0; b < kBlocks; ++b) {
      cs[b] = Load(row + b * kLanes);
      sn[b] = Load(row + kJobs + b * kLanes);
    }
    for (int w = 0; w < kWeights; ++w) {
      const float g_re = re[w][t], g_im = im[w][t];
      for (int b = 0; b < kBlocks; ++b) {
        acc[w][b][0] += g_re * cs[b];
        acc[w][b][1] += g_im * cs[b];
        acc[w][b][2] += g_re * sn[b];
        acc[w][b][3] += g_im * sn[b];
      }
    }
  }
  for (int w = 0; w < kWeights; ++w) {
    for (int b = 0; b < kBlocks; ++b) {
      for (int q = 0; q < 4; ++q) Store(acc_mem + (w * 4 + q) * kJobs + b * kLanes, acc[w][b][q]);
    }
  }
}

// The last n_rest (< kWeights) weight sets of a chunk.
template <int kBlocks, int kWeights>
inline void SweepRest(int n_rest, const float* trig, int n_t, const float* const* w_re, const float* const* w_im,
                      int t0, float* acc_mem) {
  if constexpr (kWeights > 0) {
    if (n_rest == kWeights) {
      SweepChunk<kBlocks, kWeights>(trig, n_t, w_re, w_im, t0, acc_mem);
    } else {
      SweepRest<kBlocks, kWeights - 1>(n_rest, trig, n_t, w_re, w_im, t0, acc_mem);
    }
  }
}

// The part MultiPass and NearFieldPass share: per chunk of packets, fill_trig(t0, n_t, trig) writes the
// cos/sin of each job's phase (kJobs cos, then kJobs sin, per packet); every weight sweeps the chunk from
// registers; the per-job sums are added to sums[w] + q * plane + j at the end.
template <int kBlocks, typename FillTrig>
void SweepPackets(int n_packets, int n_weights, const float* const* w_re, const float* const* w_im, float* scratch,
                  float* const* sums, long plane, int j, FillTrig fill_trig) {
  constexpr int kJobs = kBlocks * kLanes;
  float* const acc = scratch;
  for (int i = 0; i < n_weights * 4 * kJobs; ++i) acc[i] = 0.0f;
  alignas(64) float trig[kChunkPackets * 2 * kJobs];
  for (int t0 = 0; t0 < n_packets; t0 += kChunkPackets) {
    const int n_t = n_packets - t0 < kChunkPackets ? n_packets - t0 : kChunkPackets;
    fill_trig(t0, n_t, trig);
    int w = 0;
    for (; w + kMultiWeights <= n_weights; w += kMultiWeights) {
      SweepChunk<kBlocks, kMultiWeights>(trig, n_t, w_re + w, w_im + w, t0, acc + w * 4 * kJobs);
    }
    SweepRest<kBlocks, kMultiWeights - 1>(n_weights - w, trig, n_t, w_re + w, w_im + w, t0, acc + w * 4 * kJobs);
  }
  for (int w = 0; w < n_weights; ++w) {
    for (int q = 0; q < 4; ++q) {
      for (int b = 0; b < kBlocks; ++b) {
        float* out = sums[w] + q * plane + j + b * kLanes;
        Store(out, Load(out) + Load(acc + (w * 4 + q) * kJobs + b * kLanes));
      }
    }
  }
}

template <int kBlocks>
void MultiPass(const MultiRowArgs& p, int j) {
  constexpr int kJobs = kBlocks * kLanes;
  Vf coef_a[kBlocks], coef_b[kBlocks];
  for (int b = 0; b < kBlocks; ++b) {
    coef_a[b] = 2.0f * Load(p.coef_a + j + b * kLanes);  // exact: a power of two
    coef_b[b] = 2.0f * Load(p.coef_b + j + b * kLanes);
  }
  SweepPackets<kBlocks>(p.n_packets, p.n_weights, p.w_re, p.w_im, p.scratch, p.sums, p.n_phi_padded, j,
                        [&](int t0, int n_t, float* trig) {
                          for (int t = 0; t < n_t; ++t) {
                            const float x = p.x_turns[t0 + t], y = p.y_turns[t0 + t];
                            for (int b = 0; b < kBlocks; ++b) {
                              Vf sn, cs;
                              SinCosHalfTurns(x * coef_a[b] + y * coef_b[b], sn, cs);  // as in RowBlocks
                              Store(trig + t * 2 * kJobs + b * kLanes, cs);
                              Store(trig + t * 2 * kJobs + kJobs + b * kLanes, sn);
                            }
                          }
                        });
}

void RowMulti(const MultiRowArgs& p) {
  int j = 0;
  for (; j + kMultiBlocks * kLanes <= p.n_phi_padded; j += kMultiBlocks * kLanes) MultiPass<kMultiBlocks>(p, j);
  for (; j < p.n_phi_padded; j += kLanes) MultiPass<1>(p, j);
}

// row_ladder (LadderRowArgs). Per pass of kBlocks lane blocks and chunk of packets: the unit step
// e^{j2πδ_t} and its square go to small buffers (L1); then channel by channel each packet's phasor
// is set (an anchor: its own sin/cos) or rotated in place by the channel's step, and summed into the
// channel's accumulators, held in registers for the chunk.
#ifndef WSR_FAST_AOA_LADDER_BLOCKS
#define WSR_FAST_AOA_LADDER_BLOCKS 1
#endif
constexpr int kLadderBlocks = WSR_FAST_AOA_LADDER_BLOCKS;
static_assert(kLadderBlocks * kLanes <= kMaxPassJobs, "LadderRowArgs::scratch holds kMaxPassJobs per plane");

// phasor: per packet kJobs cos then kJobs sin, rotated in place by 'step' (same layout: the unit
// step or its square; kStep's sign conjugates it). With two sets (8 accumulators per block) on 16
// registers this is a loop of its own before SweepChunk: fused, GCC spilled an accumulator on AVX2
// (a store-to-load chain per packet; before the unrolling below: 148 ms split, 183 ms fused).
template <int kBlocks, int kStep>
inline void LadderRotate(float* phasor, const float* step, int n_t) {
  constexpr int kJobs = kBlocks * kLanes;
#pragma GCC unroll 4  // measured: 137 → 119 ms CPU for the 30-channel AVX2 benchmark (loop overhead)
  for (int t = 0; t < n_t; ++t) {
    float* row = phasor + t * 2 * kJobs;
    const float* w = step + t * 2 * kJobs;
    for (int b = 0; b < kBlocks; ++b) {
      const Vf cs = Load(row + b * kLanes), sn = Load(row + kJobs + b * kLanes);
      const Vf w_cs = Load(w + b * kLanes);
      const Vf w_sn = kStep > 0 ? Load(w + kJobs + b * kLanes) : -Load(w + kJobs + b * kLanes);
      Store(row + b * kLanes, cs * w_cs - sn * w_sn);
      Store(row + kJobs + b * kLanes, sn * w_cs + cs * w_sn);
    }
  }
}

// LadderRotate and SweepChunk in one loop (the rotated phasor goes straight to the sums): where the
// accumulators leave registers to spare (one set, or AVX-512's 32 registers).
template <int kBlocks, int kSets, int kStep>
inline void LadderSweepFused(float* phasor, const float* step, int n_t, const float* const* w_re,
                             const float* const* w_im, int t0, float* acc_mem) {
  constexpr int kJobs = kBlocks * kLanes;
  Vf acc[kSets][kBlocks][4];
  const float* re[kSets];
  const float* im[kSets];
  for (int w = 0; w < kSets; ++w) {
    re[w] = w_re[w] + t0;
    im[w] = w_im[w] + t0;
    for (int b = 0; b < kBlocks; ++b) {
      for (int q = 0; q < 4; ++q) acc[w][b][q] = Load(acc_mem + (w * 4 + q) * kJobs + b * kLanes);
    }
  }
#pragma GCC unroll 2  // measured: 3–8 % faster on AVX-512
  for (int t = 0; t < n_t; ++t) {
    float* row = phasor + t * 2 * kJobs;
    const float* wt = step + t * 2 * kJobs;
    Vf cs[kBlocks], sn[kBlocks];
    for (int b = 0; b < kBlocks; ++b) {
      const Vf c0 = Load(row + b * kLanes), s0 = Load(row + kJobs + b * kLanes);
      const Vf w_cs = Load(wt + b * kLanes);
      const Vf w_sn = kStep > 0 ? Load(wt + kJobs + b * kLanes) : -Load(wt + kJobs + b * kLanes);
      cs[b] = c0 * w_cs - s0 * w_sn;
      sn[b] = s0 * w_cs + c0 * w_sn;
      Store(row + b * kLanes, cs[b]);
      Store(row + kJobs + b * kLanes, sn[b]);
    }
    for (int w = 0; w < kSets; ++w) {
      const float g_re = re[w][t], g_im = im[w][t];
      for (int b = 0; b < kBlocks; ++b) {
        acc[w][b][0] += g_re * cs[b];
        acc[w][b][1] += g_im * cs[b];
        acc[w][b][2] += g_re * sn[b];
        acc[w][b][3] += g_im * sn[b];
      }
    }
  }
  for (int w = 0; w < kSets; ++w) {
    for (int b = 0; b < kBlocks; ++b) {
      for (int q = 0; q < 4; ++q) Store(acc_mem + (w * 4 + q) * kJobs + b * kLanes, acc[w][b][q]);
    }
  }
}

// One channel of a chunk: rotate by the step (none for an anchor), then sum.
template <int kBlocks, int kSets, int kStep>
inline void LadderChannel(float* phasor, const float* step, int n_t, const float* const* w_re, const float* const* w_im,
                          int t0, float* acc_mem) {
  if (kStep == 0) {
    SweepChunk<kBlocks, kSets>(phasor, n_t, w_re, w_im, t0, acc_mem);
  } else if (kSets * kBlocks == 1 || kLanes == 16) {
    LadderSweepFused<kBlocks, kSets, kStep>(phasor, step, n_t, w_re, w_im, t0, acc_mem);
  } else {
    LadderRotate<kBlocks, kStep>(phasor, step, n_t);
    SweepChunk<kBlocks, kSets>(phasor, n_t, w_re, w_im, t0, acc_mem);
  }
}

template <int kBlocks, int kSets>
void LadderPass(const LadderRowArgs& p, int j) {
  constexpr int kJobs = kBlocks * kLanes;
  Vf coef_a[kBlocks], coef_b[kBlocks];
  for (int b = 0; b < kBlocks; ++b) {
    coef_a[b] = 2.0f * Load(p.coef_a + j + b * kLanes);  // exact: a power of two
    coef_b[b] = 2.0f * Load(p.coef_b + j + b * kLanes);
  }
  const int n_sets = p.n_channels * kSets;
  float* const acc = p.scratch;
  for (int i = 0; i < n_sets * 4 * kJobs; ++i) acc[i] = 0.0f;
  alignas(64) float phasor[kChunkPackets * 2 * kJobs];
  alignas(64) float step1[kChunkPackets * 2 * kJobs];
  alignas(64) float step2[kChunkPackets * 2 * kJobs];
  for (int t0 = 0; t0 < p.n_packets; t0 += kChunkPackets) {
    const int n_t = p.n_packets - t0 < kChunkPackets ? p.n_packets - t0 : kChunkPackets;
    for (int t = 0; t < n_t; ++t) {
      const float dx = p.dx_turns[t0 + t], dy = p.dy_turns[t0 + t];
      for (int b = 0; b < kBlocks; ++b) {
        Vf w_sn, w_cs;
        SinCosHalfTurnsFine(dx * coef_a[b] + dy * coef_b[b], w_sn, w_cs);
        // The fine polynomials' modulus is 1 within ~5e-8 (cos(0) = 1 − 4.7e-8): one Newton step towards
        // 1/|w| leaves ~1 float rounding, so that the modulus does not drift over the rotations.
        const Vf n2 = w_cs * w_cs + w_sn * w_sn;
        const Vf k = 1.5f - 0.5f * n2;
        w_cs *= k;
        w_sn *= k;
        Store(step1 + t * 2 * kJobs + b * kLanes, w_cs);
        Store(step1 + t * 2 * kJobs + kJobs + b * kLanes, w_sn);
        Store(step2 + t * 2 * kJobs + b * kLanes, w_cs * w_cs - w_sn * w_sn);
        Store(step2 + t * 2 * kJobs + kJobs + b * kLanes, 2.0f * w_cs * w_sn);
      }
    }
    for (int c = 0; c < p.n_channels; ++c) {
      const float* const* w_re = p.w_re + c * kSets;
      const float* const* w_im = p.w_im + c * kSets;
      float* a = acc + c * kSets * 4 * kJobs;
      const int step = c == 0 ? 0 : p.steps[c];
      if (step == 0) {  // an anchor: the channel's own phase, as in RowBlocks
        const float* xs = p.x_turns[c] + t0;
        const float* ys = p.y_turns[c] + t0;
        for (int t = 0; t < n_t; ++t) {
          for (int b = 0; b < kBlocks; ++b) {
            Vf sn, cs;
            SinCosHalfTurns(xs[t] * coef_a[b] + ys[t] * coef_b[b], sn, cs);
            Store(phasor + t * 2 * kJobs + b * kLanes, cs);
            Store(phasor + t * 2 * kJobs + kJobs + b * kLanes, sn);
          }
        }
      }
      switch (step) {
        case 0:
          LadderChannel<kBlocks, kSets, 0>(phasor, step1, n_t, w_re, w_im, t0, a);
          break;
        case 1:
          LadderChannel<kBlocks, kSets, 1>(phasor, step1, n_t, w_re, w_im, t0, a);
          break;
        case -1:
          LadderChannel<kBlocks, kSets, -1>(phasor, step1, n_t, w_re, w_im, t0, a);
          break;
        case 2:
          LadderChannel<kBlocks, kSets, 2>(phasor, step2, n_t, w_re, w_im, t0, a);
          break;
        default:  // −2 (the driver builds no other step)
          LadderChannel<kBlocks, kSets, -2>(phasor, step2, n_t, w_re, w_im, t0, a);
          break;
      }
    }
  }
  for (int w = 0; w < n_sets; ++w) {
    for (int q = 0; q < 4; ++q) {
      for (int b = 0; b < kBlocks; ++b) {
        float* out = p.sums[w] + q * static_cast<long>(p.n_phi_padded) + j + b * kLanes;
        Store(out, Load(out) + Load(acc + (w * 4 + q) * kJobs + b * kLanes));
      }
    }
  }
}

template <int kSets>
void RowLadderImpl(const LadderRowArgs& p) {
  int j = 0;
  for (; j + kLadderBlocks * kLanes <= p.n_phi_padded; j += kLadderBlocks * kLanes)
    LadderPass<kLadderBlocks, kSets>(p, j);
  for (; j < p.n_phi_padded; j += kLanes) LadderPass<1, kSets>(p, j);
}

void RowLadder(const LadderRowArgs& p) {
  if (p.sets_per_channel == 2) {
    RowLadderImpl<2>(p);
  } else {
    RowLadderImpl<1>(p);
  }
}

// IEEE square root per lane (the vector extensions have none).
inline Vf Sqrt(Vf v) {
#if WSR_FAST_AOA_LANES == 16 && defined(__AVX512F__)
  return (Vf)_mm512_mask_sqrt_ps((__m512)v, (__mmask16)0xFFFF, (__m512)v);  // no undefined source (GCC 12 warns)
#elif WSR_FAST_AOA_LANES == 8 && defined(__AVX__)
  return (Vf)_mm256_sqrt_ps((__m256)v);
#elif WSR_FAST_AOA_LANES == 4 && defined(__SSE2__)
  return (Vf)_mm_sqrt_ps((__m128)v);
#elif WSR_FAST_AOA_LANES == 4 && defined(__ARM_NEON) && defined(__aarch64__)
  return (Vf)vsqrtq_f32((float32x4_t)v);
#else
  for (int l = 0; l < kLanes; ++l) v[l] = __builtin_sqrtf(v[l]);
  return v;
#endif
}

// near_field: MultiPass with the spherical-wave phase of each job (NearFieldArgs).
template <int kBlocks>
void NearFieldPass(const NearFieldArgs& p, int j) {
  constexpr int kJobs = kBlocks * kLanes;
  Vf ux[kBlocks], uy[kBlocks], uz[kBlocks], s[kBlocks], s2[kBlocks];
  for (int b = 0; b < kBlocks; ++b) {
    ux[b] = Load(p.ux + j + b * kLanes);
    uy[b] = Load(p.uy + j + b * kLanes);
    uz[b] = Load(p.uz + j + b * kLanes);
    s[b] = Load(p.inverse_range + j + b * kLanes);
    s2[b] = s[b] * s[b];
  }
  SweepPackets<kBlocks>(p.n_packets, p.n_weights, p.w_re, p.w_im, p.scratch, p.sums, p.n_jobs_padded, j,
                        [&](int t0, int n_t, float* trig) {
                          for (int t = 0; t < n_t; ++t) {
                            const float x = p.x_turns[t0 + t], y = p.y_turns[t0 + t], z = p.z_turns[t0 + t];
                            const float xx = p.norm2_turns[t0 + t];
                            for (int b = 0; b < kBlocks; ++b) {
                              const Vf dot = x * ux[b] + y * uy[b] + z * uz[b];
                              const Vf den = Sqrt(1.0f - 2.0f * s[b] * dot + s2[b] * xx) + 1.0f;
                              const Vf half_turns = 2.0f * (2.0f * dot - s[b] * xx) / den;
                              Vf sn, cs;
                              SinCosHalfTurns(half_turns, sn, cs);
                              Store(trig + t * 2 * kJobs + b * kLanes, cs);
                              Store(trig + t * 2 * kJobs + kJobs + b * kLanes, sn);
                            }
                          }
                        });
}

void NearField(const NearFieldArgs& p) {
  int j = 0;
  for (; j + kMultiBlocks * kLanes <= p.n_jobs_padded; j += kMultiBlocks * kLanes) NearFieldPass<kMultiBlocks>(p, j);
  for (; j < p.n_jobs_padded; j += kLanes) NearFieldPass<1>(p, j);
}

void ZFactor(const ZFactorArgs& p) {
  const Vf c = Splat(p.c);
  for (int t = 0; t < p.n_packets_padded; t += kLanes) {
    Vf sn, cs;
    SinCos2PiFine(Load(p.z_turns + t) * c, sn, cs);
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
}  // namespace wsr::aoa::kernels
