// The fast Bartlett driver: grid symmetries, packet packing, kernel dispatch and threads. The
// per-ISA kernels are in fast_bartlett_{portable,avx2,avx512}.cpp (see fast_bartlett_kernel.hpp).
#include "wsr/aoa/fast_bartlett.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>
#include <thread>

#include "fast_bartlett_kernel.hpp"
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
// Packets in kernel form: per channel, phases in turns about an origin, channel values scaled to
// a maximum modulus of 1 (the scale is restored in double when squaring).

struct PackedPackets {
  int n = 0;
  int n_padded = 0;
  int n_channels = 0;
  FloatBuffer x, y, z, h_re, h_im;  // [channel · n_padded + t]
  std::vector<double> power_scale;  // per channel: (max |h|)²

  const float* Ptr(const FloatBuffer& b, int c) const { return b.data() + static_cast<std::size_t>(c) * n_padded; }
};

// 'value(c, t)' is channel c's value of packet t.
template <typename ValueFn>
PackedPackets Pack(const std::vector<Eigen::Vector3d>& d, std::size_t begin, std::size_t end,
                   const std::vector<double>& kappas, const Eigen::Vector3d& origin, bool normalize, ValueFn value) {
  PackedPackets p;
  p.n = static_cast<int>(end - begin);
  p.n_padded = PadCount(end - begin);
  p.n_channels = static_cast<int>(kappas.size());
  const std::size_t size = static_cast<std::size_t>(p.n_padded) * p.n_channels;
  for (FloatBuffer* b : {&p.x, &p.y, &p.z, &p.h_re, &p.h_im}) b->assign(size, 0.0f);
  p.power_scale.assign(kappas.size(), 0.0);
  for (int c = 0; c < p.n_channels; ++c) {
    const double turns_per_m = kappas[c] / (2.0 * kPi);
    double max_abs = 0.0;
    for (std::size_t t = begin; t < end; ++t) max_abs = std::max(max_abs, std::abs(value(c, t)));
    if (!normalize) max_abs = 1.0;
    const double inv = max_abs > 0.0 ? 1.0 / max_abs : 0.0;
    p.power_scale[c] = max_abs * max_abs;
    const std::size_t base = static_cast<std::size_t>(c) * p.n_padded;
    for (std::size_t t = begin; t < end; ++t) {
      const std::size_t o = base + (t - begin);
      const Eigen::Vector3d r = d[t] - origin;
      p.x[o] = static_cast<float>(turns_per_m * r.x());
      p.y[o] = static_cast<float>(turns_per_m * r.y());
      p.z[o] = static_cast<float>(turns_per_m * r.z());
      const std::complex<double> h = value(c, t) * inv;
      p.h_re[o] = static_cast<float>(h.real());
      p.h_im[o] = static_cast<float>(h.imag());
    }
  }
  return p;
}

struct Workspace {
  FloatBuffer g_re, g_im, gm_re, gm_im, coef_a, coef_b, sums;
  void Reserve(int n_padded, int n_phi) {
    for (FloatBuffer* b : {&g_re, &g_im, &gm_re, &gm_im}) b->resize(n_padded);
    coef_a.assign(n_phi, 0.0f);
    coef_b.assign(n_phi, 0.0f);
    sums.resize(static_cast<std::size_t>(n_phi) * 8);
  }
};

