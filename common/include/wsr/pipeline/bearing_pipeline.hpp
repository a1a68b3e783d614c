#pragma once
// From one link's records and the moving robot's trajectory to a bearing: pairing, CFO-free channel,
// displacement at packet times, profile, peaks, variance. Stages are separate functions so that the
// services can run them in different processes (pairing-service builds apertures, aoa-engine
// estimates).

#include <array>
#include <complex>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wsr/aoa/bartlett_profile.hpp"
#include "wsr/aoa/near_field.hpp"
#include "wsr/aoa/peaks.hpp"
#include "wsr/channel/pairing.hpp"
#include "wsr/csi/csi_record.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::pipeline {

// How the steering is set up.
enum class SteeringMethod {
  // Planar motion, 3D steering over a polar window around the horizon: sinθ acts as a free aperture
  // scale that absorbs odometry scale error (the default for ground robots).
  kPlanarFreeScale,
  kPlanar,   // planar motion, u = (cosφ, sinφ, 0): exact when displacement is exact
  kSpatial,  // 3D motion (drones): full sphere, elevation reported
};
// The names of the config vocabulary (docs/configuration.md): "planar_free_scale", "planar", "spatial".
const char* ToString(SteeringMethod m);

enum class SubcarrierMode {
  kCentre,            // one interpolated centre value per packet
  kAllSlopeRemoved,   // 30 subcarriers with the per-packet delay slope removed, profiles summed
  kAllTrueFrequency,  // 30 raw subcarrier products, each steered at its true frequency, summed
};
const char* ToString(SubcarrierMode m);  // "centre", "all_slope_removed", "all_true_frequency"

// The point the reported bearing (and range) is measured from.
enum class BearingOrigin {
  // The antenna at the start of the motion window (the dataset's ground truth and the published
  // metric): near-field steering from there, with a range estimate.
  kStartPose,
  kEndPose,  // the antenna at the last packet used (where the robot is when the bearing is out)
  // The plane-wave fit's own origin, the aperture centroid (ApertureCentroidM): no range. The
  // default: on the real data the start-pose bearings are better in LOS but worse in NLOS
  // (docs/accuracy.md, "Near-field bearings").
  kApertureCentroid,
};
// Config vocabulary: "start_pose", "end_pose", "aperture_centroid".
const char* ToString(BearingOrigin o);

struct BearingConfig {
  bool compat = false;  // reproduce the published toolbox (grid, κ, elevation sign, variance, peaks)
  int channel = 108;    // 5 GHz channel number; the steering frequency follows from it
  SteeringMethod method = SteeringMethod::kPlanarFreeScale;
  // All 30 subcarriers with each packet's delay slope removed: frequency diversity against multipath
  // (with exact displacement it lowers the NLOS median error on the real data; docs/accuracy.md).
  SubcarrierMode subcarriers = SubcarrierMode::kAllSlopeRemoved;
  aoa::AngleGrid grid = aoa::FullSphereGrid(360, 180);
  // kPlanarFreeScale polar window: sinθ ≥ sin 65° = 0.906 absorbs odometry scale errors up to ~10 %
  // (the T265's is ~4 %) without letting the fit wander further.
  double planar_polar_min_deg = 65.0;
  double planar_polar_max_deg = 115.0;
  aoa::PeakOptions peaks;
  double variance_threshold = 0.9;  // τ
  // The subcarriers' profile over its leading eigen-channels: every cell of the normalized profile
  // within this fraction of its maximum of the all-subcarrier sum (aoa/channel_compression.hpp). On
  // the real data 5–17 of 30 channels; no bearing, peak list or rejection changed (docs/performance.md).
  // 0 = every subcarrier.
  double profile_tolerance = 0.01;
  // Where the profile variance is measured for planar methods: the azimuth marginal (the paper's 2D
  // metric) or the whole steered (φ, θ) grid.
  aoa::VarianceDomain variance_domain = aoa::VarianceDomain::kAzimuth;
  int min_packets = 50;  // fewer usable pairs → kTooFewPackets
  int max_packets = 0;   // 0 = no cap; else keep this many, evenly spread over the window
  double motion_threshold_m = 0.006;
  int threads = 1;
  // Where the bearing is measured from; start/end pose add the near-field (range) search around the
  // plane-wave peak. Ignored in compat mode (the plane wave, as the reference).
  BearingOrigin origin = BearingOrigin::kApertureCentroid;
  aoa::NearFieldSearch near_field;  // range grid and search windows (polar limits are set per method)
};

// The published toolbox's settings (its config_files/dataset.json), the starting point of compat
// runs: compat on, at most 1500 packets, at least 1, top-5 peaks at 40 % and 4° apart.
BearingConfig CompatBearingConfig();

// Failure reasons a caller reports per link; kOk means the estimate is valid.
enum class BearingStatus {
  kOk,
  kNoForwardPackets,  // no record from the neighbour in my log
  kNoReversePackets,  // no record from me in the neighbour's log
  kNoPairs,           // records on both sides but no common packet id (or timestamp, for stock logs)
  kTooFewPackets,     // pairs, but fewer than min_packets inside the motion window
  kNoMotion,          // the trajectory never leaves its start position
  kTrajectoryGap,     // the trajectory does not cover the packets' time span
};
const char* ToString(BearingStatus s);

// The aperture of one link and how it was built.
struct LinkAperture {
  BearingStatus status = BearingStatus::kOk;
  std::string detail;
  aoa::ApertureData data;
  std::vector<double> packet_times_s;
  Eigen::Vector3d start_position_m{0, 0, 0};  // antenna position at the start of the motion window
  std::size_t packets_forward = 0;
  std::size_t packets_reverse = 0;
  std::size_t pairs = 0;
  std::size_t packets_used = 0;
  channel::PairingStats pairing;
};

