#pragma once
// The bearing settings, one schema for every reader: the `bearing:` section of config/offline.yaml,
// `aoa_engine.bearing:` of a robot's config, and the flags of `wsr aoa` / `wsr eval` (the same names
// with '_' -> '-'). Every key, unit, default and range: docs/configuration.md. The defaults are the
// core's (wsr::pipeline::BearingConfig{}).

#include <string>
#include <utility>
#include <vector>

#include "wsr/config/node.hpp"
#include "wsr/core/constants.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

namespace wsr::config {

// Ranges shared by every reader of the keys.
// Channels: wsr::kMinChannel..kMaxChannel (wsr/core/constants.hpp), the radio's range.
inline constexpr int kMinAzimuthBins = 8, kMaxAzimuthBins = 7200;
inline constexpr int kMinPolarBins = 1, kMaxPolarBins = 3600;
// A motion threshold beyond 1 m would never see a ~1 m aperture move.
inline constexpr double kMaxMotionThresholdM = 1.0;
// A profile tolerance of 10 % of the maximum would already move peaks (min_relative_magnitude 0.4).
inline constexpr double kMaxProfileTolerance = 0.1;

// The enum spellings (the ToString of each value), for loaders and flags alike.
const std::vector<std::pair<std::string, pipeline::SteeringMethod>>& SteeringMethodChoices();
const std::vector<std::pair<std::string, pipeline::SubcarrierMode>>& SubcarrierModeChoices();
const std::vector<std::pair<std::string, aoa::VarianceDomain>>& VarianceDomainChoices();
const std::vector<std::pair<std::string, pipeline::BearingOrigin>>& BearingOriginChoices();

// The keys of a bearing section, in the order docs/configuration.md lists them (peaks.* nested).
const std::vector<std::string>& BearingKeys();

// Reads a bearing section over 'base' (keys absent keep base's values) and closes it. `compat: true`
// over a non-compat base starts from wsr::pipeline::CompatBearingConfig(): the published settings become the
// defaults of the keys not given.
pipeline::BearingConfig LoadBearingConfig(const Node& section,
                                          const pipeline::BearingConfig& base = pipeline::BearingConfig{});

}  // namespace wsr::config
