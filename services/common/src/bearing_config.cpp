#include "wsr/config/bearing_config.hpp"

namespace wsr::config {

namespace {
template <typename E>
std::vector<std::pair<std::string, E>> Choices(std::initializer_list<E> values) {
  std::vector<std::pair<std::string, E>> out;
  for (const E v : values) out.emplace_back(ToString(v), v);
  return out;
}
}  // namespace

const std::vector<std::pair<std::string, pipeline::SteeringMethod>>& SteeringMethodChoices() {
  static const auto choices = Choices({pipeline::SteeringMethod::kPlanarFreeScale, pipeline::SteeringMethod::kPlanar,
                                       pipeline::SteeringMethod::kSpatial});
  return choices;
}

const std::vector<std::pair<std::string, pipeline::SubcarrierMode>>& SubcarrierModeChoices() {
  static const auto choices = Choices({pipeline::SubcarrierMode::kCentre, pipeline::SubcarrierMode::kAllSlopeRemoved,
                                       pipeline::SubcarrierMode::kAllTrueFrequency});
  return choices;
}

const std::vector<std::pair<std::string, aoa::VarianceDomain>>& VarianceDomainChoices() {
  static const auto choices =
      Choices({aoa::VarianceDomain::kAzimuth, aoa::VarianceDomain::kFull, aoa::VarianceDomain::kSphere});
  return choices;
}

const std::vector<std::pair<std::string, pipeline::BearingOrigin>>& BearingOriginChoices() {
  static const auto choices = Choices({pipeline::BearingOrigin::kStartPose, pipeline::BearingOrigin::kEndPose,
                                       pipeline::BearingOrigin::kApertureCentroid});
  return choices;
}

const std::vector<std::string>& BearingKeys() {
  static const std::vector<std::string> keys{"compat",
                                             "channel",
                                             "method",
                                             "subcarriers",
                                             "azimuth_bins",
                                             "polar_bins",
                                             "planar_polar_min_deg",
                                             "planar_polar_max_deg",
                                             "variance_threshold",
                                             "profile_tolerance",
                                             "variance_domain",
                                             "min_packets",
                                             "max_packets",
                                             "motion_threshold_m",
                                             "peaks.max_count",
                                             "peaks.min_relative_magnitude",
                                             "peaks.min_separation_deg",
                                             "threads",
                                             "origin",
                                             "near_field.range_min_m",
                                             "near_field.range_max_m",
                                             "near_field.range_bins"};
  return keys;
}

pipeline::BearingConfig LoadBearingConfig(const Node& s, const pipeline::BearingConfig& base) {
  pipeline::BearingConfig b = base;
  const bool compat = s.Bool("compat", base.compat);
  if (compat && !base.compat) b = pipeline::CompatBearingConfig();
  b.compat = compat;
  b.channel = s.Int("channel", b.channel, kMinChannel, kMaxChannel);
  b.method = s.Enum("method", SteeringMethodChoices(), b.method);
  b.subcarriers = s.Enum("subcarriers", SubcarrierModeChoices(), b.subcarriers);
  b.grid.n_azimuth = s.Int("azimuth_bins", b.grid.n_azimuth, kMinAzimuthBins, kMaxAzimuthBins);
  b.grid.n_polar = s.Int("polar_bins", b.grid.n_polar, kMinPolarBins, kMaxPolarBins);
  b.planar_polar_min_deg = s.Double("planar_polar_min_deg", b.planar_polar_min_deg, 0.0, 90.0);
  b.planar_polar_max_deg = s.Double("planar_polar_max_deg", b.planar_polar_max_deg, 90.0, 180.0);
  if (b.planar_polar_max_deg <= b.planar_polar_min_deg) {
    s.Fail("planar_polar_max_deg", "must be above planar_polar_min_deg", ConfigErrorKind::kOutOfRange);
  }
  b.variance_threshold = s.Double("variance_threshold", b.variance_threshold, 0.0, 10.0);
  b.profile_tolerance = s.Double("profile_tolerance", b.profile_tolerance, 0.0, kMaxProfileTolerance);
  b.variance_domain = s.Enum("variance_domain", VarianceDomainChoices(), b.variance_domain);
  b.min_packets = s.Int("min_packets", b.min_packets, 1, 1000000);
  b.max_packets = s.Int("max_packets", b.max_packets, 0, 1000000);
  b.motion_threshold_m = s.Double("motion_threshold_m", b.motion_threshold_m, 0.0, kMaxMotionThresholdM);
  if (const auto p = s.OptionalChild("peaks")) {
    b.peaks.max_count = p->Int("max_count", b.peaks.max_count, 1, 100);
    b.peaks.min_relative_magnitude = p->Double("min_relative_magnitude", b.peaks.min_relative_magnitude, 0.0, 1.0);
    b.peaks.min_separation_deg = p->Double("min_separation_deg", b.peaks.min_separation_deg, 0.0, 180.0);
  }
  b.threads = s.Int("threads", b.threads, 1, 256);
  b.origin = s.Enum("origin", BearingOriginChoices(), b.origin);
  if (const auto n = s.OptionalChild("near_field")) {
    b.near_field.range_min_m = n->Double("range_min_m", b.near_field.range_min_m, 0.1, 1000.0);
    b.near_field.range_max_m = n->Double("range_max_m", b.near_field.range_max_m, 0.1, 1000.0);
    b.near_field.range_bins = n->Int("range_bins", b.near_field.range_bins, 2, 1000);
    if (b.near_field.range_max_m <= b.near_field.range_min_m) {
      n->Fail("range_max_m", "must be above near_field.range_min_m", ConfigErrorKind::kOutOfRange);
    }
  }
  s.Close();
  return b;
}

}  // namespace wsr::config