// Mean antenna displacement over the packets used, from the start pose (trajectory frame). A
// plane-wave fit over an aperture measures the bearing from this point (it linearises |q − p_t| about
// it), not from the start pose: at 4 m a 1 m semicircle puts them 3–6° apart, so rays for
// localization are cast from here (docs/accuracy.md).
Eigen::Vector3d ApertureCentroidM(const LinkAperture& aperture);

// Pairs forward/reverse (records already filtered to this link) by packet id — or by timestamp when
// either side is a stock-format log without ids (synchronized clocks assumed) — selects the pairs
// inside the trajectory's motion window, interpolates displacement and forms channel values.
LinkAperture BuildLinkAperture(const std::vector<csi::CsiRecord>& forward, const std::vector<csi::CsiRecord>& reverse,
                               const std::vector<trajectory::PoseSample>& trajectory, const BearingConfig& config);

// One pair's channel value and where the antenna was when it was received.
struct PairedPacket {
  double t_s = 0.0;
  std::array<std::complex<double>, 30> product{};  // F[s]·R[s]
  // Antenna position at t_s (trajectory frame), NaN outside the trajectory: set by PositionPackets.
  Eigen::Vector3d position_m = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

// Sets every packet's position_m to InterpolatePosition('trajectory', t_s) ('trajectory' sorted by
// time): what the pairing-service ships with each pair, and what the offline path does the same way.
void PositionPackets(const std::vector<trajectory::PoseSample>& trajectory, std::vector<PairedPacket>* packets);

// The pairs of 'pairing' (indices into 'forward' / 'reverse') as channel products F·R, in its order,
// each positioned over 'trajectory' (sorted by time; PositionPackets).
std::vector<PairedPacket> PairedPackets(const channel::PairingResult& pairing,
                                        const std::vector<csi::CsiRecord>& forward,
                                        const std::vector<csi::CsiRecord>& reverse,
                                        const std::vector<trajectory::PoseSample>& trajectory);

// The same from already paired and positioned packets (used by the services, where pairing happens in
// another process): 'trajectory' gives the motion window and its start position; each packet's
// displacement is its position_m minus that start (a packet without a position is skipped).
LinkAperture BuildApertureFromPairs(const std::vector<PairedPacket>& packets,
                                    const std::vector<trajectory::PoseSample>& trajectory, const BearingConfig& config);

// The pieces of an aperture, one packet at a time (what BuildApertureFromPairs and StreamingBearing share):
// the channels' wavenumbers (rad/m, one per channel value), a pair's channel values in that order, and its
// displacement from the motion start (time motion_start_s, position start_position_m).
std::vector<double> ChannelWavenumbers(const BearingConfig& config);
void ChannelValues(const PairedPacket& packet, const BearingConfig& config, std::vector<std::complex<double>>* values);
Eigen::Vector3d PacketDisplacementM(const PairedPacket& packet, double motion_start_s,
                                    const Eigen::Vector3d& start_position_m);

struct BearingEstimate {
  BearingStatus status = BearingStatus::kOk;
  std::string detail;
  double azimuth_deg = 0.0;  // CCW from +x of the trajectory frame
  double polar_deg = 90.0;   // polar angle from +z (90° = horizon)
  double elevation_deg() const { return 90.0 - polar_deg; }
  double profile_variance = 1.0;
  bool rejected = true;
  std::vector<aoa::ProfilePeak> top_peaks;
  int peaks_above_threshold = 0;
  aoa::AoaProfile profile;  // the plane-wave profile (top_peaks are its peaks, from the centroid)
  // The origin the bearing refers to, and that point relative to the start pose (trajectory frame).
  BearingOrigin origin = BearingOrigin::kApertureCentroid;
  Eigen::Vector3d origin_m{0, 0, 0};
  double plane_azimuth_deg = 0.0;  // the plane-wave bearing (from the aperture centroid)
  // Distance from the origin to the neighbour (m) and its 1σ (m); NaN when not estimated
  // (aperture_centroid, compat). range_resolved: the data tell the range (near_field.hpp).
  double estimated_range_m = std::numeric_limits<double>::quiet_NaN();
  double range_sigma_m = std::numeric_limits<double>::quiet_NaN();
  bool range_resolved = false;
  aoa::NearFieldEstimate near_field;  // the search's result and ridge (empty without it)
};

// Profile, peaks and variance of a built aperture.
BearingEstimate EstimateBearing(const LinkAperture& aperture, const BearingConfig& config);

// The grid and options of the bearing profile of a non-compat 'config' (the method's steering; the
// free-scale polar window): what EstimateBearing computes, and what a StreamingBearing sums.
struct ProfileSetup {
  aoa::AngleGrid grid;
  aoa::ProfileOptions options;
};
ProfileSetup BearingProfileSetup(const BearingConfig& config);

// EstimateBearing from an already computed profile of 'aperture' over BearingProfileSetup(config),
// normalized to its maximum: peaks, variance, the near-field refinement (non-compat configs).
BearingEstimate EstimateFromProfile(const LinkAperture& aperture, const BearingConfig& config, aoa::AoaProfile profile);

// Ground-truth bearing from 'from' to 'to' in degrees: azimuth CCW from +x, polar angle from +z.
struct TrueBearing {
  double azimuth_deg = 0.0;
  double polar_deg = 90.0;
};
TrueBearing BearingBetween(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

}  // namespace wsr::pipeline
