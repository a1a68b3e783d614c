// wsr bench — times the fast Bartlett engine against the double-precision direct sum in the same
// process and prints one JSON line per configuration (docs/performance.md):
//   {"mode","grid","packets","threads","reps","median_ms","p10_ms","baseline_median_ms","speedup",
//    "max_abs_diff_rel","argmax_phi_deg","argmax_theta_deg","rss_mb", …extras}
// Extras: "p99_ms" (the tail a control loop must budget for), "isa", "cpu_median_ms"/"cpu_p10_ms"
// (process CPU time), "subcarriers", "combine", "wavenumbers", "polar_deg", "rise_m",
// "same_argmax", "baseline_reps", with --near-field "near_field_median_ms"/"near_field_p10_ms"/
// "near_field_range_m" (the range search of --origin start_pose), and, with --incremental,
// "incremental_median_ms"/"incremental_p10_ms"/"incremental_p99_ms" (last packet → finished profile).
// --grid, --packets and --threads take comma-separated lists (one line per combination).
// Medians and percentiles follow the project's one percentile rule (wsr/core/statistics.hpp).
#include "aoa_bench.hpp"

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wsr/aoa/fast_bartlett.hpp"
#include "wsr/aoa/near_field.hpp"
#include "wsr/aoa/peaks.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/clock.hpp"
#include "wsr/core/constants.hpp"
#include "wsr/core/statistics.hpp"

namespace wsr::bench {
namespace {

struct BenchArgs {
  std::string mode = "3d";
  std::vector<std::string> grids{"360x180"};
  std::vector<int> packets{880};
  std::string input;
  std::vector<int> threads{1};
  int reps = 50;
  int baseline_reps = 3;
  bool no_baseline = false;
  bool incremental = false;
  int block_packets = 64;
  int subcarriers = 1;
  std::string wavenumbers = "true";
  double rise_m = 0.3;
  std::vector<double> polar_deg{0.0, 180.0};
  std::string combine = "sum";
  std::string isa = "auto";
  std::string profile_out;
  bool near_field = false;
};

[[noreturn]] void Fail(const std::string& message) {
  std::fprintf(stderr, "wsr bench: %s\n", message.c_str());
  throw CLI::RuntimeError(2);
}

// Wall-clock time is CLOCK_MONOTONIC; CPU time is the process's (all threads): with one thread it is
// the compute time even when other processes share the cores (wall-clock figures then include
// waiting).
int64_t CpuNs() { return ClockNs(CLOCK_PROCESS_CPUTIME_ID); }
double ElapsedMs(int64_t from_ns, int64_t to_ns) { return static_cast<double>(to_ns - from_ns) * 1e-6; }

// The 10th percentile of the timings (the figure to compare: the least disturbed runs).
double P10(std::vector<double> v) { return Percentile(std::move(v), 0.1); }
// The 99th percentile (the slow tail: page faults, preemption, frequency changes).
double P99(std::vector<double> v) { return Percentile(std::move(v), 0.99); }

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // Linux: kilobytes
}

aoa::AngleGrid ParseGrid(const std::string& text) {
  int n_az = 0, n_pol = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &n_az, &x, &n_pol, &extra) != 3 || (x != 'x' && x != 'X') || n_az < 1 ||
      n_pol < 1) {
    Fail("--grid '" + text + "': expected <azimuth cells>x<polar cells>, e.g. 360x180");
  }
  return aoa::FullSphereGrid(n_az, n_pol);
}

