#pragma once
// The azimuth × polar-angle grid of an AOA profile.
// Convention (FIX, default): φ_i = φ_min + i·(φ_max − φ_min)/nφ (half-open, so −180° and +180° are
// not both present), θ_k = θ_min + k·(θ_max − θ_min)/nθ, θ the polar angle from +z.
// The reference toolbox's grid (compat) includes both endpoints: step (max − min)/(n − 1).

namespace wsr::aoa {

struct AngleGrid {
  int n_azimuth = 360;
  int n_polar = 180;
  double azimuth_min_deg = -180.0;
  double azimuth_max_deg = 180.0;
  double polar_min_deg = 0.0;
  double polar_max_deg = 180.0;
  bool inclusive_endpoints = false;  // the reference's linspace

  double AzimuthStepDeg() const {
    return (azimuth_max_deg - azimuth_min_deg) / (inclusive_endpoints ? n_azimuth - 1 : n_azimuth);
  }
  double PolarStepDeg() const {
    if (n_polar <= 1) return 0.0;
    return (polar_max_deg - polar_min_deg) / (inclusive_endpoints ? n_polar - 1 : n_polar);
  }
  double AzimuthDeg(int i) const { return azimuth_min_deg + i * AzimuthStepDeg(); }
  double PolarDeg(int k) const { return polar_min_deg + k * PolarStepDeg(); }
  int Cells() const { return n_azimuth * n_polar; }
  // True when the azimuth axis covers the full circle without a duplicated endpoint, so that
  // neighbours wrap around.
  bool AzimuthWraps() const { return !inclusive_endpoints && azimuth_max_deg - azimuth_min_deg >= 360.0 - 1e-9; }
};

// The grid of the benchmark and of 3D profiles: 360×180, φ from −180°, θ from 0°, half-open.
inline AngleGrid FullSphereGrid(int n_azimuth = 360, int n_polar = 180) {
  return AngleGrid{n_azimuth, n_polar, -180.0, 180.0, 0.0, 180.0, false};
}

}  // namespace wsr::aoa
