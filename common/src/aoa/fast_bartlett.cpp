// The fast Bartlett driver: grid symmetries, packet packing, kernel dispatch and threads. The
// per-ISA kernels are in fast_bartlett_{portable,avx2,avx512}.cpp (see fast_bartlett_kernel.hpp).
#include "wsr/aoa/fast_bartlett.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>
#include <thread>

#include "fast_bartlett_kernel.hpp"
#include "wsr/aoa/near_field.hpp"
#include "wsr/core/angles.hpp"

namespace wsr::aoa {
namespace {

using kernels::KernelTable;
using kernels::kPacketPad;

// Two grid angles are the same direction when they agree to this many degrees (the direct sum's
// trigonometry then differs by < 1e-11).
constexpr double kAngleTolDeg = 1e-9;

template <typename T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <typename U>
  AlignedAllocator(const AlignedAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64))); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(64)); }
  bool operator==(const AlignedAllocator&) const { return true; }
  bool operator!=(const AlignedAllocator&) const { return false; }
};
using FloatBuffer = std::vector<float, AlignedAllocator<float>>;

// ---------------------------------------------------------------------------------------------
// Kernel selection.

bool CpuHasAvx2() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

bool CpuHasAvx512() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  return __builtin_cpu_supports("avx512f");
#else
  return false;
#endif
}

// Null when 'name' is not compiled in or this CPU cannot run it. The CPU is checked before the
// ISA-specific file is entered at all.
const KernelTable* KernelsByName(const std::string& name) {
  if (name == "portable") return kernels::PortableKernels();
  if (name == "avx2") return CpuHasAvx2() ? kernels::Avx2Kernels() : nullptr;
  if (name == "avx512") return CpuHasAvx512() ? kernels::Avx512Kernels() : nullptr;
  return nullptr;
}

const KernelTable* BestKernels() {
  for (const char* name : {"avx512", "avx2"}) {
    if (const KernelTable* k = KernelsByName(name)) return k;
  }
  return kernels::PortableKernels();
}

// "auto": WSR_AOA_ISA when it names a kernel runnable here, else the fastest one.
const KernelTable* AutoKernels() {
  static const KernelTable* const chosen = [] {
    const char* env = std::getenv("WSR_AOA_ISA");
    if (env != nullptr && *env != '\0') {
      if (const KernelTable* k = KernelsByName(env)) return k;
    }
    return BestKernels();
  }();
  return chosen;
}

const KernelTable* ResolveKernels(const std::string& isa) {
  if (isa.empty() || isa == "auto") return AutoKernels();
  const KernelTable* k = KernelsByName(isa);
  if (k == nullptr) {
    throw std::invalid_argument("fast AOA kernel '" + isa +
                                "' is unknown or not runnable on this CPU (use auto|portable|avx2|avx512)");
  }
  return k;
}

// ---------------------------------------------------------------------------------------------
// The plan: which cells share trigonometry.

int PadCount(std::size_t n) { return static_cast<int>((n + kPacketPad - 1) / kPacketPad * kPacketPad); }

struct PolarRow {
  int k = 0;
  int mirror = -1;  // the row of 180° − θ_k, or −1
  double sin_theta = 1.0;
  double cos_theta = 0.0;
};

struct Plan {
  AngleGrid grid;  // the output grid
  bool planar = false;
  double z_sign = 1.0;
  // Azimuth jobs: cell 'phi_first' uses φ, 'phi_second' (or −1) is φ + 180°.
  std::vector<int> phi_first, phi_second;
  std::vector<double> cos_phi, sin_phi;
  std::vector<PolarRow> rows;
  int n_phi() const { return static_cast<int>(phi_first.size()); }
  int n_phi_padded() const { return PadCount(phi_first.size()); }
};

// Index j ≠ i with angle(j) ≡ angle(i) + shift (mod 360), or −1.
template <typename AngleFn>
int FindPartner(int i, int n, double first_deg, double step_deg, double target_deg, AngleFn angle, bool modulo_360) {
  if (!(step_deg > 0.0) || !std::isfinite(step_deg)) return -1;
  for (int wrap = -2; wrap <= 2; ++wrap) {
    if (!modulo_360 && wrap != 0) continue;
    const double target = target_deg + 360.0 * wrap;
    const long j = std::lround((target - first_deg) / step_deg);
    if (j < 0 || j >= n || j == i) continue;
    if (std::abs(angle(static_cast<int>(j)) - target) <= kAngleTolDeg) return static_cast<int>(j);
  }
  return -1;
}

Plan BuildPlan(const AngleGrid& input_grid, const ProfileOptions& options) {
  Plan plan;
  plan.planar = options.dimension == ProfileDimension::kPlanar;
  plan.grid = ProfileGrid(input_grid, options.dimension);
  plan.z_sign = options.z_sign;
  const AngleGrid& g = plan.grid;

  std::vector<char> taken(static_cast<std::size_t>(g.n_azimuth), 0);
  const auto az = [&g](int i) { return g.AzimuthDeg(i); };
  for (int i = 0; i < g.n_azimuth; ++i) {
    if (taken[i]) continue;
    taken[i] = 1;
    int partner = FindPartner(i, g.n_azimuth, g.AzimuthDeg(0), g.AzimuthStepDeg(), g.AzimuthDeg(i) + 180.0, az, true);
    if (partner >= 0 && taken[partner]) partner = -1;
    if (partner >= 0) taken[partner] = 1;
    const double phi = DegToRad(g.AzimuthDeg(i));
    plan.phi_first.push_back(i);
    plan.phi_second.push_back(partner);
    plan.cos_phi.push_back(std::cos(phi));
    plan.sin_phi.push_back(std::sin(phi));
  }

  if (plan.planar) {
    plan.rows.push_back(PolarRow{0, -1, 1.0, 0.0});  // exactly as the direct sum: u = (cosφ, sinφ, 0)
    return plan;
  }
  std::vector<char> row_taken(static_cast<std::size_t>(g.n_polar), 0);
  const auto pol = [&g](int k) { return g.PolarDeg(k); };
  for (int k = 0; k < g.n_polar; ++k) {
    if (row_taken[k]) continue;
    row_taken[k] = 1;
    int mirror = FindPartner(k, g.n_polar, g.PolarDeg(0), g.PolarStepDeg(), 180.0 - g.PolarDeg(k), pol, false);
    if (mirror >= 0 && row_taken[mirror]) mirror = -1;
    if (mirror >= 0) row_taken[mirror] = 1;
    const double theta = DegToRad(g.PolarDeg(k));
    plan.rows.push_back(PolarRow{k, mirror, std::sin(theta), std::cos(theta)});
  }
  // Rows with a mirror cost more: schedule them first so that the dynamic split ends evenly.
  std::stable_sort(plan.rows.begin(), plan.rows.end(),
                   [](const PolarRow& a, const PolarRow& b) { return (a.mirror >= 0) > (b.mirror >= 0); });
  return plan;
}

