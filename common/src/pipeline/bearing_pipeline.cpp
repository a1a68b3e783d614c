#include "wsr/pipeline/bearing_pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wsr/aoa/reference_compat.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/constants.hpp"

namespace wsr::pipeline {
namespace {

// The reference steers its interpolated column with f_c + (15.5 − 30)·20 MHz/30 (docs/reference-algorithm.md §6).
constexpr double kCompatFrequencyShiftHz = (15.5 - 30.0) * 20e6 / 30.0;

aoa::AngleGrid CompatGrid() { return aoa::AngleGrid{360, 1, -180.0, 180.0, 90.0, 90.0, true}; }

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3f", v);
  return buf;
}

}  // namespace

const char* ToString(SteeringMethod m) {
  switch (m) {
    case SteeringMethod::kPlanarFreeScale:
      return "planar_free_scale";
    case SteeringMethod::kPlanar:
      return "planar";
    case SteeringMethod::kSpatial:
      return "spatial";
  }
  return "unknown";
}

const char* ToString(BearingOrigin o) {
  switch (o) {
    case BearingOrigin::kStartPose:
      return "start_pose";
    case BearingOrigin::kEndPose:
      return "end_pose";
    case BearingOrigin::kApertureCentroid:
      return "aperture_centroid";
  }
  return "unknown";
}

const char* ToString(SubcarrierMode m) {
  switch (m) {
    case SubcarrierMode::kCentre:
      return "centre";
    case SubcarrierMode::kAllSlopeRemoved:
      return "all_slope_removed";
    case SubcarrierMode::kAllTrueFrequency:
      return "all_true_frequency";
  }
  return "unknown";
}

BearingConfig CompatBearingConfig() {
  BearingConfig c;
  c.compat = true;
  c.grid.n_polar = 180;
  c.max_packets = 1500;
  c.min_packets = 1;
  c.peaks.max_count = 5;
  c.peaks.min_relative_magnitude = 0.40;
  c.peaks.min_separation_deg = 4;
  c.profile_tolerance = 0.0;  // the reference sums every channel
  return c;
}

const char* ToString(BearingStatus s) {
  switch (s) {
    case BearingStatus::kOk:
      return "ok";
    case BearingStatus::kNoForwardPackets:
      return "no_forward_packets";
    case BearingStatus::kNoReversePackets:
      return "no_reverse_packets";
    case BearingStatus::kNoPairs:
      return "no_pairs";
    case BearingStatus::kTooFewPackets:
      return "too_few_packets";
    case BearingStatus::kNoMotion:
      return "no_motion";
    case BearingStatus::kTrajectoryGap:
      return "trajectory_gap";
  }
  return "unknown";
}

LinkAperture BuildLinkAperture(const std::vector<csi::CsiRecord>& forward, const std::vector<csi::CsiRecord>& reverse,
                               const std::vector<trajectory::PoseSample>& trajectory, const BearingConfig& config) {
  LinkAperture out;
  out.packets_forward = forward.size();
  out.packets_reverse = reverse.size();
  if (forward.empty()) {
    out.status = BearingStatus::kNoForwardPackets;
    out.detail = "no CSI from the neighbour in the moving robot's log";
    return out;
  }
  if (reverse.empty()) {
    out.status = BearingStatus::kNoReversePackets;
    out.detail = "no CSI from the moving robot in the neighbour's log";
    return out;
  }
  // Stock-format records carry no packet id: fall back to timestamps (needs synchronized clocks).
  auto has_ids = [](const std::vector<csi::CsiRecord>& v) {
    return std::any_of(v.begin(), v.end(), [](const csi::CsiRecord& r) { return r.format == csi::RecordFormat::kWsr; });
  };
  const bool by_id = has_ids(forward) && has_ids(reverse);
  const channel::PairingResult pairing =
      by_id ? channel::PairByPacketId(forward, reverse) : channel::PairByTimestamp(forward, reverse);
  if (pairing.pairs.empty()) {
    out.pairing = pairing.stats;
    out.status = BearingStatus::kNoPairs;
    out.detail = std::to_string(forward.size()) + " forward and " + std::to_string(reverse.size()) +
                 (by_id ? " reverse records share no packet id" : " reverse stock records pair by no timestamp");
    return out;
  }
  std::vector<trajectory::PoseSample> sorted = trajectory;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const trajectory::PoseSample& a, const trajectory::PoseSample& b) { return a.t_s < b.t_s; });
  LinkAperture built = BuildApertureFromPairs(PairedPackets(pairing, forward, reverse, sorted), sorted, config);
  built.packets_forward = forward.size();
  built.packets_reverse = reverse.size();
  built.pairing = pairing.stats;
  return built;
}

