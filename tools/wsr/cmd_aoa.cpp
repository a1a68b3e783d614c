// wsr aoa — bearings for every neighbour of one recorded run, given as files.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "bearing_options.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "plot.hpp"
#include "results_json.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/error.hpp"
#include "wsr/csi/dat_io.hpp"
#include "wsr/dataset/team.hpp"

namespace wsr::cli {
namespace {

namespace fs = std::filesystem;

struct AoaArgs {
  std::string rx_csi;
  std::vector<std::string> tx_csi;  // NAME=FILE
  std::string trajectory;           // FORMAT:FILE
  std::string rx_mac;
  std::vector<std::string> tx_mac;     // NAME=MAC
  std::vector<std::string> positions;  // NAME=x,y,z
  std::string groundtruth;             // groundtruth_positions.json
  std::string truth_trajectory;        // mocap CSV: the truth's origin
  std::string profile_out;
  std::string png_dir;
  std::string json_out;
  BearingFlags bearing;
};

std::pair<std::string, std::string> SplitAt(const std::string& s, char sep, const std::string& flag) {
  const auto p = s.find(sep);
  if (p == std::string::npos || p == 0 || p + 1 == s.size()) {
    throw InputError(flag + ": expected NAME" + std::string(1, sep) + "VALUE, got '" + s + "'");
  }
  return {s.substr(0, p), s.substr(p + 1)};
}

// The moving robot in the ground truth's frame (motion capture): --truth-trajectory, else the run's
// rx_trajectory_<run>_.csv beside --rx-csi (the published layout) unless the displacement is mocap
// itself. Empty: none (the displacement then stands for it).
std::vector<trajectory::PoseSample> ReadTruthTrajectory(const AoaArgs& a, trajectory::TrajectoryFormat displacement) {
  std::string path = a.truth_trajectory;
  if (path.empty() && displacement != trajectory::TrajectoryFormat::kMocap) {
    const auto run = dataset::RunFilesOf(a.rx_csi);
    if (run && run->trajectories.count(trajectory::TrajectoryFormat::kMocap))
      path = run->trajectories.at(trajectory::TrajectoryFormat::kMocap);
  }
  if (path.empty()) return {};
  return trajectory::ApplyAntennaOffset(trajectory::ReadTrajectoryFile(path, trajectory::TrajectoryFormat::kMocap),
                                        dataset::DefaultAntennaOffset(trajectory::TrajectoryFormat::kMocap));
}

void RunAoa(const AoaArgs& a) {
  const OfflineSettings offline = MakeOfflineConfig(a.bearing);
  pipeline::BearingConfig config = offline.bearing;
  const auto [fmt_name, traj_path] = SplitAt(a.trajectory, ':', "--trajectory");
  const auto format = trajectory::ParseTrajectoryFormat(fmt_name);
  if (!format) throw InputError("--trajectory: unknown format '" + fmt_name + "' (mocap, t265, odom, generic)");

  std::map<std::string, Eigen::Vector3d> positions;
  if (!a.groundtruth.empty()) {
    const dataset::GroundTruth gt = dataset::ReadGroundTruth(a.groundtruth);
    positions = gt.neighbour_positions_m;
    if (!offline.channel_given) config.channel = gt.channel;
  }
  for (const std::string& p : a.positions) {
    const auto [name, xyz] = SplitAt(p, '=', "--neighbour-position");
    double x, y, z;
    char tail;
    if (std::sscanf(xyz.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &tail) != 3) {
      throw InputError("--neighbour-position " + name + ": expected x,y,z in metres, got '" + xyz + "'");
    }
    positions[name] = Eigen::Vector3d(x, y, z);
  }

  const csi::DatReadResult rx = csi::ReadDatFile(a.rx_csi);
  if (auto d = csi::DescribeIssues(rx)) std::fprintf(stderr, "wsr aoa: %s: %s\n", a.rx_csi.c_str(), d->c_str());
  const Eigen::Vector3d offset = offline.antenna_offset_m.value_or(dataset::DefaultAntennaOffset(*format));
  trajectory::TrajectoryReport report;
  const std::vector<trajectory::PoseSample> poses =
      trajectory::ApplyAntennaOffset(trajectory::ReadTrajectoryFile(traj_path, *format, &report), offset);
  if (report.rows_out_of_order) {
    std::fprintf(stderr, "wsr aoa: %s: %zu rows out of time order (first at line %zu); sorted by time\n",
                 traj_path.c_str(), report.rows_out_of_order, report.first_out_of_order_line);
  }
  const std::vector<trajectory::PoseSample> truth = ReadTruthTrajectory(a, *format);

  std::vector<std::pair<std::string, csi::DatReadResult>> tx;
  for (const std::string& t : a.tx_csi) {
    const auto [name, path] = SplitAt(t, '=', "--tx-csi");
    tx.emplace_back(name, csi::ReadDatFile(path));
    if (auto d = csi::DescribeIssues(tx.back().second)) {
      std::fprintf(stderr, "wsr aoa: %s: %s\n", path.c_str(), d->c_str());
    }
  }
  if (tx.empty()) throw InputError("--tx-csi: at least one NAME=FILE is needed");
  dataset::TeamInputs inputs;
  inputs.rx_log = &rx.records;
  for (const auto& [name, log] : tx) inputs.neighbour_logs.emplace_back(name, &log.records);
  if (!a.rx_mac.empty()) {
    const auto m = csi::ParseMac(a.rx_mac);
    if (!m) throw InputError("--rx-mac: not a MAC address: '" + a.rx_mac + "'");
    inputs.rx_mac = *m;
  }
  for (const std::string& t : a.tx_mac) {
    const auto [name, mac] = SplitAt(t, '=', "--tx-mac");
    const auto m = csi::ParseMac(mac);
    if (!m) throw InputError("--tx-mac " + name + ": not a MAC address: '" + mac + "'");
    inputs.neighbour_macs[name] = *m;
  }
  inputs.neighbour_positions_m = positions;
  // Without a trajectory in the truth's frame, the truth is measured from the displacement's own start.
  inputs.truth_trajectory = truth.empty() ? &poses : &truth;
  inputs.motion_threshold_m = config.motion_threshold_m;
  const dataset::Team team = dataset::ResolveTeam(inputs);
  const Eigen::Vector3d truth_start = *team.truth_origin_m;
  const Eigen::Vector3d start = dataset::StartOfMotion(poses, config.motion_threshold_m);

  nlohmann::json samples = nlohmann::json::array();
  std::vector<dataset::Sample> kept;
  if (!a.profile_out.empty()) fs::create_directories(a.profile_out);
  if (!a.png_dir.empty()) fs::create_directories(a.png_dir);
  for (std::size_t i = 0; i < tx.size(); ++i) {
    const auto& [name, log] = tx[i];
    const dataset::TeamNeighbour& member = team.neighbours[i];
    dataset::Sample s;
    s.neighbour = name;
    s.run = fs::path(a.rx_csi).stem().string();
    s.rx_start_position_m = truth_start;
    s.estimated_start_position_m = start;
    const std::optional<csi::MacAddress>& mac = member.mac;
    if (!mac) {
      s.status = pipeline::BearingStatus::kNoPairs;
      s.detail = "cannot identify " + name + "'s MAC (no records pair by id); give --tx-mac " + name + "=MAC";
      std::fprintf(stderr, "wsr aoa: %s: %s\n", name.c_str(), s.detail.c_str());
      samples.push_back(SampleToJson(s));
      continue;
    }
    s.mac = csi::FormatMac(*mac);
    const auto t0 = std::chrono::steady_clock::now();
    const pipeline::LinkAperture ap = pipeline::BuildLinkAperture(
        channel::FilterByMac(rx.records, *mac), channel::FilterByMac(log.records, team.rx_mac), poses, config);
    const pipeline::BearingEstimate est = pipeline::EstimateBearing(ap, config);
    s.compute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const bool has_truth = member.position_m.has_value();
    if (has_truth) {
      s.neighbour_position_m = *member.position_m;
      const pipeline::TrueBearing tb = pipeline::BearingBetween(truth_start, s.neighbour_position_m);
      s.groundtruth_azimuth_deg = tb.azimuth_deg;
      s.groundtruth_polar_deg = tb.polar_deg;
      s.groundtruth_range_m = (s.neighbour_position_m - truth_start).norm();
    }
    dataset::RecordEstimate(ap, est, /*keep_profile=*/false, s);
    if (est.status == pipeline::BearingStatus::kOk && (!a.profile_out.empty() || !a.png_dir.empty())) {
      ProfileFigure figure = MakeProfileFigure(est, config);
      figure.run = s.run;
      figure.neighbour = name;
      figure.displacement = fmt_name;
      if (has_truth) {
        figure.truth_azimuth_deg = s.groundtruth_azimuth_deg;
        figure.truth_elevation_deg = 90.0 - s.groundtruth_polar_deg;
      }
      if (!a.profile_out.empty()) {
        const std::string path = a.profile_out + "/" + name + "_profile.json";
        std::ofstream out(path);
        out << ProfileFigureToJson(figure).dump() << "\n";
        if (!out) throw InputError(path + ": write failed");
      }
      if (!a.png_dir.empty()) DrawProfilePng(figure, "", a.png_dir + "/" + name + "_profile.png");
      // With a near-field estimate also the bearing x range slice (NAME_range.png).
      if (!a.png_dir.empty()) {
        if (std::optional<RangeSliceFigure> slice = MakeRangeSlice(ap, est, config)) {
          slice->title = name + " " + s.run + " (" + fmt_name + "), origin " + ToString(est.origin);
          if (has_truth) {
            slice->truth_azimuth_deg = s.groundtruth_azimuth_deg;
            slice->truth_range_m = s.groundtruth_range_m;
          }
          DrawRangeSlicePng(*slice, a.png_dir + "/" + name + "_range.png");
        }
      }
    } else if (est.status != pipeline::BearingStatus::kOk) {
      std::fprintf(stderr, "wsr aoa: %s: %s: %s\n", name.c_str(), ToString(est.status), est.detail.c_str());
    }
    nlohmann::json j = SampleToJson(s);
    if (!has_truth) {
      j["groundtruth_azimuth_deg"] = nullptr;
      j["groundtruth_elevation_deg"] = nullptr;
      j["azimuth_error_deg"] = nullptr;
      if (j.contains("groundtruth_range_m")) j["groundtruth_range_m"] = nullptr;
      if (j.contains("range_error_m")) j["range_error_m"] = nullptr;
    }
    samples.push_back(j);
    if (has_truth) kept.push_back(s);
  }
  nlohmann::json out = {{"samples", samples}};
  if (kept.size() >= 2) {
    std::vector<const dataset::Sample*> ptrs;
    for (const auto& s : kept) ptrs.push_back(&s);
    const dataset::RunLocalization loc =
        dataset::LocalizeFromSamples(ptrs, localization::LocalizationOptions{}, dataset::RayOriginFor(config));
    nlohmann::json l = LocalizationToJson(loc);
    // rx_true is the truth origin: the start in the truth trajectory (else the displacement's own).
    out["localizations"] = nlohmann::json::array({l});
  }
  if (a.json_out == "-") {
    std::printf("%s\n", out.dump(1).c_str());
  } else {
    std::ofstream f(a.json_out);
    f << out.dump(1) << "\n";
    if (!f) throw InputError(a.json_out + ": write failed");
  }
}

}  // namespace

void RegisterAoaCommand(CLI::App& app) {
  auto a = std::make_shared<AoaArgs>();
  CLI::App* cmd = app.add_subcommand("aoa", "bearings to every neighbour of one recorded run");
  cmd->add_option("--rx-csi", a->rx_csi, "the moving robot's CSI log (csi_rx_*.dat)")->required();
  cmd->add_option("--tx-csi", a->tx_csi, "NAME=FILE: a neighbour's log (repeat per neighbour)")->required();
  cmd->add_option("--trajectory", a->trajectory, "FORMAT:FILE with FORMAT mocap, t265, odom or generic")->required();
  cmd->add_option("--rx-mac", a->rx_mac, "the moving robot's MAC (default: inferred from the neighbours' logs)");
  cmd->add_option("--tx-mac", a->tx_mac, "NAME=MAC (default: inferred by channel reciprocity)");
  cmd->add_option("--neighbour-position", a->positions, "NAME=x,y,z in metres (for errors and localization)");
  cmd->add_option("--groundtruth", a->groundtruth, "groundtruth_positions.json (positions and channel)");
  cmd->add_option("--truth-trajectory", a->truth_trajectory,
                  "the moving robot's motion-capture trajectory: the truth is measured from its start of motion "
                  "(default: --trajectory when mocap, else rx_trajectory_RUN_.csv beside --rx-csi, else the "
                  "--trajectory's own start)");
  cmd->add_option("--profile-out", a->profile_out,
                  "directory for each neighbour's profile, reported peaks and truth (NAME_profile.json; drawn by "
                  "'wsr profile-png')");
  cmd->add_option("--png", a->png_dir, "directory for each neighbour's profile plot (NAME_profile.png)");
  cmd->add_option("--json", a->json_out, "output file ('-' = stdout)")->required();
  AddBearingFlags(cmd, a->bearing);
  cmd->callback(Guarded("aoa", [a] { RunAoa(*a); }));
}

}  // namespace wsr::cli