// The synthetic aperture: helix of radius 0.3 m, rise 'rise_m' (0.3 m; 0 is a planar aperture), one
// turn (relative to the first pose), a plane wave from azimuth 40°, polar angle 70°; channel s at the
// s-th of 'subcarriers' HT20 subcarriers spread over the 30 reported ones around 5.54 GHz, or with
// 'shared_wavenumber' every channel at the carrier's κ (as the default profile after the delay slope
// is removed) with its own constant phase.
aoa::ApertureData SyntheticAperture(int n, int subcarriers, bool shared_wavenumber, double rise_m) {
  aoa::ApertureData data;
  for (int i = 0; i < n; ++i) {
    const double s = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
    data.displacement_m.emplace_back(0.3 * (std::cos(2 * kPi * s) - 1.0), 0.3 * std::sin(2 * kPi * s), rise_m * s);
  }
  const double az = DegToRad(40.0), pol = DegToRad(70.0);
  const Eigen::Vector3d u(std::sin(pol) * std::cos(az), std::sin(pol) * std::sin(az), std::cos(pol));
  for (int c = 0; c < subcarriers; ++c) {
    const int index =
        subcarriers > 1 ? static_cast<int>(std::lround(c * (kNumSubcarriers - 1.0) / (subcarriers - 1))) : -1;
    const double f = ChannelCentreHz(108) + (index >= 0 && !shared_wavenumber ? SubcarrierOffsetHz(index) : 0.0);
    const double phase_rad = shared_wavenumber ? 0.37 * c : 0.0;
    aoa::SubcarrierChannel ch;
    ch.wavenumber_rad_per_m = TwoWayWavenumberRadPerM(f);
    for (const Eigen::Vector3d& p : data.displacement_m)
      ch.values.push_back(std::polar(1.0, ch.wavenumber_rad_per_m * p.dot(u) + phase_rad));
    data.channels.push_back(std::move(ch));
  }
  return data;
}

// --input: lines "t,x,y,z,re,im" (displacement in metres from the first pose, channel value).
// Blank lines, '#' comments and a non-numeric header are skipped; a bad record is reported with
// its line and field, counted and skipped.
aoa::ApertureData ReadInput(const std::string& path) {
  std::ifstream in(path);
  if (!in) Fail("cannot open --input " + path);
  static const char* const kFields[] = {"t", "x", "y", "z", "re", "im"};
  aoa::ApertureData data;
  aoa::SubcarrierChannel ch;
  ch.wavenumber_rad_per_m = TwoWayWavenumberRadPerM(ChannelCentreHz(108));
  std::string line;
  int line_no = 0, bad = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    double v[6];
    int field = 0;
    bool ok = true;
    for (; field < 6 && std::getline(ss, cell, ','); ++field) {
      char* end = nullptr;
      v[field] = std::strtod(cell.c_str(), &end);
      while (end && (*end == ' ' || *end == '\t' || *end == '\r')) ++end;
      if (end == cell.c_str() || (end && *end != '\0') || !std::isfinite(v[field])) {
        ok = false;
        break;
      }
    }
    if (ok && (field < 6 || std::getline(ss, cell, ','))) {
      ok = false;
      field = field < 6 ? field : 6;
    }
    if (!ok) {
      const bool header =
          line_no == 1 && data.displacement_m.empty() &&
          std::any_of(line.begin(), line.end(), [](char c) { return std::isalpha(static_cast<unsigned char>(c)); });
      if (header) continue;
      ++bad;
      std::fprintf(stderr, "wsr bench: %s:%d: %s; record skipped\n", path.c_str(), line_no,
                   field < 6 ? ("field '" + std::string(kFields[field]) + "' is missing or not a finite number").c_str()
                             : "more than 6 fields");
      continue;
    }
    data.displacement_m.emplace_back(v[1], v[2], v[3]);
    ch.values.emplace_back(v[4], v[5]);
  }
  if (bad > 0) std::fprintf(stderr, "wsr bench: %s: %d bad record(s) skipped\n", path.c_str(), bad);
  if (data.displacement_m.empty()) Fail("--input " + path + ": no packets");
  data.channels.push_back(std::move(ch));
  return data;
}

void WriteProfile(const std::string& path, const aoa::AoaProfile& profile) {
  std::ofstream out(path, std::ios::binary);
  if (!out) Fail("cannot write --profile-out " + path);
  const std::int32_t dims[2] = {profile.grid.n_azimuth, profile.grid.n_polar};
  out.write(reinterpret_cast<const char*>(dims), sizeof(dims));
  out.write(reinterpret_cast<const char*>(profile.values.data()),
            static_cast<std::streamsize>(profile.values.size() * sizeof(double)));
  if (!out) Fail("write error on --profile-out " + path);
}

