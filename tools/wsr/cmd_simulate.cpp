// wsr simulate — writes a simulated team's run in the published dataset layout.
//   wsr simulate --scenario config/scenarios/default.yaml --out DIR [--seed N] [--run NAME]
// One run per requester (several requesters: one location each, docs/simulation.md).
// The result reads like the real dataset: `wsr eval --dataset DIR` runs on it unchanged.
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "wsr/config/scenario_loader.hpp"
#include "wsr/core/error.hpp"
#include "wsr/csi/csi_record.hpp"
#include "wsr/sim/dataset_writer.hpp"

namespace wsr::cli {

namespace {

struct SimulateArgs {
  std::string scenario_path;
  std::string out_dir;
  long long seed = -1;
  std::string run_name;
  double snr_db = -1e9;
  double loss_probability = -1.0;
  bool quiet = false;
};

void RunSimulate(const SimulateArgs& a) {
  sim::Scenario scenario;
  try {
    scenario = config::LoadScenarioFile(a.scenario_path);
    if (a.seed >= 0) scenario.seed = static_cast<uint64_t>(a.seed);
    if (a.snr_db > -1e8) scenario.radio.snr_db = a.snr_db;
    if (a.loss_probability >= 0.0) scenario.radio.loss_probability = a.loss_probability;
    sim::ValidateScenario(scenario);  // the overrides too
  } catch (const InputError& e) {     // config::ScenarioConfigError, or sim::ScenarioError for an override
    std::fprintf(stderr, "wsr simulate: %s\n", e.what());
    throw CLI::RuntimeError(2);
  }
  std::vector<sim::RunTruth> truths;
  try {
    truths = sim::WriteDataset(scenario, a.out_dir, a.run_name);
  } catch (const InputError& e) {
    std::fprintf(stderr, "wsr simulate: %s\n", e.what());
    throw CLI::RuntimeError(1);
  }
  if (a.quiet) return;
  for (const sim::RunTruth& truth : truths) {
    std::printf("scenario %s (seed %llu): run %s of %s in %s\n", scenario.name.c_str(),
                static_cast<unsigned long long>(scenario.seed), truth.run_name.c_str(),
                scenario.robots[truth.requester].name.c_str(), truth.location_dir.c_str());
    for (const sim::LinkTruth& l : truth.links) {
      std::printf(
          "  %s %s: forward %zu, reverse %zu records; true azimuth %.2f deg, polar %.2f deg (from motion start)%s\n",
          l.name.c_str(), csi::FormatMac(l.mac).c_str(), l.forward_records, l.reverse_records, l.azimuth_from_start_deg,
          l.polar_from_start_deg, l.moves_during_motion ? "; moves meanwhile: its mean position" : "");
    }
  }
  const sim::TeamStats& stats = truths.front().stats;
  std::printf("requests %llu, lost requests %llu, lost replies %llu\n", static_cast<unsigned long long>(stats.requests),
              static_cast<unsigned long long>(stats.requests_lost),
              static_cast<unsigned long long>(stats.replies_lost));
}

}  // namespace

void RegisterSimulateCommand(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Simulate a robot team's CSI exchange and trajectories; write the WSR dataset layout");
  cmd->add_option("--scenario", args->scenario_path, "Scenario YAML (config/scenarios/NAME.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out_dir, "Output dataset root (Dataset/ and config_files/ go here)")->required();
  cmd->add_option("--seed", args->seed, "Random seed (overrides the scenario's)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--run", args->run_name, "Run name YYYY-MM-DD_HHMMSS (default: from start_epoch_s, UTC)");
  cmd->add_option("--snr-db", args->snr_db, "Override radio.snr_db");
  cmd->add_option("--loss", args->loss_probability, "Override radio.loss_probability (0..0.99)");
  cmd->add_flag("--quiet", args->quiet, "Print nothing on success");
  cmd->callback([args] { RunSimulate(*args); });
}

}  // namespace wsr::cli