// ---------------------------------------------------------------------------------------------
// Packets in kernel form: phases in turns about an origin, channel values scaled to a maximum
// modulus of 1 (the scale is restored in double when squaring).

// A group is planar when every |z| turn is at most this. Rotating a constant antenna offset about z
// leaves ~1e-16 turns of rounding in the heights of a floor robot's trajectory (wsr eval with odom);
// a real height difference of 1 nm is 4e-8 turns. Treating such z as 0 changes each g_t by less
// than 2π·1e-12 relative, far below float32 resolution (6e-8): g is in practice the same float.
constexpr float kPlanarMaxZTurns = 1e-12f;

// Consecutive channels [begin, end) whose wavenumbers are bitwise equal: they share one packed
// geometry (identical x/y/z turns), so one sin/cos of each phase serves all of them (row_multi).
struct ChannelGroup {
  int begin = 0;
  int end = 0;
  // Every z turn is 0 (or rounding noise, set to 0): the z-factor is then the same for every row,
  // g_mirror == g bitwise (its sine is ±0), and the mirror row's sums equal the row's own, so they
  // are not computed.
  bool planar = false;
  int size() const { return end - begin; }
};

std::vector<ChannelGroup> GroupChannels(const std::vector<double>& kappas) {
  std::vector<ChannelGroup> groups;
  for (int c = 0; c < static_cast<int>(kappas.size()); ++c) {
    if (!groups.empty() && std::memcmp(&kappas[c], &kappas[groups.back().begin], sizeof(double)) == 0) {
      groups.back().end = c + 1;
    } else {
      groups.push_back(ChannelGroup{c, c + 1, false});
    }
  }
  return groups;
}

// A ladder: consecutive groups of one channel (distinct κ), all planar or all not, whose
// wavenumbers step by one or two units Δκ: κ_k = κ_a + m_k·Δκ, m_k − m_{k−1} ∈ {±1, ±2} (the Intel 5300
// table: indices −28, −26, …, −2, −1, 1, …, 27, 28 at 312.5 kHz). Channel k's phasor is its
// predecessor's rotated by the step's phasor W = e^{−jΔκ d_t·u} or W² (row_ladder), so each packet
// and cell costs two sin/cos (the first channel's and W) instead of one per channel. A channel
// whose step is not ±1, ±2 units, or every kLadderAnchorEvery-th one, is an anchor: its own sin/cos.
//
// Error (float, u = 2⁻²⁴ ≈ 6·10⁻⁸). An anchor's phasor is 'row''s: |P − e^{jα}| ≤ e_p = 7.9·10⁻⁶ (the
// hot loops' short polynomials) for the float phase α. W comes from the fine polynomials (phase error
// ≤ 5.4·10⁻⁸: its error is multiplied by every rotation), then one Newton step scales it to modulus 1
// within ~2u: |W − e^{jδ}| ≤ e_w = 1.8·10⁻⁷ for the float step phase δ; the square W·W adds 2e_w and its own rounding
// (≤ 2.3u): e_w2 = 5·10⁻⁷. A rotation P·W
// (|P| ≈ 1; per component a product and an FMA) rounds by ≤ 2√2·u = 1.7·10⁻⁷. So n rotations after
// the anchor, |P_n − e^{j(α + m_n δ)}| ≤ ε_n = e_p + n·6.7·10⁻⁷; kLadderAnchorEvery = 32 keeps n ≤ 31,
// ε ≤ 2.9·10⁻⁵ (the 5300 table: one ladder, n ≤ 29, no anchor but the first). The rounding of the
// float phases (≈ 3u·|m δ| for the offset, as for any channel's own phase) is the engine's usual
// float error and not counted here. Each channel's sum F = Σ g_t P_t then moves by ≤ ε·Σ|g_t|, its
// power by ≤ 2ε|F|Σ|g| + (εΣ|g|)² ≤ (2ε + ε²)·(Σ|g|)²: for channel values of modulus ≤ 1 (scaled so)
// and a plane wave (max |F| = Σ|g|) within 5.8·10⁻⁵ of that channel's maximum power; for a product of
// K channels the relative errors add, K·5.8·10⁻⁵. Measured: ≈ 10⁻⁶ (fast_bartlett_test, wsr bench),
// the size of the engine's error without ladders. The κ model itself: a channel joins only if
// |κ_k − κ_a − m_k·Δκ| ≤ 10⁻¹²·|κ_k|, a phase error ≤ 10⁻¹²·2π·128 rad in the fast range.
constexpr int kLadderMinChannels = 3;   // two channels cost two sin/cos either way
constexpr int kLadderAnchorEvery = 32;  // the bound above: at most 31 rotations since the last anchor
constexpr double kLadderKappaRelTol = 1e-12;

struct Ladder {
  int first_group = 0;
  int n_channels = 0;      // groups first_group … first_group + n_channels − 1, one channel each
  double delta_kappa = 0;  // Δκ, rad/m
  std::vector<int> steps;  // per channel: m_k − m_{k−1} ∈ {±1, ±2}, or 0 for an anchor (k = 0 always)
};

std::vector<Ladder> FindLadders(const std::vector<ChannelGroup>& groups, const std::vector<double>& kappas) {
  std::vector<Ladder> ladders;
  const int n = static_cast<int>(groups.size());
  const auto kappa = [&](int g) { return kappas[groups[g].begin]; };
  for (int i = 0; i < n;) {
    int e = i;
    while (e < n && groups[e].size() == 1 && groups[e].planar == groups[i].planar) ++e;
    if (e - i < kLadderMinChannels) {
      i = std::max(e, i + 1);
      continue;
    }
    double unit = std::numeric_limits<double>::infinity();  // the run's smallest step
    for (int g = i + 1; g < e; ++g) unit = std::min(unit, std::abs(kappa(g) - kappa(g - 1)));
    if (!(unit > 0.0) || !std::isfinite(unit)) {
      i = e;
      continue;
    }
    Ladder ladder{i, 1, unit, {0}};
    int anchor = i;
    long m = 0;  // units since the anchor
    for (int g = i + 1; g < e; ++g) {
      const double ratio = (kappa(g) - kappa(g - 1)) / unit;
      const long d = std::abs(ratio) < 2.5 ? std::lround(ratio) : 0;  // lround only in range
      const bool fits = d != 0 && std::abs(kappa(g) - (kappa(anchor) + static_cast<double>(m + d) * unit)) <=
                                      kLadderKappaRelTol * std::abs(kappa(g));
      if (fits && g - anchor < kLadderAnchorEvery) {
        m += d;
        ladder.steps.push_back(static_cast<int>(d));
      } else {
        anchor = g;
        m = 0;
        ladder.steps.push_back(0);
      }
      ++ladder.n_channels;
    }
    // Each rotation saves a sin/cos, the step costs one.
    if (std::count_if(ladder.steps.begin(), ladder.steps.end(), [](int d) { return d != 0; }) >= 2) {
      ladders.push_back(std::move(ladder));
    }
    i = e;
  }
  return ladders;
}

