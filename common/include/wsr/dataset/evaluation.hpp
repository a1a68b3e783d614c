#pragma once
// Offline evaluation on the published dataset layout: bearings for every (run, neighbour) against
// the motion-capture ground truth, and localization per run and by the published protocol.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "wsr/aoa/peaks.hpp"
#include "wsr/dataset/dataset_layout.hpp"
#include "wsr/localization/ray_intersection.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

namespace wsr::dataset {

struct EvalOptions {
  trajectory::TrajectoryFormat displacement = trajectory::TrajectoryFormat::kT265;
  pipeline::BearingConfig bearing;  // channel is taken from each location's groundtruth file
  bool channel_from_groundtruth = true;
  bool keep_profiles = false;  // keep each sample's profile (for PNG / profile output)
};

struct Sample {
  std::string set, location, run, neighbour, mac;
  int rx_id = 0;
  bool nlos = false;
  pipeline::BearingStatus status = pipeline::BearingStatus::kOk;
  std::string detail;
  double groundtruth_azimuth_deg = 0.0;
  double groundtruth_polar_deg = 90.0;
  double estimated_azimuth_deg = 0.0;
  double estimated_elevation_deg = 0.0;
  double azimuth_error_deg = 0.0;  // wrap(true − estimate), ∈ [−180, 180)
  double profile_variance = 1.0;
  int profile_channels = 0;  // channel profiles summed: 30 subcarriers, or fewer eigen-channels
  bool rejected = true;
  int peaks_above_threshold = 0;
  std::vector<aoa::ProfilePeak> top_peaks;
  std::size_t packets_forward = 0, packets_reverse = 0, packets_paired = 0, packets_used = 0;
  double compute_ms = 0.0;
  Eigen::Vector3d neighbour_position_m{0, 0, 0};
  Eigen::Vector3d rx_start_position_m{0, 0, 0};         // mocap, start of motion
  Eigen::Vector3d estimated_start_position_m{0, 0, 0};  // in the displacement's own frame
  // Mean antenna displacement over the packets used, from the start pose (displacement frame): the
  // point a plane-wave fit measures the bearing from.
  Eigen::Vector3d aperture_centroid_m{0, 0, 0};
  // The point the estimate refers to (BearingEstimate::origin_m, from the start pose, displacement
  // frame) and which one it is.
  pipeline::BearingOrigin origin = pipeline::BearingOrigin::kApertureCentroid;
  Eigen::Vector3d bearing_origin_m{0, 0, 0};
  double plane_azimuth_deg = 0.0;  // the plane-wave bearing (from the aperture centroid)
  // Range from the origin (m), its 1σ (m) and whether the data resolve it (NaN / false without a
  // near-field search); the ground-truth distance from the mocap start pose and the error
  // (estimate − truth).
  double estimated_range_m = std::numeric_limits<double>::quiet_NaN();
  double range_sigma_m = std::numeric_limits<double>::quiet_NaN();
  bool range_resolved = false;
  double groundtruth_range_m = 0.0;
  double range_error_m = std::numeric_limits<double>::quiet_NaN();
  // Resolved range only: the start position from this neighbour alone (its known position minus the
  // bearing and horizontal range), its distance from the truth (m); NaN otherwise.
  double single_neighbour_error_m = std::numeric_limits<double>::quiet_NaN();
  std::optional<aoa::AoaProfile> profile;
  std::optional<aoa::NearFieldEstimate> near_field;  // the near-field search (ridge), when run
};

struct RunLocalization {
  std::string set, location, run;  // for protocol trials: sets joined with '+', run = index
  bool ok = false;
  std::string status;
  Eigen::Vector2d rx_true_m{0, 0};
  Eigen::Vector2d rx_est_m{0, 0};
  double error_m = 0.0;
  int rays_used = 0;
  int ranges_used = 0;  // rays whose resolved range entered the solve
  bool nlos = false;
};

struct RunResult {
  RunFiles files;
  std::vector<Sample> samples;
  RunLocalization localization;
  std::vector<std::string> problems;  // per-neighbour problems, already reflected in sample status
};

// Copies an aperture's packet counts and an estimate's results into 's'; the error uses the
// ground truth already in 's' (from the start pose; for an end_pose estimate it is recomputed from
// the start plus the estimate's origin offset). 'keep_profile' also stores the profile.
void RecordEstimate(const pipeline::LinkAperture& aperture, const pipeline::BearingEstimate& est, bool keep_profile,
                    Sample& s);

// The horizontal range of a sample's resolved near-field estimate (m): its range times the sine of
// the near-field polar angle (for planar_free_scale partly the aperture scale); NaN without one.
double HorizontalRangeM(const Sample& s);

// Evaluates one run. Throws InputError (naming the file) when the run cannot be evaluated at all:
// unreadable rx log, missing trajectory or ground truth.
RunResult EvaluateRun(const RunFiles& run, const DatasetConfig& config, const EvalOptions& options);

// Where a bearing's ray starts. The published toolbox casts it from the start pose; a plane-wave fit
// measures from the aperture centroid (ApertureCentroidM), which is ours unless in compat mode.
// kEstimateOrigin: from each sample's bearing_origin_m (the centroid, start or end pose the estimate
// refers to).
enum class RayOrigin { kStartPose, kApertureCentroid, kEstimateOrigin };
inline RayOrigin RayOriginFor(const pipeline::BearingConfig& bearing) {
  return bearing.compat ? RayOrigin::kStartPose : RayOrigin::kEstimateOrigin;
}

// Localization from a set of samples (rays from accepted, valid bearings, with their resolved
// ranges); the position estimated is the start pose's either way.
RunLocalization LocalizeFromSamples(const std::vector<const Sample*>& samples,
                                    const localization::LocalizationOptions& options, RayOrigin origin);

// The published protocol: the i-th run of each location (by rx_id), combined across the sets of the
// same class (LOS A+B, NLOS A+B+C), rays kept when not rejected, a trial needing more than
// 'min_rays_exclusive' kept rays.
std::vector<RunLocalization> ProtocolLocalizations(const std::vector<RunResult>& runs, int min_rays_exclusive = 5,
                                                   RayOrigin origin = RayOrigin::kApertureCentroid);

}  // namespace wsr::dataset
