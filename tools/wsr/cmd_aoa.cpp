// wsr aoa — bearings for every neighbour of one run; wsr profile-png — a profile as a picture.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "bearing_options.hpp"
#include "commands.hpp"
#include "plot.hpp"
#include "results_json.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/error.hpp"
#include "wsr/csi/dat_io.hpp"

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

int RunAoa(const AoaArgs& a) {
  const OfflineSettings offline = MakeOfflineConfig(a.bearing);
  BearingConfig config = offline.bearing;
  const auto [fmt_name, traj_path] = SplitAt(a.trajectory, ':', "--trajectory");
  const auto format = ParseTrajectoryFormat(fmt_name);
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

  const DatReadResult rx = ReadDatFile(a.rx_csi);
  for (const DatIssue& issue : rx.issues) {
    if (issue.kind != DatIssueKind::kTornTail)
      std::fprintf(stderr, "wsr aoa: %s: %s\n", a.rx_csi.c_str(), issue.message.c_str());
  }
  const Eigen::Vector3d offset = offline.antenna_offset_m.value_or(dataset::DefaultAntennaOffset(*format));
  TrajectoryReport report;
  const std::vector<PoseSample> poses = ApplyAntennaOffset(ReadTrajectoryFile(traj_path, *format, &report), offset);
  if (report.rows_out_of_order) {
    std::fprintf(stderr, "wsr aoa: %s: %zu rows out of time order (first at line %zu); sorted by time\n",
                 traj_path.c_str(), report.rows_out_of_order, report.first_out_of_order_line);
  }
  const MotionSegment seg = DetectMotionSegment(poses, config.motion_threshold_m);
  const Eigen::Vector3d start = poses[seg.empty() ? 0 : seg.begin].position_m;

  std::vector<std::pair<std::string, DatReadResult>> tx;
  for (const std::string& t : a.tx_csi) {
    const auto [name, path] = SplitAt(t, '=', "--tx-csi");
    tx.emplace_back(name, ReadDatFile(path));
  }
  if (tx.empty()) throw InputError("--tx-csi: at least one NAME=FILE is needed");
  MacAddress rx_mac;
  if (!a.rx_mac.empty()) {
    const auto m = ParseMac(a.rx_mac);
    if (!m) throw InputError("--rx-mac: not a MAC address: '" + a.rx_mac + "'");
    rx_mac = *m;
  } else {
    std::vector<std::vector<CsiRecord>> logs;
    for (const auto& [name, log] : tx) logs.push_back(log.records);
    rx_mac = dataset::InferRxMac(logs);
  }
  std::map<std::string, MacAddress> tx_macs;
  for (const std::string& t : a.tx_mac) {
    const auto [name, mac] = SplitAt(t, '=', "--tx-mac");
    const auto m = ParseMac(mac);
    if (!m) throw InputError("--tx-mac " + name + ": not a MAC address: '" + mac + "'");
    tx_macs[name] = *m;
  }

  nlohmann::json samples = nlohmann::json::array();
  std::vector<dataset::Sample> kept;
  if (!a.profile_out.empty()) fs::create_directories(a.profile_out);
  if (!a.png_dir.empty()) fs::create_directories(a.png_dir);
  for (const auto& [name, log] : tx) {
    dataset::Sample s;
    s.neighbour = name;
    s.run = fs::path(a.rx_csi).stem().string();
    s.estimated_start_position_m = s.rx_start_position_m = start;
    std::optional<MacAddress> mac = tx_macs.count(name) ? std::optional<MacAddress>(tx_macs[name])
                                                        : dataset::InferNeighbourMac(rx.records, log.records, rx_mac);
    if (!mac) {
      s.status = BearingStatus::kNoPairs;
      s.detail = "cannot identify " + name + "'s MAC (no records pair by id); give --tx-mac " + name + "=MAC";
      std::fprintf(stderr, "wsr aoa: %s: %s\n", name.c_str(), s.detail.c_str());
      samples.push_back(SampleToJson(s));
      continue;
    }
    s.mac = FormatMac(*mac);
    const auto t0 = std::chrono::steady_clock::now();
    const LinkAperture ap =
        BuildLinkAperture(FilterByMac(rx.records, *mac), FilterByMac(log.records, rx_mac), poses, config);
    const BearingEstimate est = EstimateBearing(ap, config);
    s.compute_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const auto pos = positions.find(name);
    if (pos != positions.end()) {
      s.neighbour_position_m = pos->second;
      const TrueBearing tb = BearingBetween(start, pos->second);
      s.groundtruth_azimuth_deg = tb.azimuth_deg;
      s.groundtruth_polar_deg = tb.polar_deg;
    }
    dataset::RecordEstimate(ap, est, /*keep_profile=*/false, s);
    if (est.status == BearingStatus::kOk && (!a.profile_out.empty() || !a.png_dir.empty())) {
      ProfileFigure figure = MakeProfileFigure(est, config);
      figure.run = s.run;
      figure.neighbour = name;
      figure.displacement = fmt_name;
      if (pos != positions.end()) {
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
    } else if (est.status != BearingStatus::kOk) {
      std::fprintf(stderr, "wsr aoa: %s: %s: %s\n", name.c_str(), ToString(est.status), est.detail.c_str());
    }
    nlohmann::json j = SampleToJson(s);
    if (pos == positions.end()) {
      j["groundtruth_azimuth_deg"] = nullptr;
      j["groundtruth_elevation_deg"] = nullptr;
      j["azimuth_error_deg"] = nullptr;
    }
    samples.push_back(j);
    if (pos != positions.end()) kept.push_back(s);
  }
  nlohmann::json out = {{"samples", samples}};
  if (kept.size() >= 2) {
    std::vector<const dataset::Sample*> ptrs;
    for (const auto& s : kept) ptrs.push_back(&s);
    const dataset::RunLocalization loc =
        dataset::LocalizeFromSamples(ptrs, LocalizationOptions{}, dataset::RayOriginFor(config));
    nlohmann::json l = LocalizationToJson(loc);
    // Without an independent ground truth of the robot, rx_true is the trajectory's start pose.
    out["localizations"] = nlohmann::json::array({l});
  }
  if (a.json_out == "-") {
    std::printf("%s\n", out.dump(1).c_str());
  } else {
    std::ofstream f(a.json_out);
    f << out.dump(1) << "\n";
    if (!f) throw InputError(a.json_out + ": write failed");
  }
  return 0;
}

struct PngArgs {
  std::string profile;
  std::string out;
  std::optional<double> truth_deg;
  std::string title;
};

ProfileFigure ReadProfileFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open profile");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw InputError(path + ": not JSON");
  return ProfileFigureFromJson(j, path);
}