struct PackedPackets {
  int n = 0;
  int n_padded = 0;
  int n_channels = 0;
  std::vector<ChannelGroup> groups;
  FloatBuffer x, y, z;              // [group · n_padded + t]
  FloatBuffer h_re, h_im;           // [channel · n_padded + t]
  std::vector<double> power_scale;  // per channel: (max |h|)²
  // Spatial mode, planar groups: h_re/h_im already hold g = h·e^{−j2π·0} as the z-factor kernel
  // computes it (so every row reads the same g without recomputing it).
  bool planar_groups_weighted = false;

  const float* At(const FloatBuffer& b, int i) const { return b.data() + static_cast<std::size_t>(i) * n_padded; }
  float* At(FloatBuffer& b, int i) { return b.data() + static_cast<std::size_t>(i) * n_padded; }
};

// max over t of std::abs(value(t)), bitwise, with std::abs (hypot, the costly part of packing) only
// where |h|² is within rounding of the largest: |h|² in double is off by < 2⁻⁵¹ relative and hypot
// by < 1 ulp, so a value whose |h|² is below (1 − 1e-9) of the largest cannot have the largest |h|.
template <typename ValueFn>
double MaxAbs(std::size_t begin, std::size_t end, ValueFn value) {
  double max_norm = 0.0;
  for (std::size_t t = begin; t < end; ++t) {
    const std::complex<double> h = value(t);
    max_norm = std::max(max_norm, h.real() * h.real() + h.imag() * h.imag());  // std::norm may call abs
  }
  // Underflow or overflow of |h|²: every value is a candidate.
  const double floor = std::isnormal(max_norm) && max_norm < 1e300 ? max_norm * (1.0 - 1e-9) : -1.0;
  double max_abs = 0.0;
  for (std::size_t t = begin; t < end; ++t) {
    const std::complex<double> h = value(t);
    if (h.real() * h.real() + h.imag() * h.imag() >= floor) max_abs = std::max(max_abs, std::abs(h));
  }
  return max_abs;
}

// 'value(c, t)' is channel c's value of packet t.
template <typename ValueFn>
PackedPackets Pack(const std::vector<Eigen::Vector3d>& d, std::size_t begin, std::size_t end,
                   const std::vector<double>& kappas, const Eigen::Vector3d& origin, bool normalize, ValueFn value) {
  PackedPackets p;
  p.n = static_cast<int>(end - begin);
  p.n_padded = PadCount(end - begin);
  p.n_channels = static_cast<int>(kappas.size());
  p.groups = GroupChannels(kappas);
  const std::size_t geometry_size = static_cast<std::size_t>(p.n_padded) * p.groups.size();
  for (FloatBuffer* b : {&p.x, &p.y, &p.z}) b->assign(geometry_size, 0.0f);
  const std::size_t value_size = static_cast<std::size_t>(p.n_padded) * p.n_channels;
  for (FloatBuffer* b : {&p.h_re, &p.h_im}) b->assign(value_size, 0.0f);
  for (std::size_t i = 0; i < p.groups.size(); ++i) {
    const double turns_per_m = kappas[p.groups[i].begin] / (2.0 * kPi);
    float* x = p.At(p.x, static_cast<int>(i));
    float* y = p.At(p.y, static_cast<int>(i));
    float* z = p.At(p.z, static_cast<int>(i));
    for (std::size_t t = begin; t < end; ++t) {
      const Eigen::Vector3d r = d[t] - origin;
      x[t - begin] = static_cast<float>(turns_per_m * r.x());
      y[t - begin] = static_cast<float>(turns_per_m * r.y());
      z[t - begin] = static_cast<float>(turns_per_m * r.z());
    }
    // Heights at rounding-noise level are a planar aperture: set to 0, so that g_mirror == g exactly.
    p.groups[i].planar = std::all_of(z, z + p.n, [](float v) { return std::abs(v) <= kPlanarMaxZTurns; });
    if (p.groups[i].planar) std::fill_n(z, p.n, 0.0f);
  }
  p.power_scale.assign(kappas.size(), 0.0);
  for (int c = 0; c < p.n_channels; ++c) {
    const double max_abs = normalize ? MaxAbs(begin, end, [&](std::size_t t) { return value(c, t); }) : 1.0;
    const double inv = max_abs > 0.0 ? 1.0 / max_abs : 0.0;
    p.power_scale[c] = max_abs * max_abs;
    float* h_re = p.At(p.h_re, c);
    float* h_im = p.At(p.h_im, c);
    for (std::size_t t = begin; t < end; ++t) {
      const std::complex<double> h = value(c, t) * inv;
      h_re[t - begin] = static_cast<float>(h.real());
      h_im[t - begin] = static_cast<float>(h.imag());
    }
  }
  return p;
}

// Spatial mode: the planar groups' z-factor, once instead of per row (in place: the kernel reads
// h before it writes g). With z = 0 its phase is ±0 whatever the row, so this is bitwise the g
// every row would compute.
void WeightPlanarGroups(const Plan& plan, const KernelTable& kernels, PackedPackets& packets) {
  if (plan.planar) return;
  for (std::size_t i = 0; i < packets.groups.size(); ++i) {
    const ChannelGroup& group = packets.groups[i];
    if (!group.planar) continue;
    for (int c = group.begin; c < group.end; ++c) {
      kernels::ZFactorArgs z;
      z.n_packets_padded = packets.n_padded;
      z.z_turns = packets.At(packets.z, static_cast<int>(i));
      z.c = 1.0f;
      z.h_re = z.g_re = packets.At(packets.h_re, c);
      z.h_im = z.g_im = packets.At(packets.h_im, c);
      kernels.z_factor(z);
    }
  }
  packets.planar_groups_weighted = true;
}

// A row's combined powers before they go to the profile (CombineRowPowers).
std::size_t RowPowersSize(const Plan& plan) { return static_cast<std::size_t>(4) * plan.n_phi(); }

