#pragma once
// The fast Bartlett engine: the same profile as ComputeProfileDirect (same grid, conventions,
// channel combination and normalization), computed in float32 SIMD with the grid's symmetries:
//  * azimuth: φ and φ + 180° negate the planar phase x cosφ + y sinφ, so one sin/cos pair of it
//    serves both cells (used for every φ whose partner is in the grid, e.g. the half-open grid);
//  * polar: θ and 180° − θ share sinθ and negate cosθ, so the z term becomes a per-row factor
//    h_t·e^{∓jκ s_z cosθ z_t} and the same planar sin/cos serves both rows (used only when the
//    grid contains the mirrored row, otherwise the row is computed alone);
//  * phases in turns (range reduction is one rounding), a vectorized range-limited sin/cos with
//    float-rounding accuracy, and threads over polar rows.
// The kernel is chosen at run time: AVX-512F, AVX2+FMA or portable (SSE2/NEON); the environment
// variable WSR_AOA_ISA=portable|avx2|avx512 forces one (for tests and CI; a kernel this CPU cannot
// run is ignored; WSR_AOA_ISA=direct makes FastEngineSupports false, so that ComputeProfile uses
// the direct sum). Memory is O(grid + packets·channels). docs/performance.md has the figures.

#include <complex>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wsr/aoa/bartlett_profile.hpp"

namespace wsr::aoa {

// Scales 'profile.values' so that the maximum is 1 (when 'normalize_max') and records raw_max.
void FinishProfile(AoaProfile& profile, bool normalize_max);

// True when the fast engine computes this request to float accuracy (largest absolute difference
// of the normalized profile ≲ 1e-5 of its maximum): a grid the direct sum can express, one value
// per packet in every channel, finite inputs, and phases of at most kFastMaxApertureTurns turns
// (κ/2π·(|x|+|y|+|z|) about the aperture centre; 128 turns ≈ 3.5 m at 5.54 GHz). Measured
// on random apertures: 6e-7 for a 0.6 m box, 2e-6 for 2 m, 1e-5 for 4 m (past the limit).
inline constexpr double kFastMaxApertureTurns = 128.0;
bool FastEngineSupports(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options);
AoaProfile ComputeProfileFast(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options);

// Kernel instruction sets. "auto" = the fastest this CPU runs (or WSR_AOA_ISA when set).
// AvailableFastIsas(): the kernels compiled in and runnable here, slowest first ("portable" always).
std::vector<std::string> AvailableFastIsas();
// The kernel ComputeProfileFast uses with isa = "auto".
std::string ActiveFastIsa();
// ComputeProfileFast with an explicit kernel; throws std::invalid_argument for an unknown or
// unavailable isa.
AoaProfile ComputeProfileFast(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options,
                              const std::string& isa);

// Builds the profile while packets arrive: every 'block_packets' packets the per-cell complex sums
// are advanced by that block (same kernels), so Finish() after the last packet only processes the
// pending partial block and squares the sums. Memory: 8 floats per (azimuth pair, polar pair) per
// channel, i.e. ≈ 4 floats per cell and channel, plus the packets themselves (kept so that an
// aperture beyond the fast engine's range falls back to the direct sum).
class IncrementalBartlett {
 public:
  // One wavenumber per channel (κ = 4πf/c); the channel values of AddPacket follow this order.
  IncrementalBartlett(const AngleGrid& grid, const ProfileOptions& options, std::vector<double> wavenumbers_rad_per_m,
                      int block_packets = 64, const std::string& isa = "auto");
  ~IncrementalBartlett();
  IncrementalBartlett(const IncrementalBartlett&) = delete;
  IncrementalBartlett& operator=(const IncrementalBartlett&) = delete;

  // 'values' holds one channel value per wavenumber; throws std::invalid_argument otherwise.
  void AddPacket(const Eigen::Vector3d& displacement_m, const std::vector<std::complex<double>>& values);
  void AddPacket(const Eigen::Vector3d& displacement_m, std::complex<double> value) {
    AddPacket(displacement_m, std::vector<std::complex<double>>{value});
  }
  // The profile of all packets so far (equal to ComputeProfileDirect on them). More packets may
  // be added afterwards.
  AoaProfile Finish();
  std::size_t packet_count() const;
  // The packets added so far, in order (the channels in the wavenumbers' order).
  const ApertureData& packets() const;
  void Reset();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace wsr::aoa