double MaxAbsDiffRel(const aoa::AoaProfile& a, const aoa::AoaProfile& ref) {
  const double scale = ref.values.empty() ? 0.0 : *std::max_element(ref.values.begin(), ref.values.end());
  double m = 0.0;
  for (std::size_t i = 0; i < a.values.size() && i < ref.values.size(); ++i) {
    m = std::max(m, std::abs(a.values[i] - ref.values[i]));
  }
  return scale > 0.0 ? m / scale : m;
}

// Last packet → finished profile: all but the last packet are fed untimed.
std::vector<double> TimeIncremental(const aoa::ApertureData& data, const aoa::AngleGrid& grid,
                                    const aoa::ProfileOptions& options, const BenchArgs& args, int reps,
                                    const aoa::AoaProfile* reference, double* diff) {
  std::vector<double> kappas;
  for (const aoa::SubcarrierChannel& ch : data.channels) kappas.push_back(ch.wavenumber_rad_per_m);
  std::vector<double> times;
  const std::size_t n = data.displacement_m.size();
  std::vector<std::complex<double>> values(kappas.size());
  aoa::IncrementalBartlett inc(grid, options, kappas, args.block_packets, args.isa);
  for (int r = 0; r < reps; ++r) {
    inc.Reset();
    for (std::size_t t = 0; t + 1 < n; ++t) {
      for (std::size_t c = 0; c < kappas.size(); ++c) values[c] = data.channels[c].values[t];
      inc.AddPacket(data.displacement_m[t], values);
    }
    for (std::size_t c = 0; c < kappas.size(); ++c) values[c] = data.channels[c].values[n - 1];
    const int64_t t0 = MonotonicNs();
    inc.AddPacket(data.displacement_m[n - 1], values);
    const aoa::AoaProfile profile = inc.Finish();
    times.push_back(ElapsedMs(t0, MonotonicNs()));
    if (reference != nullptr && r == 0) *diff = MaxAbsDiffRel(profile, *reference);
  }
  return times;
}