struct Workspace {
  // Per channel of the current group: [i · n_padded + t].
  FloatBuffer g_re, g_im, gm_re, gm_im;
  FloatBuffer coef_a, coef_b;
  FloatBuffer sums;                // batch: per channel of the group, 8 planes (4 if planar)
  FloatBuffer scratch;             // row_multi's accumulators
  std::vector<double> row_powers;  // batch: CombineRowPowers
  std::vector<const float*> w_re, w_im;
  std::vector<float*> w_sums;
  std::vector<const float*> x_ptrs, y_ptrs;  // a ladder's per-channel geometry
  // The z-factor buffers only for groups that are not planar (fresh pages are expensive). A ladder
  // counts as one group of its channels.
  void Reserve(const Plan& plan, const PackedPackets& packets, const std::vector<Ladder>& ladders = {}) {
    int max_group = 1, max_spatial_group = 0;
    for (const ChannelGroup& g : packets.groups) {
      max_group = std::max(max_group, g.size());
      if (!plan.planar && !g.planar) max_spatial_group = std::max(max_spatial_group, g.size());
    }
    for (const Ladder& l : ladders) {
      max_group = std::max(max_group, l.n_channels);
      if (!plan.planar && !packets.groups[l.first_group].planar) {
        max_spatial_group = std::max(max_spatial_group, l.n_channels);
      }
      x_ptrs.resize(std::max<std::size_t>(x_ptrs.size(), l.n_channels));
      y_ptrs.resize(x_ptrs.size());
    }
    const std::size_t g_size = static_cast<std::size_t>(packets.n_padded) * max_spatial_group;
    for (FloatBuffer* b : {&g_re, &g_im, &gm_re, &gm_im}) b->resize(g_size);
    const int n_phi = plan.n_phi_padded();
    coef_a.assign(n_phi, 0.0f);
    coef_b.assign(n_phi, 0.0f);
    scratch.resize(static_cast<std::size_t>(2 * max_group) * 4 * kernels::kMaxPassJobs);
    row_powers.resize(RowPowersSize(plan));
    w_re.resize(2 * max_group);
    w_im.resize(2 * max_group);
    w_sums.resize(2 * max_group);
  }
};

void SetRowCoefficients(const Plan& plan, const PolarRow& row, Workspace& ws) {
  for (int j = 0; j < plan.n_phi(); ++j) {
    ws.coef_a[j] = static_cast<float>(row.sin_theta * plan.cos_phi[j]);
    ws.coef_b[j] = static_cast<float>(row.sin_theta * plan.sin_phi[j]);
  }
}

// Adds the complex sums of 'row' for every channel c of group i to sums_for(c) (kernels::RowArgs
// layout: 4 planes, then the mirror row's 4 when the row has one and 'mirror_planes'; without, the
// caller reads the row's own planes for the mirror, which a planar group allows).
// SetRowCoefficients(row) must have run.
// Appends channel c (of group i) to the kernel's weight sets: g, and g_mirror when 'mirror', with
// its sums (4 planes, the mirror's 4 after them). 'slot' is its place in the z-factor buffers.
void AddChannelWeights(const Plan& plan, const PackedPackets& packets, const KernelTable& kernels, const PolarRow& row,
                       int i, int c, int slot, bool mirror, float* sums, Workspace& ws, int& n_weights) {
  const ChannelGroup& group = packets.groups[i];
  // 2D: g = h; a planar group in 3D: g was computed once (WeightPlanarGroups) and g_mirror == g.
  const bool g_is_h = plan.planar || (group.planar && packets.planar_groups_weighted);
  const std::size_t plane = plan.n_phi_padded();
  const std::size_t o = static_cast<std::size_t>(slot) * packets.n_padded;
  const float* g_re = packets.At(packets.h_re, c);
  const float* g_im = packets.At(packets.h_im, c);
  const float* gm_re = g_re;
  const float* gm_im = g_im;
  if (!g_is_h) {
    kernels::ZFactorArgs z;
    z.n_packets_padded = packets.n_padded;
    z.z_turns = packets.At(packets.z, i);
    z.c = static_cast<float>(plan.z_sign * row.cos_theta);
    z.h_re = g_re;
    z.h_im = g_im;
    z.g_re = ws.g_re.data() + o;
    z.g_im = ws.g_im.data() + o;
    z.g_mirror_re = mirror ? ws.gm_re.data() + o : nullptr;
    z.g_mirror_im = mirror ? ws.gm_im.data() + o : nullptr;
    kernels.z_factor(z);
    g_re = z.g_re;
    g_im = z.g_im;
    gm_re = z.g_mirror_re;
    gm_im = z.g_mirror_im;
  }
  ws.w_re[n_weights] = g_re;
  ws.w_im[n_weights] = g_im;
  ws.w_sums[n_weights++] = sums;
  if (mirror) {
    ws.w_re[n_weights] = gm_re;
    ws.w_im[n_weights] = gm_im;
    ws.w_sums[n_weights++] = sums + 4 * plane;
  }
}

template <typename SumsFn>
void AccumulateRows(const Plan& plan, const PackedPackets& packets, const KernelTable& kernels, const PolarRow& row,
                    int i, bool mirror_planes, Workspace& ws, SumsFn sums_for) {
  const ChannelGroup& group = packets.groups[i];
  const bool mirror = row.mirror >= 0 && mirror_planes;
  int n_weights = 0;
  for (int c = group.begin; c < group.end; ++c) {
    AddChannelWeights(plan, packets, kernels, row, i, c, c - group.begin, mirror, sums_for(c), ws, n_weights);
  }
  if (group.size() == 1) {
    // Nothing to share: the fused kernel keeps sin/cos in registers.
    kernels::RowArgs a;
    a.n_packets = packets.n;
    a.x_turns = packets.At(packets.x, i);
    a.y_turns = packets.At(packets.y, i);
    a.g_re = ws.w_re[0];
    a.g_im = ws.w_im[0];
    a.g_mirror_re = mirror ? ws.w_re[1] : nullptr;
    a.g_mirror_im = mirror ? ws.w_im[1] : nullptr;
    a.n_phi_padded = plan.n_phi_padded();
    a.coef_a = ws.coef_a.data();
    a.coef_b = ws.coef_b.data();
    a.sums = ws.w_sums[0];
    kernels.row(a);
    return;
  }
  kernels::MultiRowArgs a;
  a.n_packets = packets.n;
  a.x_turns = packets.At(packets.x, i);
  a.y_turns = packets.At(packets.y, i);
  a.n_phi_padded = plan.n_phi_padded();
  a.coef_a = ws.coef_a.data();
  a.coef_b = ws.coef_b.data();
  a.n_weights = n_weights;
  a.w_re = ws.w_re.data();
  a.w_im = ws.w_im.data();
  a.sums = ws.w_sums.data();
  a.scratch = ws.scratch.data();
  kernels.row_multi(a);
}

// AccumulateRows for the channels of a ladder (one per group): row_ladder with the ladder's steps.
template <typename SumsFn>
void AccumulateLadder(const Plan& plan, const PackedPackets& packets, const KernelTable& kernels, const PolarRow& row,
                      const Ladder& ladder, const FloatBuffer& dx, const FloatBuffer& dy, bool mirror_planes,
                      Workspace& ws, SumsFn sums_for) {
  const bool mirror = row.mirror >= 0 && mirror_planes;
  int n_weights = 0;
  for (int k = 0; k < ladder.n_channels; ++k) {
    const int i = ladder.first_group + k;
    const int c = packets.groups[i].begin;
    AddChannelWeights(plan, packets, kernels, row, i, c, k, mirror, sums_for(c), ws, n_weights);
    ws.x_ptrs[k] = packets.At(packets.x, i);
    ws.y_ptrs[k] = packets.At(packets.y, i);
  }
  kernels::LadderRowArgs a;
  a.n_packets = packets.n;
  a.x_turns = ws.x_ptrs.data();
  a.y_turns = ws.y_ptrs.data();
  a.dx_turns = dx.data();
  a.dy_turns = dy.data();
  a.n_phi_padded = plan.n_phi_padded();
  a.coef_a = ws.coef_a.data();
  a.coef_b = ws.coef_b.data();
  a.n_channels = ladder.n_channels;
  a.steps = ladder.steps.data();
  a.sets_per_channel = mirror ? 2 : 1;
  a.w_re = ws.w_re.data();
  a.w_im = ws.w_im.data();
  a.sums = ws.w_sums.data();
  a.scratch = ws.scratch.data();
  kernels.row_ladder(a);
}