// Adds the complex sums of 'row' for channel c of 'packets' to 'sums' (kernels::RowArgs layout).
void AccumulateRow(const Plan& plan, const PackedPackets& packets, const KernelTable& kernels, const PolarRow& row,
                   int c, Workspace& ws, float* sums) {
  const bool mirror = row.mirror >= 0;
  const int n_pad = packets.n_padded;
  if (plan.planar) {
    std::copy_n(packets.Ptr(packets.h_re, c), n_pad, ws.g_re.data());
    std::copy_n(packets.Ptr(packets.h_im, c), n_pad, ws.g_im.data());
  } else {
    kernels::ZFactorArgs z;
    z.n_packets_padded = n_pad;
    z.z_turns = packets.Ptr(packets.z, c);
    z.c = static_cast<float>(plan.z_sign * row.cos_theta);
    z.h_re = packets.Ptr(packets.h_re, c);
    z.h_im = packets.Ptr(packets.h_im, c);
    z.g_re = ws.g_re.data();
    z.g_im = ws.g_im.data();
    z.g_mirror_re = mirror ? ws.gm_re.data() : nullptr;
    z.g_mirror_im = mirror ? ws.gm_im.data() : nullptr;
    kernels.z_factor(z);
  }
  const int n_phi = plan.n_phi();
  for (int j = 0; j < n_phi; ++j) {
    ws.coef_a[j] = static_cast<float>(row.sin_theta * plan.cos_phi[j]);
    ws.coef_b[j] = static_cast<float>(row.sin_theta * plan.sin_phi[j]);
  }
  kernels::RowArgs a;
  a.n_packets = packets.n;
  a.x_turns = packets.Ptr(packets.x, c);
  a.y_turns = packets.Ptr(packets.y, c);
  a.g_re = ws.g_re.data();
  a.g_im = ws.g_im.data();
  a.g_mirror_re = mirror ? ws.gm_re.data() : nullptr;
  a.g_mirror_im = mirror ? ws.gm_im.data() : nullptr;
  a.n_phi_padded = plan.n_phi_padded();
  a.coef_a = ws.coef_a.data();
  a.coef_b = ws.coef_b.data();
  a.sums = sums;
  kernels.row(a);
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

template <CombineMode kMode>
void WriteRowPowersImpl(const Plan& plan, const PolarRow& row, const float* sums, double power_scale,
                        std::vector<double>& values) {
  const int n_az = plan.grid.n_azimuth;
  const std::size_t plane = plan.n_phi_padded();
  const int* first = plan.phi_first.data();
  const int* second = plan.phi_second.data();
  for (int m = 0; m < (row.mirror >= 0 ? 2 : 1); ++m) {
    double* out = values.data() + static_cast<std::size_t>(m == 0 ? row.k : row.mirror) * n_az;
    const float* c_re = sums + 4 * m * plane;
    const float* c_im = c_re + plane;
    const float* s_re = c_im + plane;
    const float* s_im = s_re + plane;
    for (int j = 0; j < plan.n_phi(); ++j) {
      // Σ g e^{−j2πa} = C − jS at φ, Σ g e^{+j2πa} = C + jS at φ + 180°.
      const double a = static_cast<double>(c_re[j]) + s_im[j], b = static_cast<double>(c_im[j]) - s_re[j];
      Combine<kMode>(out[first[j]], (a * a + b * b) * power_scale);
      if (second[j] >= 0) {
        const double c = static_cast<double>(c_re[j]) - s_im[j], d = static_cast<double>(c_im[j]) + s_re[j];
        Combine<kMode>(out[second[j]], (c * c + d * d) * power_scale);
      }
    }
  }
}

// Squares the complex sums of 'row' (layout of AccumulateRow) into the profile cells: the first
// channel assigns, later ones add or multiply.
void WriteRowPowers(const Plan& plan, const PolarRow& row, const float* sums, double power_scale,
                    ChannelCombine combine, bool first, std::vector<double>& values) {
  if (first) {
    WriteRowPowersImpl<CombineMode::kAssign>(plan, row, sums, power_scale, values);
  } else if (combine == ChannelCombine::kSum) {
    WriteRowPowersImpl<CombineMode::kSum>(plan, row, sums, power_scale, values);
  } else {
    WriteRowPowersImpl<CombineMode::kProduct>(plan, row, sums, power_scale, values);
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
  if (data.channels.empty()) {
    FinishProfile(profile, options.normalize_max);
    return profile;
  }
  std::vector<double> kappas;
  for (const SubcarrierChannel& ch : data.channels) kappas.push_back(ch.wavenumber_rad_per_m);
  const PackedPackets packets =
      Pack(data.displacement_m, 0, data.displacement_m.size(), kappas, BoxCentre(data.displacement_m), true,
           [&data](int c, std::size_t t) { return data.channels[c].values[t]; });

  const int workers = WorkerCount(options, plan, packets.n);
  std::vector<Workspace> spaces(static_cast<std::size_t>(workers));
  for (Workspace& ws : spaces) ws.Reserve(packets.n_padded, plan.n_phi_padded());
  ParallelFor(static_cast<int>(plan.rows.size()), workers, [&](int r, int worker) {
    Workspace& ws = spaces[worker];
    const PolarRow& row = plan.rows[r];
    for (int c = 0; c < packets.n_channels; ++c) {
      std::fill(ws.sums.begin(), ws.sums.end(), 0.0f);
      AccumulateRow(plan, packets, kernels, row, c, ws, ws.sums.data());
      WriteRowPowers(plan, row, ws.sums.data(), packets.power_scale[c], options.combine, c == 0, profile.values);
    }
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
      double max_abs = 0.0;
      for (std::size_t t = begin; t < end; ++t) max_abs = std::max(max_abs, std::abs(packets.channels[c].values[t]));
      // Later packets may be stronger; float has range to spare.
      if (max_abs > 0.0) value_scale[c] = max_abs;
    }
    // Every block in the units of value_scale, so that the float sums of all blocks add up.
    const PackedPackets block = Pack(packets.displacement_m, begin, end, kappas, packets.displacement_m.front(), false,
                                     [this](int c, std::size_t t) {
                                       const std::complex<double> h = packets.channels[c].values[t];
                                       return value_scale[c] > 0.0 ? h / value_scale[c] : h;
                                     });
    const int workers = WorkerCount(options, plan, block.n);
    if (spaces.size() < static_cast<std::size_t>(workers)) spaces.resize(workers);
    for (Workspace& ws : spaces) ws.Reserve(block.n_padded, plan.n_phi_padded());
    ParallelFor(static_cast<int>(plan.rows.size()), workers, [&](int r, int worker) {
      for (int c = 0; c < block.n_channels; ++c) {
        AccumulateRow(plan, block, *kernels, plan.rows[r], c, spaces[worker], sums.data() + RowSumsOffset(c, r));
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
  s.sums.clear();
  if (s.grid_ok) s.sums.assign(s.RowSumsOffset(static_cast<int>(s.kappas.size()), 0), 0.0f);
}

std::size_t IncrementalBartlett::packet_count() const { return state_->packets.displacement_m.size(); }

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
  for (int r = 0; r < static_cast<int>(s.plan.rows.size()); ++r) {
    for (int c = 0; c < n_channels; ++c) {
      WriteRowPowers(s.plan, s.plan.rows[r], s.sums.data() + s.RowSumsOffset(c, r), s.value_scale[c] * s.value_scale[c],
                     s.options.combine, c == 0, profile.values);
    }
  }
  FinishProfile(profile, s.options.normalize_max);
  return profile;
}

}  // namespace wsr::aoa
