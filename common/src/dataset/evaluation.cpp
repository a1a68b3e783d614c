#include "wsr/dataset/evaluation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>

#include "wsr/core/angles.hpp"
#include "wsr/core/error.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/dataset/team.hpp"

namespace wsr::dataset {

void RecordEstimate(const pipeline::LinkAperture& aperture, const pipeline::BearingEstimate& est, bool keep_profile,
                    Sample& s) {
  s.status = est.status;
  s.detail = est.detail;
  s.packets_forward = aperture.packets_forward;
  s.packets_reverse = aperture.packets_reverse;
  s.packets_paired = aperture.pairs;
  s.packets_used = aperture.packets_used;
  s.aperture_centroid_m = pipeline::ApertureCentroidM(aperture);
  if (est.status != pipeline::BearingStatus::kOk) return;
  s.estimated_azimuth_deg = est.azimuth_deg;
  s.estimated_elevation_deg = est.elevation_deg();
  s.profile_variance = est.profile_variance;
  s.profile_channels = est.profile.channels_computed;
  s.rejected = est.rejected;
  s.top_peaks = est.top_peaks;
  s.peaks_above_threshold = est.peaks_above_threshold;
  s.origin = est.origin;
  s.bearing_origin_m = est.origin_m;
  if (est.origin == pipeline::BearingOrigin::kEndPose) {
    // The truth from where the estimate measures: the start plus the end's displacement (the same
    // frame assumption as the rays').
    const pipeline::TrueBearing truth =
        pipeline::BearingBetween(s.rx_start_position_m + s.bearing_origin_m, s.neighbour_position_m);
    s.groundtruth_azimuth_deg = truth.azimuth_deg;
    s.groundtruth_polar_deg = truth.polar_deg;
    s.groundtruth_range_m = (s.neighbour_position_m - s.rx_start_position_m - s.bearing_origin_m).norm();
  }
  s.plane_azimuth_deg = est.plane_azimuth_deg;
  s.estimated_range_m = est.estimated_range_m;
  s.range_sigma_m = est.range_sigma_m;
  s.range_resolved = est.range_resolved;
  s.azimuth_error_deg = WrapDeg180(s.groundtruth_azimuth_deg - est.azimuth_deg);
  s.range_error_m = s.estimated_range_m - s.groundtruth_range_m;
  if (est.near_field.valid) s.near_field = est.near_field;
  if (keep_profile) s.profile = est.profile;
  const double horizontal_m = HorizontalRangeM(s);
  if (std::isfinite(horizontal_m)) {
    const double az = DegToRad(s.estimated_azimuth_deg);
    const Eigen::Vector2d start = s.neighbour_position_m.head<2>() - s.bearing_origin_m.head<2>() -
                                  horizontal_m * Eigen::Vector2d(std::cos(az), std::sin(az));
    s.single_neighbour_error_m = (start - s.rx_start_position_m.head<2>()).norm();
  }
}

double HorizontalRangeM(const Sample& s) {
  if (!s.range_resolved || !s.near_field || !std::isfinite(s.estimated_range_m)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return s.estimated_range_m * std::sin(DegToRad(s.near_field->polar_deg));
}

RunResult EvaluateRun(const RunFiles& run, const DatasetConfig& config, const EvalOptions& options) {
  RunResult result;
  result.files = run;
  const auto traj_it = run.trajectories.find(options.displacement);
  if (traj_it == run.trajectories.end()) {
    throw InputError(run.dir + ": run " + run.run + " has no " + ToString(options.displacement) + " trajectory");
  }
  // The logs, the ground truth and who is who; the truth is the bearing from the mocap start pose
  // (the released convention).
  const RunTeam rt = ReadRunTeam(run, config, options.bearing.motion_threshold_m);
  trajectory::TrajectoryReport traj_report;
  const std::vector<trajectory::PoseSample> poses = trajectory::ApplyAntennaOffset(
      trajectory::ReadTrajectoryFile(traj_it->second, options.displacement, &traj_report),
      AntennaOffsetOf(config, options.displacement));
  const std::string& mocap_path = run.trajectories.at(trajectory::TrajectoryFormat::kMocap);
  auto report_order = [&](const std::string& path, const trajectory::TrajectoryReport& rep) {
    if (rep.rows_out_of_order == 0) return;
    result.problems.push_back(path + ": " + std::to_string(rep.rows_out_of_order) + " of " + std::to_string(rep.rows) +
                              " rows out of time order (first at line " + std::to_string(rep.first_out_of_order_line) +
                              "); sorted by time");
  };
  report_order(traj_it->second, traj_report);
  // What reading the logs skipped, the neighbours' as well as this robot's.
  if (auto d = csi::DescribeIssues(rt.rx)) result.problems.push_back(run.rx_csi_path + ": " + *d);
  for (std::size_t i = 0; i < run.neighbours.size() && i < rt.neighbours.size(); ++i) {
    if (auto d = csi::DescribeIssues(rt.neighbours[i]))
      result.problems.push_back(run.neighbours[i].csi_path + ": " + *d);
  }
  if (mocap_path != traj_it->second) report_order(mocap_path, rt.mocap_report);
  const Eigen::Vector3d rx_start = *rt.team.truth_origin_m;
  const Eigen::Vector3d est_start = StartOfMotion(poses, options.bearing.motion_threshold_m);
  const GroundTruth& gt = rt.groundtruth;
  const std::vector<csi::CsiRecord>& rx_records = rt.rx.records;

  pipeline::BearingConfig bearing = options.bearing;
  if (options.channel_from_groundtruth) bearing.channel = gt.channel;

  for (std::size_t n = 0; n < run.neighbours.size(); ++n) {
    const NeighbourFiles& nf = run.neighbours[n];
    Sample s;
    s.set = run.set;
    s.location = run.location;
    s.run = run.run;
    s.neighbour = nf.name;
    s.rx_id = gt.rx_id;
    s.nlos = run.nlos();
    s.rx_start_position_m = rx_start;
    s.estimated_start_position_m = est_start;
    const TeamNeighbour& member = rt.team.neighbours[n];
    if (!member.position_m) {
      result.problems.push_back(nf.name + ": no ground-truth position in " + run.groundtruth_path + "; skipped");
      continue;
    }
    s.neighbour_position_m = *member.position_m;
    const std::optional<csi::MacAddress>& mac = member.mac;
    if (!mac) {
      s.status = pipeline::BearingStatus::kNoPairs;
      s.detail = "cannot identify " + nf.name + "'s MAC: no records pair with " + nf.csi_path;
      result.problems.push_back(nf.name + ": " + s.detail);
      result.samples.push_back(s);
      continue;
    }
    s.mac = csi::FormatMac(*mac);
    const pipeline::TrueBearing truth = pipeline::BearingBetween(rx_start, s.neighbour_position_m);
    s.groundtruth_azimuth_deg = truth.azimuth_deg;
    s.groundtruth_polar_deg = truth.polar_deg;
    s.groundtruth_range_m = (s.neighbour_position_m - rx_start).norm();

    const auto t_begin = std::chrono::steady_clock::now();
    const pipeline::LinkAperture aperture =
        pipeline::BuildLinkAperture(channel::FilterByMac(rx_records, *mac),
                                    channel::FilterByMac(rt.neighbours[n].records, rt.team.rx_mac), poses, bearing);
    const pipeline::BearingEstimate est = pipeline::EstimateBearing(aperture, bearing);
    s.compute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_begin).count();
    RecordEstimate(aperture, est, options.keep_profiles, s);
    if (est.status != pipeline::BearingStatus::kOk) {
      result.problems.push_back(nf.name + ": " + ToString(est.status) + ": " + est.detail);
    }
    result.samples.push_back(std::move(s));
  }
  std::vector<const Sample*> ptrs;
  for (const Sample& s : result.samples) ptrs.push_back(&s);
  result.localization = LocalizeFromSamples(ptrs, localization::LocalizationOptions{}, RayOriginFor(options.bearing));
  result.localization.set = run.set;
  result.localization.location = run.location;
  result.localization.run = run.run;
  result.localization.nlos = run.nlos();
  return result;
}

RunLocalization LocalizeFromSamples(const std::vector<const Sample*>& samples,
                                    const localization::LocalizationOptions& options, RayOrigin origin) {
  RunLocalization loc;
  std::vector<localization::BearingRay> rays;
  Eigen::Vector2d truth(0, 0);
  std::set<std::string> runs;
  int n_truth = 0;
  for (const Sample* s : samples) {
    if (!runs.count(s->set + "/" + s->run)) {
      runs.insert(s->set + "/" + s->run);
      truth += s->rx_start_position_m.head<2>();
      ++n_truth;
    }
    if (s->status != pipeline::BearingStatus::kOk || s->rejected) continue;
    localization::BearingRay ray{s->neighbour_position_m.head<2>(), DegToRad(s->estimated_azimuth_deg),
                                 localization::RayWeight(s->profile_variance)};
    // The truth refers to the start pose; the bearing was measured from the aperture centroid.
    if (origin == RayOrigin::kApertureCentroid) ray.origin_offset_m = s->aperture_centroid_m.head<2>();
    if (origin == RayOrigin::kEstimateOrigin) ray.origin_offset_m = s->bearing_origin_m.head<2>();
    // A resolved range (from the estimate's own origin) constrains the position along the ray too.
    if (origin == RayOrigin::kEstimateOrigin && std::isfinite(HorizontalRangeM(*s))) {
      ray.range_m = HorizontalRangeM(*s);
      ray.range_sigma_m = s->range_sigma_m;
    }
    rays.push_back(ray);
  }
  if (n_truth > 0) loc.rx_true_m = truth / n_truth;
  const localization::LocalizationResult r = localization::IntersectRays(rays, options);
  loc.ok = r.ok;
  loc.status = r.ok ? "ok" : r.status;
  loc.rays_used = r.rays_used;
  loc.ranges_used = r.ranges_used;
  if (r.ok) {
    loc.rx_est_m = r.position_m;
    loc.error_m = (r.position_m - loc.rx_true_m).norm();
  }
  return loc;
}

std::vector<RunLocalization> ProtocolLocalizations(const std::vector<RunResult>& runs, int min_rays_exclusive,
                                                   RayOrigin origin) {
  // (nlos, rx_id) → set → runs of that location in time order.
  std::map<std::pair<bool, int>, std::map<std::string, std::vector<const RunResult*>>> groups;
  for (const RunResult& r : runs) {
    if (r.samples.empty()) continue;
    groups[{r.files.nlos(), r.samples.front().rx_id}][r.files.set].push_back(&r);
  }
  std::vector<RunLocalization> out;
  for (auto& [key, sets] : groups) {
    std::size_t max_runs = 0;
    for (auto& [set, list] : sets) {
      std::sort(list.begin(), list.end(),
                [](const RunResult* a, const RunResult* b) { return a->files.run < b->files.run; });
      max_runs = std::max(max_runs, list.size());
    }
    for (std::size_t i = 0; i < max_runs; ++i) {
      std::vector<const Sample*> samples;
      std::string set_names;
      std::string location;
      for (auto& [set, list] : sets) {
        if (i >= list.size()) continue;
        set_names += (set_names.empty() ? "" : "+") + set;
        location = list[i]->files.location;
        for (const Sample& s : list[i]->samples) samples.push_back(&s);
      }
      int kept = 0;
      for (const Sample* s : samples) kept += s->status == pipeline::BearingStatus::kOk && !s->rejected;
      RunLocalization loc;
      if (kept > min_rays_exclusive) {
        loc = LocalizeFromSamples(samples, localization::LocalizationOptions{}, origin);
      } else {
        loc.status = "only " + std::to_string(kept) + " kept rays (the protocol needs more than " +
                     std::to_string(min_rays_exclusive) + ")";
        loc.rays_used = kept;
      }
      loc.set = set_names;
      loc.location = "rx" + std::to_string(key.second);
      loc.run = std::to_string(i + 1);
      loc.nlos = key.first;
      out.push_back(loc);
    }
  }
  return out;
}

}  // namespace wsr::dataset
