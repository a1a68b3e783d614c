// wsr profile-png — draws a profile file written by `wsr aoa --profile-out`.
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "plot.hpp"
#include "results_json.hpp"
#include "wsr/core/error.hpp"

namespace wsr::cli {
namespace {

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

void RunProfilePng(const PngArgs& a) {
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
}

}  // namespace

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
  cmd->callback(Guarded("profile-png", [a] { RunProfilePng(*a); }));
}

}  // namespace wsr::cli