void RunBench(const BenchArgs& args) {
  if (args.mode != "3d" && args.mode != "2d") Fail("--mode must be 3d or 2d, not '" + args.mode + "'");
  if (args.combine != "sum" && args.combine != "product") Fail("--combine must be sum or product");
  if (args.reps < 1 || args.baseline_reps < 1) Fail("--reps and --baseline-reps must be ≥ 1");
  if (args.subcarriers < 1 || args.subcarriers > kNumSubcarriers) Fail("--subcarriers must be in 1..30");
  if (!args.input.empty() && args.subcarriers != 1)
    Fail("--input carries one channel value per packet: --subcarriers 1");
  if (args.wavenumbers != "true" && args.wavenumbers != "shared") Fail("--wavenumbers must be true or shared");
  if (!std::isfinite(args.rise_m)) Fail("--rise-m must be finite");
  if (args.polar_deg.size() != 2 || !(args.polar_deg[0] < args.polar_deg[1]))
    Fail("--polar-deg expects MIN,MAX with MIN < MAX");
  const std::vector<std::string> isas = aoa::AvailableFastIsas();
  if (args.isa != "auto" && std::find(isas.begin(), isas.end(), args.isa) == isas.end()) {
    Fail("--isa " + args.isa + " is not available on this CPU/build");
  }
  const std::string isa_name = args.isa == "auto" ? aoa::ActiveFastIsa() : args.isa;

  std::vector<std::pair<int, aoa::ApertureData>> apertures;
  if (!args.input.empty()) {
    aoa::ApertureData data = ReadInput(args.input);
    const int n = static_cast<int>(data.displacement_m.size());
    apertures.emplace_back(n, std::move(data));
  } else {
    for (int n : args.packets) {
      if (n < 1) Fail("--packets must be ≥ 1");
      apertures.emplace_back(n, SyntheticAperture(n, args.subcarriers, args.wavenumbers == "shared", args.rise_m));
    }
  }

  aoa::ProfileOptions options;
  options.dimension = args.mode == "2d" ? aoa::ProfileDimension::kPlanar : aoa::ProfileDimension::kSpatial;
  options.combine = args.combine == "product" ? aoa::ChannelCombine::kProduct : aoa::ChannelCombine::kSum;
  options.normalize_max = true;

  aoa::AoaProfile last_profile;
  for (const std::string& grid_text : args.grids) {
    aoa::AngleGrid grid = ParseGrid(grid_text);
    grid.polar_min_deg = args.polar_deg[0];
    grid.polar_max_deg = args.polar_deg[1];
    for (const auto& [n_packets, data] : apertures) {
      if (!aoa::FastEngineSupports(data, grid, options)) {
        std::fprintf(stderr,
                     "wsr bench: note: this aperture is outside the fast engine's range; timing the direct sum\n");
      }
      // The baseline does not depend on the thread count: once per grid × aperture.
      aoa::AoaProfile baseline;
      double baseline_median = 0.0;
      if (!args.no_baseline) {
        std::vector<double> times;
        for (int r = 0; r < args.baseline_reps; ++r) {
          const int64_t t0 = MonotonicNs();
          baseline = aoa::ComputeProfileDirect(data, grid, options);
          times.push_back(ElapsedMs(t0, MonotonicNs()));
        }
        baseline_median = Median(times);
      }
      for (int threads : args.threads) {
        if (threads < 1) Fail("--threads must be ≥ 1");
        options.threads = threads;
        aoa::AoaProfile fast = aoa::ComputeProfileFast(data, grid, options, args.isa);  // warm-up (pages, threads)
        std::vector<double> times, cpu_times;
        for (int r = 0; r < args.reps; ++r) {
          const int64_t t0 = MonotonicNs(), c0 = CpuNs();
          fast = aoa::ComputeProfileFast(data, grid, options, args.isa);
          times.push_back(ElapsedMs(t0, MonotonicNs()));
          cpu_times.push_back(ElapsedMs(c0, CpuNs()));
        }
        const aoa::ProfilePeak top = aoa::FindMaximum(fast);
        const double median = Median(times);
        nlohmann::ordered_json line;
        line["mode"] = args.mode;
        line["grid"] = grid_text;
        line["packets"] = n_packets;
        line["threads"] = threads;
        line["reps"] = args.reps;
        line["median_ms"] = median;
        line["p10_ms"] = P10(times);
        line["p99_ms"] = P99(times);
        if (args.no_baseline) {
          line["baseline_median_ms"] = nullptr;
          line["speedup"] = nullptr;
          line["max_abs_diff_rel"] = nullptr;
        } else {
          line["baseline_median_ms"] = baseline_median;
          line["speedup"] = median > 0.0 ? baseline_median / median : 0.0;
          line["max_abs_diff_rel"] = MaxAbsDiffRel(fast, baseline);
        }
        line["argmax_phi_deg"] = top.azimuth_deg;
        line["argmax_theta_deg"] = top.polar_deg;
        line["rss_mb"] = 0.0;  // set last: the peak includes the incremental run
        line["isa"] = isa_name;
        line["cpu_median_ms"] = Median(cpu_times);
        line["cpu_p10_ms"] = P10(cpu_times);
        line["subcarriers"] = static_cast<int>(data.channels.size());
        line["combine"] = args.combine;
        line["wavenumbers"] = args.input.empty() ? args.wavenumbers : "true";
        line["polar_deg"] = args.polar_deg;
        line["rise_m"] = args.input.empty() ? nlohmann::ordered_json(args.rise_m) : nlohmann::ordered_json(nullptr);
        line["baseline_reps"] = args.no_baseline ? 0 : args.baseline_reps;
        if (!args.no_baseline) {
          const aoa::ProfilePeak ref_top = aoa::FindMaximum(baseline);
          line["same_argmax"] = ref_top.azimuth_index == top.azimuth_index && ref_top.polar_index == top.polar_index;
        } else {
          line["same_argmax"] = nullptr;
        }
        if (args.near_field) {
          // The near-field search (near_field.hpp) after this profile, from the first pose, around
          // its maximum, polar limits those of the grid: the cost --origin start_pose adds.
          aoa::NearFieldSearch search;
          search.polar_min_deg = args.polar_deg[0];
          search.polar_max_deg = args.polar_deg[1];
          Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
          for (const Eigen::Vector3d& p : data.displacement_m) centroid += p;
          centroid /= static_cast<double>(data.displacement_m.size());
          std::vector<double> nf_times;
          aoa::NearFieldEstimate nf;
          for (int r = 0; r < std::min(args.reps, 20); ++r) {
            const int64_t t0 = MonotonicNs();
            nf = aoa::FitNearField(data, Eigen::Vector3d::Zero(), centroid, top.azimuth_deg, top.polar_deg, search,
                                   options);
            nf_times.push_back(ElapsedMs(t0, MonotonicNs()));
          }
          line["near_field_median_ms"] = Median(nf_times);
          line["near_field_p10_ms"] = P10(nf_times);
          line["near_field_range_m"] =
              std::isfinite(nf.range_m) ? nlohmann::ordered_json(nf.range_m) : nlohmann::ordered_json(nullptr);
        }
        if (args.incremental) {
          double inc_diff = 0.0;
          const std::vector<double> inc = TimeIncremental(data, grid, options, args, std::min(args.reps, 50),
                                                          args.no_baseline ? nullptr : &baseline, &inc_diff);
          line["incremental_block_packets"] = args.block_packets;
          line["incremental_median_ms"] = Median(inc);
          line["incremental_p10_ms"] = P10(inc);
          line["incremental_p99_ms"] = P99(inc);
          if (!args.no_baseline) line["incremental_max_abs_diff_rel"] = inc_diff;
        }
        line["rss_mb"] = PeakRssMb();
        std::printf("%s\n", line.dump().c_str());
        std::fflush(stdout);
        last_profile = std::move(fast);
      }
    }
  }
  if (!args.profile_out.empty()) WriteProfile(args.profile_out, last_profile);
}

}  // namespace