enum class CombineMode { kAssign, kSum, kProduct };

template <CombineMode kMode>
inline void Combine(double& cell, double power) {
  if (kMode == CombineMode::kAssign) {
    cell = power;
  } else if (kMode == CombineMode::kSum) {
    cell += power;
  } else {
    cell *= power;
  }
}

// The powers of one row (and its mirror) are combined over the channels in job order, in a row
// buffer [m · 2 + {0: φ_j, 1: φ_j + 180°}] · n_phi + j (contiguous, so the loop vectorizes), and
// written to the profile once (ScatterRowPowers). Per cell the operations and their order are those
// of a direct combination into the profile: the first channel assigns, later ones add or multiply.
template <CombineMode kMode>
void CombineRowPowersImpl(const Plan& plan, const PolarRow& row, const float* sums, const float* mirror_sums,
                          double power_scale, double* row_powers) {
  const std::size_t plane = plan.n_phi_padded();
  const int n_phi = plan.n_phi();
  for (int m = 0; m < (row.mirror >= 0 ? 2 : 1); ++m) {
    const float* c_re = m == 0 ? sums : mirror_sums;
    const float* c_im = c_re + plane;
    const float* s_re = c_im + plane;
    const float* s_im = s_re + plane;
    double* first = row_powers + static_cast<std::size_t>(2 * m) * n_phi;
    double* second = first + n_phi;
    for (int j = 0; j < n_phi; ++j) {
      // Σ g e^{−j2πa} = C − jS at φ, Σ g e^{+j2πa} = C + jS at φ + 180° (unused without a partner).
      const double a = static_cast<double>(c_re[j]) + s_im[j], b = static_cast<double>(c_im[j]) - s_re[j];
      const double c = static_cast<double>(c_re[j]) - s_im[j], d = static_cast<double>(c_im[j]) + s_re[j];
      Combine<kMode>(first[j], (a * a + b * b) * power_scale);
      Combine<kMode>(second[j], (c * c + d * d) * power_scale);
    }
  }
}

// Squares the complex sums of 'row' (layout of AccumulateRows) into the row buffer. 'mirror_own'
// (a planar aperture) reads the row's own planes for its mirror row.
void CombineRowPowers(const Plan& plan, const PolarRow& row, const float* sums, bool mirror_own, double power_scale,
                      ChannelCombine combine, bool first, double* row_powers) {
  const float* mirror_sums = mirror_own ? sums : sums + 4 * static_cast<std::size_t>(plan.n_phi_padded());
  if (first) {
    CombineRowPowersImpl<CombineMode::kAssign>(plan, row, sums, mirror_sums, power_scale, row_powers);
  } else if (combine == ChannelCombine::kSum) {
    CombineRowPowersImpl<CombineMode::kSum>(plan, row, sums, mirror_sums, power_scale, row_powers);
  } else {
    CombineRowPowersImpl<CombineMode::kProduct>(plan, row, sums, mirror_sums, power_scale, row_powers);
  }
}

void ScatterRowPowers(const Plan& plan, const PolarRow& row, const double* row_powers, std::vector<double>& values) {
  const int n_az = plan.grid.n_azimuth;
  const int n_phi = plan.n_phi();
  for (int m = 0; m < (row.mirror >= 0 ? 2 : 1); ++m) {
    double* out = values.data() + static_cast<std::size_t>(m == 0 ? row.k : row.mirror) * n_az;
    const double* first = row_powers + static_cast<std::size_t>(2 * m) * n_phi;
    const double* second = first + n_phi;
    for (int j = 0; j < n_phi; ++j) {
      out[plan.phi_first[j]] = first[j];
      if (plan.phi_second[j] >= 0) out[plan.phi_second[j]] = second[j];
    }
  }
}