int RunProfilePng(const PngArgs& a) {
  ProfileFigure figure = ReadProfileFile(a.profile);
  if (figure.peaks.empty()) {
    std::fprintf(stderr, "wsr profile-png: %s lists no reported peaks (written by an older wsr?); none drawn\n",
                 a.profile.c_str());
  }
  if (a.truth_deg) {
    figure.truth_azimuth_deg = *a.truth_deg;
    figure.truth_elevation_deg.reset();
  }
  DrawProfilePng(figure, a.title, a.out);
  return 0;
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
  cmd->add_option("--profile-out", a->profile_out,
                  "directory for each neighbour's profile, reported peaks and truth (NAME_profile.json; drawn by "
                  "'wsr profile-png')");
  cmd->add_option("--png", a->png_dir, "directory for each neighbour's profile plot (NAME_profile.png)");
  cmd->add_option("--json", a->json_out, "output file ('-' = stdout)")->required();
  AddBearingFlags(cmd, a->bearing);
  cmd->callback([a] {
    try {
      RunAoa(*a);
    } catch (const InputError& e) {
      std::fprintf(stderr, "wsr aoa: error: %s\n", e.what());
      throw CLI::RuntimeError(2);
    }
  });
}

void RegisterProfilePngCommand(CLI::App& app) {
  auto a = std::make_shared<PngArgs>();
  CLI::App* cmd =
      app.add_subcommand("profile-png",
                         "draw a profile written by 'wsr aoa --profile-out' (the map and/or the azimuth profile, the "
                         "reported peaks, the truth) as a PNG");
  cmd->add_option("--profile", a->profile, "profile JSON (NAME_profile.json)")->required();
  cmd->add_option("--out", a->out, "PNG file")->required();
  cmd->add_option("--truth-azimuth", a->truth_deg, "ground-truth azimuth to mark (deg; replaces the file's)");
  cmd->add_option("--title", a->title, "title (default: neighbour, run and displacement from the file)");
  cmd->footer(std::string("Profile file: ") + kProfileFileFormat);
  cmd->callback([a] {
    try {
      RunProfilePng(*a);
    } catch (const InputError& e) {
      std::fprintf(stderr, "wsr profile-png: error: %s\n", e.what());
      throw CLI::RuntimeError(2);
    }
  });
}

}  // namespace wsr::cli