CLI::App* RegisterBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench", "Time the fast AOA engine against the double direct sum (one JSON line per configuration)");
  cmd->add_option("--mode", args->mode, "3d (full sphere) or 2d (planar)")->capture_default_str();
  cmd->add_option("--grid", args->grids, "azimuth x polar cells, e.g. 360x180 (comma-separated list allowed)")
      ->delimiter(',')
      ->capture_default_str();
  CLI::Option* packets =
      cmd->add_option("--packets", args->packets, "synthetic helix packets (comma-separated list allowed)")
          ->delimiter(',')
          ->capture_default_str();
  cmd->add_option("--input", args->input, "aperture file: lines t,x,y,z,re,im (displacement m, channel value)")
      ->excludes(packets);
  cmd->add_option("--threads", args->threads, "worker threads (comma-separated list allowed)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--reps", args->reps, "timed repetitions of the fast engine")->capture_default_str();
  cmd->add_option("--baseline-reps", args->baseline_reps, "timed repetitions of the direct sum")->capture_default_str();
  cmd->add_flag("--no-baseline", args->no_baseline, "skip the direct sum (no speedup/exactness figures)");
  cmd->add_flag("--incremental", args->incremental, "also time last packet -> finished profile (IncrementalBartlett)");
  cmd->add_option("--block-packets", args->block_packets, "incremental block size")->capture_default_str();
  cmd->add_option("--subcarriers", args->subcarriers, "synthetic channels per packet (1..30)")->capture_default_str();
  cmd->add_option("--wavenumbers", args->wavenumbers,
                  "true (each subcarrier its own) or shared (all at the carrier: the default profile)")
      ->capture_default_str();
  cmd->add_option("--rise-m", args->rise_m, "synthetic helix rise, m (0: a planar aperture)")->capture_default_str();
  cmd->add_option("--polar-deg", args->polar_deg, "polar window MIN,MAX of the grid, deg (default profile: 65,115)")
      ->delimiter(',')
      ->expected(2)
      ->capture_default_str();
  cmd->add_option("--combine", args->combine, "sum or product of per-subcarrier profiles")->capture_default_str();
  cmd->add_option("--isa", args->isa, "fast kernel: auto|portable|avx2|avx512")->capture_default_str();
  cmd->add_flag("--near-field", args->near_field,
                "also time the near-field (range) search around each profile's maximum (near_field_median_ms)");
  cmd->add_option("--profile-out", args->profile_out,
                  "write the last fast profile: int32 n_phi, int32 n_theta, n_theta*n_phi float64 (phi fastest)");
  cmd->callback([args] { RunBench(*args); });
  return cmd;
}

}  // namespace wsr::bench
