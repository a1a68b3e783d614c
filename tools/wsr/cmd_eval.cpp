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
#include "eval_report.hpp"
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

void Run(const EvalArgs& args) {
  const auto displacement = trajectory::ParseTrajectoryFormat(args.displacement);
  if (!displacement || *displacement == trajectory::TrajectoryFormat::kGeneric) {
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
  nlohmann::json problems = nlohmann::json::array();  // what reading a run's files skipped or repaired
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (results[i]) {
      for (const std::string& p : results[i]->problems) {
        std::fprintf(stderr, "wsr eval: %s/%s %s\n", runs[i].location.c_str(), runs[i].run.c_str(), p.c_str());
        problems.push_back(
            {{"set", runs[i].set}, {"location", runs[i].location}, {"run", runs[i].run}, {"problem", p}});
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
                                       {"problems", problems},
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

  const EvalReport report{
      done, all, protocol_locs, skipped.size(), args.dataset, args.displacement, *displacement, offline.bearing};
  PrintEvalSummary(report);
  const PublishedErrors published = PrintPublishedComparison(report, args.reference);
  DrawEvalCdf(report, published, args.out + "/error_cdf.png");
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
