// wsr eval — bearings and localization for every run of a dataset in the published layout.
#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include "bearing_options.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"
#include "plot.hpp"
#include "progress_bar.hpp"
#include "results_json.hpp"
#include "wsr/core/error.hpp"
#include "wsr/core/statistics.hpp"

namespace wsr::cli {
namespace {

namespace fs = std::filesystem;

struct EvalArgs {
  std::string dataset;
  std::string displacement = "t265";
  std::string out;
  std::string format = "wsr";
  std::string reference;
  int jobs = 0;
  BearingFlags bearing;
};

struct Group {
  std::string name;
  std::vector<const dataset::Sample*> samples;
};

void PrintRow(const char* name, const std::vector<double>& all, const std::vector<double>& kept, std::size_t n_total,
              double loc_median, double loc_mean, std::size_t loc_n, double compute_ms) {
  const SummaryStats a = Summarize(all), k = Summarize(kept);
  const double rej = n_total ? 100.0 * (n_total - kept.size()) / n_total : NAN;
  std::printf("%-22s %4zu  %6.2f %6.2f %6.2f   %6.2f %6.2f %6.2f  %5.1f%%   %5.2f %5.2f (%zu)  %7.1f\n", name, a.n,
              a.mean, a.median, a.p90, k.mean, k.median, k.p90, rej, loc_median, loc_mean, loc_n, compute_ms);
}

void PrintHeader(const char* title) {
  std::printf("\n%s\n", title);
  std::printf("%-22s %4s  %6s %6s %6s   %6s %6s %6s  %6s   %-17s  %7s\n", "group", "n", "mean", "median", "p90",
              "k.mean", "k.med", "k.p90", "reject", "loc med/mean (n)", "ms");
}

void Run(const EvalArgs& args) {
  const auto displacement = ParseTrajectoryFormat(args.displacement);
  if (!displacement || *displacement == TrajectoryFormat::kGeneric) {
    throw InputError("--displacement must be mocap, t265 or odom, got '" + args.displacement + "'");
  }
  const OfflineSettings offline = MakeOfflineConfig(args.bearing);
  dataset::EvalOptions options;
  options.displacement = *displacement;
  options.bearing = offline.bearing;
  options.channel_from_groundtruth = !offline.channel_given;
  dataset::DatasetConfig ds_config = dataset::ReadDatasetConfig(args.dataset);
  if (offline.antenna_offset_m) ds_config.antenna_offset_m[*displacement] = *offline.antenna_offset_m;
  const std::vector<dataset::RunFiles> runs = dataset::FindRuns(args.dataset);
  std::error_code ec;
  fs::create_directories(args.out, ec);
  if (ec) throw InputError(args.out + ": cannot create output directory: " + ec.message());

  // Runs are independent: evaluate them on a small pool, each profile single-threaded.
  std::vector<std::optional<dataset::RunResult>> results(runs.size());
  std::vector<std::string> errors(runs.size());
  std::atomic<std::size_t> next{0};
  ProgressBar progress("eval", runs.size());
  const int jobs = args.jobs > 0 ? args.jobs : std::max(1u, std::thread::hardware_concurrency());
  auto worker = [&] {
    for (std::size_t i = next++; i < runs.size(); i = next++) {
      try {
        results[i] = dataset::EvaluateRun(runs[i], ds_config, options);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
      progress.Advance(runs[i].location + "/" + runs[i].run);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < jobs; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  progress.Finish();

  std::vector<dataset::RunResult> done;
  nlohmann::json skipped = nlohmann::json::array();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (results[i]) {
      for (const std::string& p : results[i]->problems) {
        std::fprintf(stderr, "wsr eval: %s/%s %s\n", runs[i].location.c_str(), runs[i].run.c_str(), p.c_str());
      }
      done.push_back(std::move(*results[i]));
    } else {
      std::fprintf(stderr, "wsr eval: run %s/%s skipped: %s\n", runs[i].location.c_str(), runs[i].run.c_str(),
                   errors[i].c_str());
      skipped.push_back(
          {{"set", runs[i].set}, {"location", runs[i].location}, {"run", runs[i].run}, {"error", errors[i]}});
    }
  }
  if (done.empty()) throw InputError(args.dataset + ": no run could be evaluated");

  nlohmann::json samples = nlohmann::json::array(), locs = nlohmann::json::array(), protocol = nlohmann::json::array();
  std::vector<const dataset::Sample*> all;
  for (const auto& r : done) {
    for (const auto& s : r.samples) {
      samples.push_back(SampleToJson(s));
      all.push_back(&s);
    }
    locs.push_back(LocalizationToJson(r.localization));
  }
  const auto protocol_locs = dataset::ProtocolLocalizations(done, 5, dataset::RayOriginFor(offline.bearing));
  for (const auto& l : protocol_locs) protocol.push_back(LocalizationToJson(l));
  const nlohmann::json results_json = {{"samples", samples},
                                       {"localizations", locs},
                                       {"protocol_localizations", protocol},
                                       {"skipped_runs", skipped},
                                       {"displacement", args.displacement},
                                       {"compat", offline.bearing.compat},
                                       {"method", ToString(offline.bearing.method)},
                                       {"variance_threshold", offline.bearing.variance_threshold}};
  {
    std::ofstream out(args.out + "/results.json");
    out << results_json.dump(1) << "\n";
    if (!out) throw InputError(args.out + "/results.json: write failed");
  }
  if (args.format == "wsr-json") {
    for (const auto& r : done) {
      const std::string dir = args.out + "/wsr_json/" + r.files.set + "/" + r.files.location;
      fs::create_directories(dir, ec);
      std::ofstream out(dir + "/" + r.files.run + "_" + args.displacement + ".json");
      out << RunToWsrJson(r, offline.bearing, args.displacement).dump(2) << "\n";
    }
  }

  // Summary: per set, then pooled LOS / NLOS.
  std::map<std::string, Group> groups;
  for (const dataset::Sample* s : all) {
    groups[s->set].name = s->set;
    groups[s->set].samples.push_back(s);
    const std::string pooled = s->nlos ? "NLOS (pooled)" : "LOS (pooled)";
    groups["~" + pooled].name = pooled;
    groups["~" + pooled].samples.push_back(s);
  }
  std::printf("wsr eval: %zu runs (%zu skipped), %zu samples, displacement %s, %s, threshold %.2f\n", done.size(),
              skipped.size(), all.size(), args.displacement.c_str(),
              offline.bearing.compat ? "compat (published toolbox)" : ToString(offline.bearing.method),
              offline.bearing.variance_threshold);
  PrintHeader("|azimuth error| in degrees: all valid samples, then kept after rejection (k.*)");
  for (const auto& [key, g] : groups) {
    std::vector<double> a, k;
    double ms = 0;
    std::size_t valid = 0;
    for (const auto* s : g.samples) {
      if (s->status != BearingStatus::kOk) continue;
      ++valid;
      a.push_back(std::abs(s->azimuth_error_deg));
      if (!s->rejected) k.push_back(std::abs(s->azimuth_error_deg));
      ms += s->compute_ms;
    }
    std::vector<double> le;
    for (const auto& r : done) {
      const bool in = g.name == r.files.set || (g.name == "LOS (pooled)" && !r.files.nlos()) ||
                      (g.name == "NLOS (pooled)" && r.files.nlos());
      if (in && r.localization.ok) le.push_back(r.localization.error_m);
    }
    const SummaryStats ls = Summarize(le);
    PrintRow(g.name.c_str(), a, k, valid, ls.median, ls.mean, ls.n, valid ? ms / valid : NAN);
  }
  std::size_t proto_ok = 0;
  for (const bool nlos : {false, true}) {
    std::vector<double> le;
    std::size_t trials = 0;
    for (const auto& l : protocol_locs) {
      if (l.nlos != nlos) continue;
      ++trials;
      if (l.ok) le.push_back(l.error_m);
    }
    const SummaryStats ls = Summarize(le);
    proto_ok += le.size();
    std::printf("protocol localization %-5s: %zu of %zu trials localized, median %.2f m, mean %.2f m\n",
                nlos ? "NLOS" : "LOS", le.size(), trials, ls.median, ls.mean);
  }
  if (proto_ok == 0) {
    std::printf(
        "  (the published protocol combines the i-th run of each location across sets A+B(+C) and needs more\n"
        "   than 5 kept rays; a subset with one set per class has no such trials)\n");
  }

  // The published toolbox's results for the same samples, when available ([0] LOS, [1] NLOS).
  std::array<std::vector<double>, 2> published_all, published_kept;
  std::string ref_path = args.reference;
  if (ref_path.empty() && fs::is_regular_file(args.dataset + "/reference_results_dev.json", ec)) {
    ref_path = args.dataset + "/reference_results_dev.json";
  }
  if (!ref_path.empty() && (*displacement == TrajectoryFormat::kT265 || *displacement == TrajectoryFormat::kMocap)) {
    std::ifstream in(ref_path);
    if (!in) throw InputError(ref_path + ": cannot open reference results");
    const nlohmann::json ref = nlohmann::json::parse(in, nullptr, false);
    if (ref.is_discarded() || !ref.is_array()) throw InputError(ref_path + ": not a JSON array of samples");
    const std::string suffix = *displacement == TrajectoryFormat::kT265 ? "t265" : "gt";
    std::map<std::string, const nlohmann::json*> by_key;
    for (const auto& r : ref) {
      by_key[r.value("set", "") + "/" + r.value("location_dir", "") + "/" + r.value("run_timestamp", "") + "/" +
             r.value("tx", "")] = &r;
    }
    PrintHeader(("published toolbox (" + ref_path + ", " + suffix + ") on the same samples, vs. this run").c_str());
    for (const bool nlos : {false, true}) {
      std::vector<double> ra, rk, oa, ok;
      std::size_t matched = 0;
      for (const dataset::Sample* s : all) {
        if (s->nlos != nlos || s->status != BearingStatus::kOk) continue;
        const auto it = by_key.find(s->set + "/" + s->location + "/" + s->run + "/" + s->neighbour);
        if (it == by_key.end()) continue;
        const nlohmann::json& r = *it->second;
        const double err = std::abs(r.value("ref_azimuth_error_" + suffix, NAN));
        const double var = r.value("ref_profile_variance_" + suffix, NAN);
        if (!std::isfinite(err)) continue;
        ++matched;
        ra.push_back(err);
        if (!(var >= offline.bearing.variance_threshold)) rk.push_back(err);
        oa.push_back(std::abs(s->azimuth_error_deg));
        if (!s->rejected) ok.push_back(std::abs(s->azimuth_error_deg));
      }
      PrintRow(nlos ? "NLOS published" : "LOS published", ra, rk, matched, NAN, NAN, 0, NAN);
      published_all[nlos] = ra;
      published_kept[nlos] = rk;
      PrintRow(nlos ? "NLOS this run" : "LOS this run", oa, ok, matched, NAN, NAN, 0, NAN);
    }
  }

  // Per class: ours kept (solid) and all valid (dashed), and the published toolbox's on the same samples.
  const Rgb ours{0.0, 0.447, 0.698}, published{0.835, 0.369, 0.0};  // Okabe-Ito blue and vermillion
  auto label = [](const std::string& who, const std::string& which, const std::vector<double>& e) {
    char buf[160];
    if (e.empty()) {
      std::snprintf(buf, sizeof(buf), "%s, %s (n = 0)", who.c_str(), which.c_str());
    } else {
      std::snprintf(buf, sizeof(buf), "%s, %s (n = %zu): median %.1f\u00b0, p90 %.1f\u00b0", who.c_str(), which.c_str(),
                    e.size(), Percentile(e, 0.5), Percentile(e, 0.9));
    }
    return std::string(buf);
  };
  const std::string ref_name = fs::path(ref_path).filename().string();
  CdfFigure cdf;
  std::string dataset_name = fs::path(args.dataset).lexically_normal().filename().string();
  if (dataset_name.empty()) dataset_name = fs::path(args.dataset).lexically_normal().parent_path().filename().string();
  cdf.title = "CDF of |azimuth error|: " + dataset_name + ", displacement " + args.displacement;
  char threshold[32];
  std::snprintf(threshold, sizeof(threshold), "%.2f", offline.bearing.variance_threshold);
  const bool have_published = !published_all[0].empty() || !published_all[1].empty();
  cdf.subtitle =
      std::string("wsr ") +
      (offline.bearing.compat ? "compat (the published toolbox's algorithm)" : ToString(offline.bearing.method)) +
      "; kept = profile variance below " + threshold;
  if (have_published) cdf.subtitle += "; published toolbox: " + ref_name + ", same samples";
  for (const bool nlos : {false, true}) {
    std::vector<double> all_err, kept_err;
    for (const auto* s : all) {
      if (s->nlos != nlos || s->status != BearingStatus::kOk) continue;
      all_err.push_back(std::abs(s->azimuth_error_deg));
      if (!s->rejected) kept_err.push_back(std::abs(s->azimuth_error_deg));
    }
    if (all_err.empty()) continue;
    CdfPanel panel;
    panel.title = std::string(nlos ? "NLOS" : "LOS") + " (" + std::to_string(all_err.size()) + " valid samples)";
    panel.curves.push_back({label("wsr", "kept", kept_err), kept_err, ours, false});
    panel.curves.push_back({label("wsr", "all", all_err), all_err, ours, true});
    if (!published_all[nlos].empty()) {
      panel.curves.push_back(
          {label("published toolbox", "kept", published_kept[nlos]), published_kept[nlos], published, false});
      panel.curves.push_back(
          {label("published toolbox", "all", published_all[nlos]), published_all[nlos], published, true});
    }
    cdf.panels.push_back(std::move(panel));
  }
  DrawErrorCdfPng(cdf, args.out + "/error_cdf.png");
  std::printf("\nwrote %s/results.json and %s/error_cdf.png\n", args.out.c_str(), args.out.c_str());
}

}  // namespace

void RegisterEvalCommand(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand("eval", "bearings and localization for every run of a dataset (published layout)");
  cmd->add_option("--dataset", args->dataset, "dataset root (holds Dataset/ and config_files/)")->required();
  cmd->add_option("--displacement", args->displacement, "trajectory used as the aperture: mocap, t265 or odom")
      ->check(CLI::IsMember({"mocap", "t265", "odom"}));
  cmd->add_option("--out", args->out, "output directory (results.json, error_cdf.png)")->required();
  cmd->add_option("--format", args->format, "wsr (default) or wsr-json (also the published toolbox's schema)")
      ->check(CLI::IsMember({"wsr", "wsr-json"}));
  cmd->add_option("--reference", args->reference,
                  "published results to compare with (default: ROOT/reference_results_dev.json)");
  cmd->add_option("--jobs", args->jobs, "runs evaluated in parallel (default: all cores)")->check(CLI::Range(1, 256));
  AddBearingFlags(cmd, args->bearing);
  cmd->callback(Guarded("eval", [args] { Run(*args); }));
}

}  // namespace wsr::cli