void PositionPackets(const std::vector<trajectory::PoseSample>& trajectory, std::vector<PairedPacket>* packets) {
  // The hint follows time-ordered packets; it restarts when time goes back, so every position is the
  // one a search from the trajectory's start finds.
  std::size_t hint = 0;
  double last_t_s = -std::numeric_limits<double>::infinity();
  for (PairedPacket& p : *packets) {
    if (p.t_s < last_t_s) hint = 0;
    last_t_s = p.t_s;
    const std::optional<Eigen::Vector3d> pos = trajectory::InterpolatePosition(trajectory, p.t_s, &hint);
    p.position_m = pos ? *pos : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
}

std::vector<double> ChannelWavenumbers(const BearingConfig& config) {
  const double fc = ChannelCentreHz(config.channel);
  const SubcarrierMode mode = config.compat ? SubcarrierMode::kCentre : config.subcarriers;
  if (mode == SubcarrierMode::kCentre) {
    return {TwoWayWavenumberRadPerM(config.compat ? fc + kCompatFrequencyShiftHz : fc)};
  }
  std::vector<double> kappas(30);
  for (int s = 0; s < 30; ++s) {
    // After the slope is removed every subcarrier carries the carrier phase; raw products keep their own.
    kappas[s] = mode == SubcarrierMode::kAllTrueFrequency ? TwoWayWavenumberRadPerM(fc + SubcarrierOffsetHz(s))
                                                          : TwoWayWavenumberRadPerM(fc);
  }
  return kappas;
}

void ChannelValues(const PairedPacket& packet, const BearingConfig& config, std::vector<std::complex<double>>* values) {
  const SubcarrierMode mode = config.compat ? SubcarrierMode::kCentre : config.subcarriers;
  values->clear();
  if (mode == SubcarrierMode::kAllSlopeRemoved) {
    const auto flat = channel::RemoveDelaySlope(packet.product);
    values->assign(flat.begin(), flat.end());
  } else if (mode == SubcarrierMode::kAllTrueFrequency) {
    values->assign(packet.product.begin(), packet.product.end());
  } else {
    values->push_back(channel::CentreValue(
        packet.product, config.compat ? channel::CentreValueRule::kCompat : channel::CentreValueRule::kFix));
  }
}

Eigen::Vector3d PacketDisplacementM(const PairedPacket& packet, double motion_start_s,
                                    const Eigen::Vector3d& start_position_m) {
  // A packet at the motion start's own time is at the start position. Interpolated over the whole
  // trajectory it comes out as previous + (start − previous), which may round differently.
  return packet.t_s == motion_start_s ? Eigen::Vector3d(Eigen::Vector3d::Zero())
                                      : Eigen::Vector3d(packet.position_m - start_position_m);
}

std::vector<PairedPacket> PairedPackets(const channel::PairingResult& pairing,
                                        const std::vector<csi::CsiRecord>& forward,
                                        const std::vector<csi::CsiRecord>& reverse,
                                        const std::vector<trajectory::PoseSample>& trajectory) {
  std::vector<PairedPacket> packets(pairing.pairs.size());
  for (std::size_t k = 0; k < pairing.pairs.size(); ++k) {
    packets[k].t_s = pairing.pairs[k].t_s;
    packets[k].product = channel::ChannelProduct(forward[pairing.pairs[k].forward], reverse[pairing.pairs[k].reverse]);
  }
  PositionPackets(trajectory, &packets);
  return packets;
}

LinkAperture BuildApertureFromPairs(const std::vector<PairedPacket>& packets_in,
                                    const std::vector<trajectory::PoseSample>& trajectory_in,
                                    const BearingConfig& config) {
  LinkAperture out;
  out.pairs = packets_in.size();
  if (packets_in.empty()) {
    out.status = BearingStatus::kNoPairs;
    out.detail = "no paired packets";
    return out;
  }
  std::vector<trajectory::PoseSample> trajectory = trajectory_in;
  std::stable_sort(trajectory.begin(), trajectory.end(),
                   [](const trajectory::PoseSample& a, const trajectory::PoseSample& b) { return a.t_s < b.t_s; });
  std::vector<PairedPacket> packets = packets_in;
  std::stable_sort(packets.begin(), packets.end(),
                   [](const PairedPacket& a, const PairedPacket& b) { return a.t_s < b.t_s; });

  const trajectory::MotionSegment seg = trajectory::DetectMotionSegment(trajectory, config.motion_threshold_m);
  if (seg.empty()) {
    out.status = BearingStatus::kNoMotion;
    out.detail = "the trajectory never moves more than " + Fmt(config.motion_threshold_m) + " m";
    return out;
  }
  const std::vector<trajectory::PoseSample> moving(trajectory.begin() + static_cast<std::ptrdiff_t>(seg.begin),
                                                   trajectory.begin() + static_cast<std::ptrdiff_t>(seg.end));
  out.start_position_m = moving.front().position_m;
  const double t0 = moving.front().t_s, t1 = moving.back().t_s;

  // Packets inside the motion window. The reference keeps [first with t > t0, last with t ≤ t1)
  // (dropping the last eligible packet); the default keeps the closed window.
  std::size_t first = 0, last = packets.size();
  if (config.compat) {
    while (first < packets.size() && !(packets[first].t_s > t0)) ++first;
    std::size_t end_idx = packets.size();
    for (std::size_t i = packets.size(); i-- > 0;) {
      if (packets[i].t_s <= t1) {
        end_idx = i;
        break;
      }
    }
    last = end_idx == packets.size() ? first : std::max(first, end_idx);
  } else {
    while (first < packets.size() && packets[first].t_s < t0) ++first;
    last = first;
    while (last < packets.size() && packets[last].t_s <= t1) ++last;
  }
  out.packets_used = last - first;
  if (out.packets_used == 0) {
    out.status = BearingStatus::kTrajectoryGap;
    out.detail = "no packet inside the motion window [" + Fmt(t0) + ", " + Fmt(t1) + "] s; packets span [" +
                 Fmt(packets.front().t_s) + ", " + Fmt(packets.back().t_s) + "] s (clock or file mismatch?)";
    return out;
  }
  if (static_cast<int>(out.packets_used) < std::max(1, config.min_packets)) {
    out.status = BearingStatus::kTooFewPackets;
    out.detail = std::to_string(out.packets_used) + " packets inside the motion window, need " +
                 std::to_string(config.min_packets);
    return out;
  }
  std::vector<std::size_t> selected;
  const std::size_t cap = config.max_packets > 0 ? static_cast<std::size_t>(config.max_packets) : out.packets_used;
  if (out.packets_used <= cap) {
    for (std::size_t i = first; i < last; ++i) selected.push_back(i);
  } else if (config.compat) {
    for (std::size_t i = first; i < first + cap; ++i) selected.push_back(i);  // the reference truncates
  } else {
    // Keep the aperture's full extent: spread the kept packets evenly over the window.
    for (std::size_t j = 0; j < cap; ++j) selected.push_back(first + j * out.packets_used / cap);
  }

  const std::vector<double> kappas = ChannelWavenumbers(config);
  out.data.channels.assign(kappas.size(), aoa::SubcarrierChannel{});
  for (std::size_t s = 0; s < kappas.size(); ++s) {
    out.data.channels[s].wavenumber_rad_per_m = kappas[s];
    out.data.channels[s].values.reserve(selected.size());
  }
  out.data.displacement_m.reserve(selected.size());
  std::vector<std::complex<double>> values;
  for (std::size_t idx : selected) {
    const PairedPacket& p = packets[idx];
    if (!p.position_m.allFinite()) continue;  // not inside the trajectory: cannot happen for a positioned packet
    out.data.displacement_m.push_back(PacketDisplacementM(p, t0, out.start_position_m));
    out.packet_times_s.push_back(p.t_s);
    ChannelValues(p, config, &values);
    for (std::size_t s = 0; s < values.size(); ++s) out.data.channels[s].values.push_back(values[s]);
  }
  return out;
}

namespace {

// The near-field search around the plane-wave peak: bearing and range from the configured origin.
void RefineNearField(const LinkAperture& aperture, const BearingConfig& config, const aoa::ProfileOptions& plane,
                     BearingEstimate& est) {
  aoa::ProfileOptions options = plane;
  aoa::NearFieldSearch search = config.near_field;
  // The plane-wave peak's polar angle: the free-scale window's best row at the peak azimuth.
  double plane_polar_deg = 90.0;
  const aoa::ProfilePeak& peak = est.top_peaks.front();
  switch (config.method) {
    case SteeringMethod::kPlanar:
      options.dimension = aoa::ProfileDimension::kPlanar;
      break;
    case SteeringMethod::kPlanarFreeScale: {
      options.dimension = aoa::ProfileDimension::kSpatial;
      int best_k = 0;
      for (int k = 0; k < est.profile.grid.n_polar; ++k) {
        if (est.profile.At(peak.azimuth_index, k) > est.profile.At(peak.azimuth_index, best_k)) best_k = k;
      }
      plane_polar_deg = est.profile.grid.PolarDeg(best_k);
      search.polar_min_deg = config.planar_polar_min_deg;
      search.polar_max_deg = config.planar_polar_max_deg;
      break;
    }
    case SteeringMethod::kSpatial:
      options.dimension = aoa::ProfileDimension::kSpatial;
      plane_polar_deg = peak.polar_deg;
      search.polar_min_deg = 0.0;
      search.polar_max_deg = 180.0;
      break;
  }
  const Eigen::Vector3d origin_m = config.origin == BearingOrigin::kEndPose && !aperture.data.displacement_m.empty()
                                       ? aperture.data.displacement_m.back()
                                       : Eigen::Vector3d(Eigen::Vector3d::Zero());
  est.near_field = aoa::FitNearField(aperture.data, origin_m, ApertureCentroidM(aperture), est.azimuth_deg,
                                     plane_polar_deg, search, options);
  if (!est.near_field.valid) return;
  est.origin = config.origin;
  est.origin_m = origin_m;
  est.azimuth_deg = est.near_field.azimuth_deg;
  if (config.method == SteeringMethod::kSpatial) est.polar_deg = est.near_field.polar_deg;
  est.estimated_range_m = est.near_field.range_m;
  est.range_sigma_m = est.near_field.range_sigma_m;
  est.range_resolved = est.near_field.range_resolved;
}

}  // namespace

ProfileSetup BearingProfileSetup(const BearingConfig& config) {
  ProfileSetup setup;
  setup.grid = config.grid;
  setup.options.threads = std::max(1, config.threads);
  setup.options.normalize_max = true;
  setup.options.tolerance = config.profile_tolerance;
  switch (config.method) {
    case SteeringMethod::kPlanar:
      setup.options.dimension = aoa::ProfileDimension::kPlanar;
      break;
    case SteeringMethod::kPlanarFreeScale: {
      // sinθ scales the whole planar phase: searching θ near the horizon is an aperture-scale search.
      aoa::AngleGrid& grid = setup.grid;
      const double step = grid.n_polar > 0 ? (grid.polar_max_deg - grid.polar_min_deg) / grid.n_polar : 1.0;
      grid.polar_min_deg = config.planar_polar_min_deg;
      grid.polar_max_deg = config.planar_polar_max_deg;
      grid.n_polar = std::max(1, static_cast<int>(std::lround((grid.polar_max_deg - grid.polar_min_deg) / step)));
      setup.options.dimension = aoa::ProfileDimension::kSpatial;
      break;
    }
    case SteeringMethod::kSpatial:
      setup.options.dimension = aoa::ProfileDimension::kSpatial;
      break;
  }
  return setup;
}

BearingEstimate EstimateBearing(const LinkAperture& aperture, const BearingConfig& config) {
  if (aperture.status != BearingStatus::kOk) return EstimateFromProfile(aperture, config, {});  // the status alone
  if (!config.compat) {
    const ProfileSetup setup = BearingProfileSetup(config);
    return EstimateFromProfile(aperture, config, aoa::ComputeProfile(aperture.data, setup.grid, setup.options));
  }
  BearingEstimate est;
  aoa::ProfileOptions options;
  options.threads = std::max(1, config.threads);
  options.normalize_max = true;
  options.tolerance = config.profile_tolerance;
  // The reference's 2D mode: inclusive grid, planar steering, its peak and variance rules.
  options.dimension = aoa::ProfileDimension::kPlanar;
  est.profile = aoa::ComputeProfile(aperture.data, CompatGrid(), options);
  const std::vector<double>& v = est.profile.values;
  const int radius = std::max(1, static_cast<int>(std::lround(config.peaks.min_separation_deg)));
  const std::vector<int> rows = aoa::compat::TopPeakRows(v, config.peaks.max_count, radius);
  for (int r : rows) {
    aoa::ProfilePeak p;
    p.azimuth_index = r;
    p.azimuth_deg = est.profile.grid.AzimuthDeg(r);
    p.magnitude = v[r];
    est.top_peaks.push_back(p);
  }
  est.azimuth_deg = est.top_peaks.front().azimuth_deg;
  est.polar_deg = 90.0;
  est.peaks_above_threshold = aoa::compat::PeaksAboveThreshold(v, rows, 100.0 * config.peaks.min_relative_magnitude);
  est.profile_variance = aoa::compat::ProfileVariance(v, std::max(1, config.grid.n_polar));
  est.rejected = aoa::RejectByVariance(est.profile_variance, config.variance_threshold);
  est.plane_azimuth_deg = est.azimuth_deg;
  est.origin_m = ApertureCentroidM(aperture);  // a plane wave's, whatever the reference calls it
  return est;
}

BearingEstimate EstimateFromProfile(const LinkAperture& aperture, const BearingConfig& config,
                                    aoa::AoaProfile profile) {
  BearingEstimate est;
  est.status = aperture.status;
  est.detail = aperture.detail;
  if (aperture.status != BearingStatus::kOk) return est;
  const ProfileSetup setup = BearingProfileSetup(config);
  const aoa::ProfileOptions& options = setup.options;
  est.profile = std::move(profile);
  aoa::AoaProfile azimuth_profile;
  switch (config.method) {
    case SteeringMethod::kPlanar:
      azimuth_profile = est.profile;
      break;
    case SteeringMethod::kPlanarFreeScale: {
      const aoa::AngleGrid& grid = setup.grid;
      azimuth_profile.grid = grid;
      azimuth_profile.grid.n_polar = 1;
      azimuth_profile.grid.polar_min_deg = azimuth_profile.grid.polar_max_deg = 90.0;
      azimuth_profile.values.assign(static_cast<std::size_t>(grid.n_azimuth), 0.0);
      for (int k = 0; k < grid.n_polar; ++k) {
        for (int i = 0; i < grid.n_azimuth; ++i) {
          azimuth_profile.values[i] = std::max(azimuth_profile.values[i], est.profile.At(i, k));
        }
      }
      break;
    }
    case SteeringMethod::kSpatial:
      break;
  }

  if (config.method == SteeringMethod::kSpatial) {
    est.top_peaks = aoa::FindTopPeaks(est.profile, config.peaks);
    est.profile_variance = aoa::ProfileVariance(est.profile, aoa::VarianceDomain::kFull);
  } else {
    est.top_peaks = aoa::FindTopPeaks(azimuth_profile, config.peaks);
    if (config.variance_domain == aoa::VarianceDomain::kSphere) {
      // The spread of the whole-sphere profile, as the published revision measured it (θ 0..180°).
      aoa::ProfileOptions sphere = options;
      sphere.dimension = aoa::ProfileDimension::kSpatial;
      const aoa::AoaProfile full =
          aoa::ComputeProfile(aperture.data, aoa::FullSphereGrid(config.grid.n_azimuth, 180), sphere);
      est.profile_variance = aoa::ProfileVariance(full, aoa::VarianceDomain::kFull);
    } else if (config.variance_domain == aoa::VarianceDomain::kFull) {
      est.profile_variance = aoa::ProfileVariance(est.profile, aoa::VarianceDomain::kFull);
    } else {
      est.profile_variance = aoa::ProfileVariance(azimuth_profile, aoa::VarianceDomain::kAzimuth);
    }
  }
  if (est.top_peaks.empty()) {
    const aoa::AoaProfile& p = config.method == SteeringMethod::kSpatial ? est.profile : azimuth_profile;
    est.top_peaks.push_back(aoa::FindMaximum(p));
  }
  est.azimuth_deg = est.top_peaks.front().azimuth_deg;
  est.polar_deg = config.method == SteeringMethod::kSpatial ? est.top_peaks.front().polar_deg : 90.0;
  est.peaks_above_threshold = static_cast<int>(est.top_peaks.size());
  est.rejected = aoa::RejectByVariance(est.profile_variance, config.variance_threshold);
  est.plane_azimuth_deg = est.azimuth_deg;
  est.origin = BearingOrigin::kApertureCentroid;
  est.origin_m = ApertureCentroidM(aperture);
  if (config.origin != BearingOrigin::kApertureCentroid) RefineNearField(aperture, config, options, est);
  return est;
}

TrueBearing BearingBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  const Eigen::Vector3d d = to - from;
  TrueBearing b;
  b.azimuth_deg = RadToDeg(std::atan2(d.y(), d.x()));
  b.polar_deg = 90.0 - RadToDeg(std::atan2(d.z(), std::hypot(d.x(), d.y())));
  return b;
}

Eigen::Vector3d ApertureCentroidM(const LinkAperture& aperture) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& d : aperture.data.displacement_m) sum += d;
  return aperture.data.displacement_m.empty()
             ? sum
             : Eigen::Vector3d(sum / static_cast<double>(aperture.data.displacement_m.size()));
}

}  // namespace wsr::pipeline
