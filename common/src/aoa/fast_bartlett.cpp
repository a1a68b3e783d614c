#include "wsr/aoa/fast_bartlett.hpp"

namespace wsr {

bool FastEngineSupports(const ApertureData&, const AngleGrid&, const ProfileOptions&) { return false; }

AoaProfile ComputeProfileFast(const ApertureData& data, const AngleGrid& grid,
                              const ProfileOptions& options) {
  return ComputeProfileDirect(data, grid, options);
}

}  // namespace wsr