// Runs fn(item, worker) for item in [0, n) on up to 'threads' threads (the caller is one of them).
template <typename Fn>
void ParallelFor(int n, int threads, Fn fn) {
  threads = std::max(1, std::min(threads, n));
  if (threads == 1) {
    for (int i = 0; i < n; ++i) fn(i, 0);
    return;
  }
  std::atomic<int> next{0};
  const auto work = [&](int worker) {
    for (int i = next.fetch_add(1); i < n; i = next.fetch_add(1)) fn(i, worker);
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  work(0);
  for (std::thread& t : pool) t.join();
}

int WorkerCount(const ProfileOptions& options, const Plan& plan, int n_packets) {
  // Threads pay off only when a worker gets a useful amount of work (~50 µs).
  const double cells_x_packets = static_cast<double>(plan.grid.Cells()) * n_packets;
  if (cells_x_packets < 2e6) return 1;
  return std::max(1, std::min<int>(options.threads, static_cast<int>(plan.rows.size())));
}

Eigen::Vector3d BoxCentre(const std::vector<Eigen::Vector3d>& d) {
  if (d.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = d.front(), hi = d.front();
  for (const Eigen::Vector3d& p : d) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return 0.5 * (lo + hi);
}

// Largest (|x|+|y|+|z|)·κ/2π about 'origin' over packets and wavenumbers: bounds every phase.
double MaxPhaseTurns(const std::vector<Eigen::Vector3d>& d, const Eigen::Vector3d& origin, double max_kappa) {
  double max_l1 = 0.0;
  for (const Eigen::Vector3d& p : d) max_l1 = std::max(max_l1, (p - origin).lpNorm<1>());
  return max_l1 * max_kappa / (2.0 * kPi);
}

bool GridUsable(const AngleGrid& grid, const ProfileOptions& options) {
  if (grid.n_azimuth < 1 || grid.n_azimuth > (1 << 20)) return false;
  if (grid.inclusive_endpoints && grid.n_azimuth < 2) return false;
  if (options.dimension == ProfileDimension::kSpatial && (grid.n_polar < 1 || grid.n_polar > (1 << 20))) {
    return false;
  }
  for (double v :
       {grid.azimuth_min_deg, grid.azimuth_max_deg, grid.polar_min_deg, grid.polar_max_deg, options.z_sign}) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::vector<std::string> AvailableFastIsas() {
  std::vector<std::string> out;
  for (const char* name : {"portable", "avx2", "avx512"}) {
    if (KernelsByName(name) != nullptr) out.emplace_back(name);
  }
  return out;
}

std::string ActiveFastIsa() { return AutoKernels()->name; }

// WSR_AOA_ISA=direct turns the fast engine off: ComputeProfile then uses the direct sum everywhere
// (to compare results, or as an operational escape hatch).
namespace {
bool FastEngineDisabled() {
  static const bool disabled = [] {
    const char* env = std::getenv("WSR_AOA_ISA");
    return env != nullptr && std::string(env) == "direct";
  }();
  return disabled;
}
}  // namespace

bool FastEngineSupports(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options) {
  if (FastEngineDisabled() || !GridUsable(grid, options)) return false;
  const std::size_t n = data.displacement_m.size();
  if (n > (1u << 28)) return false;
  double max_kappa = 0.0;
  for (const SubcarrierChannel& ch : data.channels) {
    if (ch.values.size() != n || !std::isfinite(ch.wavenumber_rad_per_m)) return false;
    for (const std::complex<double>& h : ch.values) {
      if (!std::isfinite(h.real()) || !std::isfinite(h.imag())) return false;
    }
    max_kappa = std::max(max_kappa, std::abs(ch.wavenumber_rad_per_m));
  }
  for (const Eigen::Vector3d& p : data.displacement_m) {
    if (!p.allFinite()) return false;
  }
  return MaxPhaseTurns(data.displacement_m, BoxCentre(data.displacement_m), max_kappa) <= kFastMaxApertureTurns;
}

AoaProfile ComputeProfileFast(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options,
                              const std::string& isa) {
  const KernelTable& kernels = *ResolveKernels(isa);
  if (!FastEngineSupports(data, grid, options)) return ComputeProfileDirect(data, grid, options);
  const Plan plan = BuildPlan(grid, options);
  AoaProfile profile;
  profile.grid = plan.grid;
  profile.values.assign(static_cast<std::size_t>(plan.grid.Cells()), 0.0);
  profile.channels_computed = static_cast<int>(data.channels.size());
  if (data.channels.empty()) {
    FinishProfile(profile, options.normalize_max);
    return profile;
  }
  std::vector<double> kappas;
  for (const SubcarrierChannel& ch : data.channels) kappas.push_back(ch.wavenumber_rad_per_m);
  PackedPackets packets =
      Pack(data.displacement_m, 0, data.displacement_m.size(), kappas, BoxCentre(data.displacement_m), true,
           [&data](int c, std::size_t t) { return data.channels[c].values[t]; });

  WeightPlanarGroups(plan, kernels, packets);
  // Per group: 4 planes per channel, 8 unless planar (the mirror row's own sums).
  const std::size_t plane = plan.n_phi_padded();
  const auto channel_stride = [&](const ChannelGroup& g) { return (g.planar ? 4 : 8) * plane; };
  std::size_t sums_size = 0;
  for (const ChannelGroup& g : packets.groups) sums_size = std::max(sums_size, channel_stride(g) * g.size());
  // Ladders of distinct κ, with their step geometry Δκ·(d_t − origin)/2π (the origin of Pack).
  const std::vector<Ladder> ladders = FindLadders(packets.groups, kappas);
  std::vector<int> ladder_at(packets.groups.size(), -1);
  std::vector<FloatBuffer> ladder_dx, ladder_dy;
  const Eigen::Vector3d origin = BoxCentre(data.displacement_m);
  for (std::size_t l = 0; l < ladders.size(); ++l) {
    const Ladder& ladder = ladders[l];
    ladder_at[ladder.first_group] = static_cast<int>(l);
    sums_size = std::max(sums_size, channel_stride(packets.groups[ladder.first_group]) * ladder.n_channels);
    const double turns_per_m = ladder.delta_kappa / (2.0 * kPi);
    ladder_dx.emplace_back(packets.n_padded, 0.0f);
    ladder_dy.emplace_back(packets.n_padded, 0.0f);
    for (int t = 0; t < packets.n; ++t) {
      const Eigen::Vector3d r = data.displacement_m[t] - origin;
      ladder_dx.back()[t] = static_cast<float>(turns_per_m * r.x());
      ladder_dy.back()[t] = static_cast<float>(turns_per_m * r.y());
    }
  }
  const int workers = WorkerCount(options, plan, packets.n);
  std::vector<Workspace> spaces(static_cast<std::size_t>(workers));
  for (Workspace& ws : spaces) {
    ws.Reserve(plan, packets, ladders);
    ws.sums.resize(sums_size);
  }
  ParallelFor(static_cast<int>(plan.rows.size()), workers, [&](int r, int worker) {
    Workspace& ws = spaces[worker];
    const PolarRow& row = plan.rows[r];
    SetRowCoefficients(plan, row, ws);
    for (int i = 0; i < static_cast<int>(packets.groups.size()); ++i) {
      const ChannelGroup& group = packets.groups[i];
      const std::size_t stride = channel_stride(group);
      float* sums = ws.sums.data();
      if (ladder_at[i] >= 0) {
        const int l = ladder_at[i];
        const Ladder& ladder = ladders[l];
        std::fill_n(sums, stride * ladder.n_channels, 0.0f);
        // Groups of one: channel c is the ladder's (c − group.begin)-th.
        AccumulateLadder(plan, packets, kernels, row, ladder, ladder_dx[l], ladder_dy[l], !group.planar, ws,
                         [&](int c) { return sums + (c - group.begin) * stride; });
        for (int k = 0; k < ladder.n_channels; ++k) {
          const int c = group.begin + k;
          CombineRowPowers(plan, row, sums + k * stride, group.planar, packets.power_scale[c], options.combine, c == 0,
                           ws.row_powers.data());
        }
        i += ladder.n_channels - 1;
        continue;
      }
      std::fill_n(sums, stride * group.size(), 0.0f);
      AccumulateRows(plan, packets, kernels, row, i, !group.planar, ws,
                     [&](int c) { return sums + (c - group.begin) * stride; });
      for (int c = group.begin; c < group.end; ++c) {
        CombineRowPowers(plan, row, sums + (c - group.begin) * stride, group.planar, packets.power_scale[c],
                         options.combine, c == 0, ws.row_powers.data());
      }
    }
    ScatterRowPowers(plan, row, ws.row_powers.data(), profile.values);
  });
  FinishProfile(profile, options.normalize_max);
  return profile;
}

AoaProfile ComputeProfileFast(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options) {
  return ComputeProfileFast(data, grid, options, "auto");
}

// ---------------------------------------------------------------------------------------------
// Incremental.

struct IncrementalBartlett::State {
  AngleGrid input_grid;
  ProfileOptions options;
  std::vector<double> kappas;
  int block_packets = 64;
  const KernelTable* kernels = nullptr;
  Plan plan;
  bool grid_ok = true;

  ApertureData packets;       // every packet so far (for the direct-sum fallback)
  std::size_t processed = 0;  // packets already in 'sums'
  bool fallback = false;      // aperture beyond the fast range or non-finite input
  // sums + RowSumsOffset(c, r): the complex sums of row r, channel c over the processed packets.
  std::vector<float> sums;
  // Per channel: the scale of the channel values in 'sums' (fixed by the first block with a
  // non-zero value so that all blocks add up in the same units).
  std::vector<double> value_scale;
  // Per channel: every block so far was planar (z as the first packet's), so the mirror planes of
  // 'sums' are not kept (they would equal the row's own planes bitwise).
  std::vector<char> mirror_own;
  std::vector<Workspace> spaces;

  std::size_t RowSumsOffset(int c, int r) const {
    return (static_cast<std::size_t>(c) * plan.rows.size() + r) * static_cast<std::size_t>(plan.n_phi_padded()) * 8;
  }

  void Flush() {
    const std::size_t end = packets.displacement_m.size();
    if (fallback || processed == end) return;
    const std::size_t begin = processed;
    processed = end;
    for (int c = 0; c < static_cast<int>(kappas.size()); ++c) {
      if (value_scale[c] > 0.0) continue;
      const double max_abs = MaxAbs(begin, end, [&](std::size_t t) { return packets.channels[c].values[t]; });
      // Later packets may be stronger; float has range to spare.
      if (max_abs > 0.0) value_scale[c] = max_abs;
    }
    // Every block in the units of value_scale, so that the float sums of all blocks add up.
    PackedPackets block = Pack(packets.displacement_m, begin, end, kappas, packets.displacement_m.front(), false,
                               [this](int c, std::size_t t) {
                                 const std::complex<double> h = packets.channels[c].values[t];
                                 return value_scale[c] > 0.0 ? h / value_scale[c] : h;
                               });
    WeightPlanarGroups(plan, *kernels, block);
    const std::size_t plane = plan.n_phi_padded();
    for (const ChannelGroup& group : block.groups) {
      if (!mirror_own[group.begin] || group.planar) continue;
      // The first block that is not planar: from now on the mirror planes are summed on their own.
      for (int c = group.begin; c < group.end; ++c) {
        mirror_own[c] = 0;
        for (int r = 0; r < static_cast<int>(plan.rows.size()); ++r) {
          float* own = sums.data() + RowSumsOffset(c, r);
          if (plan.rows[r].mirror >= 0) std::copy_n(own, 4 * plane, own + 4 * plane);
        }
      }
    }
    const int workers = WorkerCount(options, plan, block.n);
    if (spaces.size() < static_cast<std::size_t>(workers)) spaces.resize(workers);
    for (Workspace& ws : spaces) ws.Reserve(plan, block);
    ParallelFor(static_cast<int>(plan.rows.size()), workers, [&](int r, int worker) {
      Workspace& ws = spaces[worker];
      SetRowCoefficients(plan, plan.rows[r], ws);
      for (int i = 0; i < static_cast<int>(block.groups.size()); ++i) {
        // A planar block still sums its mirror planes once an earlier block was not planar.
        AccumulateRows(plan, block, *kernels, plan.rows[r], i, !mirror_own[block.groups[i].begin], ws,
                       [&](int c) { return sums.data() + RowSumsOffset(c, r); });
      }
    });
  }
};

IncrementalBartlett::IncrementalBartlett(const AngleGrid& grid, const ProfileOptions& options,
                                         std::vector<double> wavenumbers_rad_per_m, int block_packets,
                                         const std::string& isa)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.input_grid = grid;
  s.options = options;
  s.kappas = std::move(wavenumbers_rad_per_m);
  s.block_packets = std::max(1, block_packets);
  s.kernels = ResolveKernels(isa);
  s.grid_ok = GridUsable(grid, options);
  for (double k : s.kappas) s.grid_ok = s.grid_ok && std::isfinite(k);
  if (s.grid_ok) s.plan = BuildPlan(grid, options);
  Reset();
}

IncrementalBartlett::~IncrementalBartlett() = default;

void IncrementalBartlett::Reset() {
  State& s = *state_;
  s.packets = ApertureData{};
  for (double k : s.kappas) s.packets.channels.push_back(SubcarrierChannel{k, {}});
  s.processed = 0;
  s.fallback = !s.grid_ok;
  s.value_scale.assign(s.kappas.size(), 0.0);
  s.mirror_own.assign(s.kappas.size(), 1);
  s.sums.clear();
  if (s.grid_ok) s.sums.assign(s.RowSumsOffset(static_cast<int>(s.kappas.size()), 0), 0.0f);
}

std::size_t IncrementalBartlett::packet_count() const { return state_->packets.displacement_m.size(); }

const ApertureData& IncrementalBartlett::packets() const { return state_->packets; }

void IncrementalBartlett::AddPacket(const Eigen::Vector3d& displacement_m,
                                    const std::vector<std::complex<double>>& values) {
  State& s = *state_;
  if (values.size() != s.kappas.size()) {
    throw std::invalid_argument("IncrementalBartlett::AddPacket: " + std::to_string(values.size()) +
                                " channel values for " + std::to_string(s.kappas.size()) + " wavenumbers");
  }
  s.packets.displacement_m.push_back(displacement_m);
  bool finite = displacement_m.allFinite();
  for (std::size_t c = 0; c < values.size(); ++c) {
    s.packets.channels[c].values.push_back(values[c]);
    finite = finite && std::isfinite(values[c].real()) && std::isfinite(values[c].imag());
  }
  if (!s.fallback) {
    double max_kappa = 0.0;
    for (double k : s.kappas) max_kappa = std::max(max_kappa, std::abs(k));
    // About the first packet (the block origin); twice the batch bound would still be accurate,
    // the batch bound keeps the two engines' ranges the same.
    const double turns = (displacement_m - s.packets.displacement_m.front()).lpNorm<1>() * max_kappa / (2.0 * kPi);
    if (!finite || turns > kFastMaxApertureTurns) s.fallback = true;
  }
  if (s.packets.displacement_m.size() - s.processed >= static_cast<std::size_t>(s.block_packets)) s.Flush();
}

AoaProfile IncrementalBartlett::Finish() {
  State& s = *state_;
  if (s.fallback) return ComputeProfileDirect(s.packets, s.input_grid, s.options);
  s.Flush();
  AoaProfile profile;
  profile.grid = s.plan.grid;
  profile.values.assign(static_cast<std::size_t>(s.plan.grid.Cells()), 0.0);
  const int n_channels = static_cast<int>(s.kappas.size());
  profile.channels_computed = n_channels;
  std::vector<double> row_powers(RowPowersSize(s.plan));
  for (int r = 0; r < static_cast<int>(s.plan.rows.size()); ++r) {
    const PolarRow& row = s.plan.rows[r];
    for (int c = 0; c < n_channels; ++c) {
      CombineRowPowers(s.plan, row, s.sums.data() + s.RowSumsOffset(c, r), s.mirror_own[c] != 0,
                       s.value_scale[c] * s.value_scale[c], s.options.combine, c == 0, row_powers.data());
    }
    if (n_channels > 0) ScatterRowPowers(s.plan, row, row_powers.data(), profile.values);
  }
  FinishProfile(profile, s.options.normalize_max);
  return profile;
}

// ---------------------------------------------------------------------------------------------
// Near-field powers (near_field.hpp): the cells are the kernel's jobs, the channels of one
// wavenumber its weight sets.

std::vector<double> NearFieldPowers(const ApertureData& data, const Eigen::Vector3d& origin_m,
                                    const std::vector<NearFieldCell>& cells, const ProfileOptions& options,
                                    const std::string& isa) {
  const KernelTable& kernels = *ResolveKernels(isa);
  const std::size_t n = data.displacement_m.size();
  bool usable = !FastEngineDisabled() && origin_m.allFinite() && n <= (1u << 28);
  double max_kappa = 0.0;
  for (const SubcarrierChannel& ch : data.channels) {
    usable = usable && ch.values.size() == n && std::isfinite(ch.wavenumber_rad_per_m) && ch.wavenumber_rad_per_m > 0.0;
    for (const std::complex<double>& h : ch.values)
      usable = usable && std::isfinite(h.real()) && std::isfinite(h.imag());
    max_kappa = std::max(max_kappa, std::abs(ch.wavenumber_rad_per_m));
  }
  for (const Eigen::Vector3d& p : data.displacement_m) usable = usable && p.allFinite();
  for (const NearFieldCell& c : cells) {
    usable = usable && std::isfinite(c.azimuth_deg) && std::isfinite(c.polar_deg) &&
             std::isfinite(c.inverse_range_per_m) && c.inverse_range_per_m >= 0.0;
  }
  // |a_t| = |R − |RU − X_t|| ≤ |X_t| (triangle inequality): the plane-wave bound keeps float's accuracy.
  usable = usable && MaxPhaseTurns(data.displacement_m, origin_m, max_kappa) <= kFastMaxApertureTurns;
  if (!usable) return NearFieldPowersDirect(data, origin_m, cells, options);

  std::vector<double> powers(cells.size(), 0.0);
  if (data.channels.empty() || cells.empty() || n == 0) return powers;
  std::vector<double> kappas;
  for (const SubcarrierChannel& ch : data.channels) kappas.push_back(ch.wavenumber_rad_per_m);
  const PackedPackets packets = Pack(data.displacement_m, 0, n, kappas, origin_m, true,
                                     [&data](int c, std::size_t t) { return data.channels[c].values[t]; });
  const bool planar = options.dimension == ProfileDimension::kPlanar;
  const int n_jobs = static_cast<int>(cells.size());
  const int n_jobs_padded = PadCount(cells.size());
  // Unit directions per job (padding: U = 0, s = 0).
  FloatBuffer ux(n_jobs_padded, 0.0f), uy(n_jobs_padded, 0.0f), uz(n_jobs_padded, 0.0f);
  for (int j = 0; j < n_jobs; ++j) {
    const double phi = DegToRad(cells[j].azimuth_deg), theta = DegToRad(cells[j].polar_deg);
    const double sin_t = planar ? 1.0 : std::sin(theta), cos_t = planar ? 0.0 : std::cos(theta);
    ux[j] = static_cast<float>(sin_t * std::cos(phi));
    uy[j] = static_cast<float>(sin_t * std::sin(phi));
    uz[j] = static_cast<float>(options.z_sign * cos_t);
  }
  bool first_channel = true;
  for (int g = 0; g < static_cast<int>(packets.groups.size()); ++g) {
    const ChannelGroup& group = packets.groups[g];
    const double turns_per_m = kappas[group.begin] / (2.0 * kPi);
    const float* x = packets.At(packets.x, g);
    const float* y = packets.At(packets.y, g);
    const float* z = packets.At(packets.z, g);
    FloatBuffer norm2(packets.n_padded, 0.0f), s(n_jobs_padded, 0.0f);
    for (int t = 0; t < packets.n; ++t) norm2[t] = x[t] * x[t] + y[t] * y[t] + z[t] * z[t];
    for (int j = 0; j < n_jobs; ++j) {
      s[j] = static_cast<float>(cells[j].inverse_range_per_m / turns_per_m);
    }
    const std::size_t plane = n_jobs_padded;
    FloatBuffer sums(plane * 4 * group.size(), 0.0f);
    // Threads over blocks of jobs (each block a multiple of the padding).
    const int block = std::max(kPacketPad, PadCount((cells.size() + 3) / 4));
    const int n_blocks = (n_jobs_padded + block - 1) / block;
    const double work = static_cast<double>(n_jobs_padded) * packets.n * group.size();
    const int workers = work < 2e6 ? 1 : std::max(1, std::min(options.threads, n_blocks));
    ParallelFor(n_blocks, workers, [&](int b, int) {
      const int j0 = b * block;
      const int nj = std::min(block, n_jobs_padded - j0);
      std::vector<const float*> w_re, w_im;
      std::vector<float*> w_sums;
      std::vector<FloatBuffer> local(static_cast<std::size_t>(group.size()), FloatBuffer(4 * nj, 0.0f));
      for (int c = group.begin; c < group.end; ++c) {
        w_re.push_back(packets.At(packets.h_re, c));
        w_im.push_back(packets.At(packets.h_im, c));
        w_sums.push_back(local[c - group.begin].data());
      }
      FloatBuffer scratch(static_cast<std::size_t>(group.size()) * 4 * kernels::kMaxPassJobs);
      kernels::NearFieldArgs a;
      a.n_packets = packets.n;
      a.x_turns = x;
      a.y_turns = y;
      a.z_turns = z;
      a.norm2_turns = norm2.data();
      a.n_jobs_padded = nj;
      a.ux = ux.data() + j0;
      a.uy = uy.data() + j0;
      a.uz = uz.data() + j0;
      a.inverse_range = s.data() + j0;
      a.n_weights = group.size();
      a.w_re = w_re.data();
      a.w_im = w_im.data();
      a.sums = w_sums.data();
      a.scratch = scratch.data();
      kernels.near_field(a);
      for (int c = 0; c < group.size(); ++c) {
        for (int q = 0; q < 4; ++q) {
          std::copy_n(local[c].data() + q * nj, nj, sums.data() + c * 4 * plane + q * plane + j0);
        }
      }
    });
    for (int c = group.begin; c < group.end; ++c) {
      const float* cs = sums.data() + (c - group.begin) * 4 * plane;
      for (int j = 0; j < n_jobs; ++j) {
        const double re = static_cast<double>(cs[j]) + cs[3 * plane + j];
        const double im = static_cast<double>(cs[plane + j]) - cs[2 * plane + j];
        const double p = (re * re + im * im) * packets.power_scale[c];
        if (first_channel) {
          powers[j] = p;
        } else if (options.combine == ChannelCombine::kSum) {
          powers[j] += p;
        } else {
          powers[j] *= p;
        }
      }
      first_channel = false;
    }
  }
  return powers;
}

}  // namespace wsr::aoa
