#pragma once
// The fast Bartlett engine: the same profile as ComputeProfileDirect, computed with the symmetries
// of the grid, float32 SIMD and threads. (Placeholder until the fast engine lands: it reports that
// it supports nothing, so ComputeProfile falls back to the direct sum.)

#include "wsr/aoa/bartlett_profile.hpp"

namespace wsr {

// Scales 'profile.values' so that the maximum is 1 (when 'normalize_max') and records raw_max.
void FinishProfile(AoaProfile& profile, bool normalize_max);

bool FastEngineSupports(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options);
AoaProfile ComputeProfileFast(const ApertureData& data, const AngleGrid& grid, const ProfileOptions& options);

}  // namespace wsr
