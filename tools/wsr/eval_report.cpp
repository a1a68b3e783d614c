#include "eval_report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "plot.hpp"
#include "wsr/core/error.hpp"
#include "wsr/core/statistics.hpp"

namespace wsr::cli {
namespace {

namespace fs = std::filesystem;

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

}  // namespace

void PrintEvalSummary(const EvalReport& report) {
  // Summary: per set, then pooled LOS / NLOS.
  std::map<std::string, Group> groups;
  for (const dataset::Sample* s : report.samples) {
    groups[s->set].name = s->set;
    groups[s->set].samples.push_back(s);
    const std::string pooled = s->nlos ? "NLOS (pooled)" : "LOS (pooled)";
    groups["~" + pooled].name = pooled;
    groups["~" + pooled].samples.push_back(s);
  }
  std::printf("wsr eval: %zu runs (%zu skipped), %zu samples, displacement %s, %s, threshold %.2f\n",
              report.runs.size(), report.skipped_runs, report.samples.size(), report.displacement.c_str(),
              report.bearing.compat ? "compat (published toolbox)" : ToString(report.bearing.method),
              report.bearing.variance_threshold);
  PrintHeader("|azimuth error| in degrees: all valid samples, then kept after rejection (k.*)");
  for (const auto& [key, g] : groups) {
    std::vector<double> a, k;
    double ms = 0;
    std::size_t valid = 0;
    for (const auto* s : g.samples) {
      if (s->status != pipeline::BearingStatus::kOk) continue;
      ++valid;
      a.push_back(std::abs(s->azimuth_error_deg));
      if (!s->rejected) k.push_back(std::abs(s->azimuth_error_deg));
      ms += s->compute_ms;
    }
    std::vector<double> le;
    for (const auto& r : report.runs) {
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
    for (const auto& l : report.protocol) {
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
}

PublishedErrors PrintPublishedComparison(const EvalReport& report, const std::string& reference) {
  // The published toolbox's results for the same samples, when available ([0] LOS, [1] NLOS).
  PublishedErrors out;
  std::string& ref_path = out.ref_path;
  ref_path = reference;
  std::error_code ec;
  if (ref_path.empty() && fs::is_regular_file(report.dataset + "/reference_results_dev.json", ec)) {
    ref_path = report.dataset + "/reference_results_dev.json";
  }
  if (!ref_path.empty() && (report.displacement_format == trajectory::TrajectoryFormat::kT265 ||
                            report.displacement_format == trajectory::TrajectoryFormat::kMocap)) {
    std::ifstream in(ref_path);
    if (!in) throw InputError(ref_path + ": cannot open reference results");
    const nlohmann::json ref = nlohmann::json::parse(in, nullptr, false);
    if (ref.is_discarded() || !ref.is_array()) throw InputError(ref_path + ": not a JSON array of samples");
    const std::string suffix = report.displacement_format == trajectory::TrajectoryFormat::kT265 ? "t265" : "gt";
    std::map<std::string, const nlohmann::json*> by_key;
    for (const auto& r : ref) {
      by_key[r.value("set", "") + "/" + r.value("location_dir", "") + "/" + r.value("run_timestamp", "") + "/" +
             r.value("tx", "")] = &r;
    }
    PrintHeader(("published toolbox (" + ref_path + ", " + suffix + ") on the same samples, vs. this run").c_str());
    for (const bool nlos : {false, true}) {
      std::vector<double> ra, rk, oa, ok;
      std::size_t matched = 0;
      for (const dataset::Sample* s : report.samples) {
        if (s->nlos != nlos || s->status != pipeline::BearingStatus::kOk) continue;
        const auto it = by_key.find(s->set + "/" + s->location + "/" + s->run + "/" + s->neighbour);
        if (it == by_key.end()) continue;
        const nlohmann::json& r = *it->second;
        const double err = std::abs(r.value("ref_azimuth_error_" + suffix, NAN));
        const double var = r.value("ref_profile_variance_" + suffix, NAN);
        if (!std::isfinite(err)) continue;
        ++matched;
        ra.push_back(err);
        if (!(var >= report.bearing.variance_threshold)) rk.push_back(err);
        oa.push_back(std::abs(s->azimuth_error_deg));
        if (!s->rejected) ok.push_back(std::abs(s->azimuth_error_deg));
      }
      PrintRow(nlos ? "NLOS published" : "LOS published", ra, rk, matched, NAN, NAN, 0, NAN);
      out.all[nlos] = ra;
      out.kept[nlos] = rk;
      PrintRow(nlos ? "NLOS this run" : "LOS this run", oa, ok, matched, NAN, NAN, 0, NAN);
    }
  }
  return out;
}

void DrawEvalCdf(const EvalReport& report, const PublishedErrors& pub, const std::string& png_path) {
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
  const std::string ref_name = fs::path(pub.ref_path).filename().string();
  CdfFigure cdf;
  std::string dataset_name = fs::path(report.dataset).lexically_normal().filename().string();
  if (dataset_name.empty())
    dataset_name = fs::path(report.dataset).lexically_normal().parent_path().filename().string();
  cdf.title = "CDF of |azimuth error|: " + dataset_name + ", displacement " + report.displacement;
  char threshold[32];
  std::snprintf(threshold, sizeof(threshold), "%.2f", report.bearing.variance_threshold);
  const bool have_published = !pub.all[0].empty() || !pub.all[1].empty();
  cdf.subtitle =
      std::string("wsr ") +
      (report.bearing.compat ? "compat (the published toolbox's algorithm)" : ToString(report.bearing.method)) +
      "; kept = profile variance below " + threshold;
  if (have_published) cdf.subtitle += "; published toolbox: " + ref_name + ", same samples";
  for (const bool nlos : {false, true}) {
    std::vector<double> all_err, kept_err;
    for (const auto* s : report.samples) {
      if (s->nlos != nlos || s->status != pipeline::BearingStatus::kOk) continue;
      all_err.push_back(std::abs(s->azimuth_error_deg));
      if (!s->rejected) kept_err.push_back(std::abs(s->azimuth_error_deg));
    }
    if (all_err.empty()) continue;
    CdfPanel panel;
    panel.title = std::string(nlos ? "NLOS" : "LOS") + " (" + std::to_string(all_err.size()) + " valid samples)";
    panel.curves.push_back({label("wsr", "kept", kept_err), kept_err, ours, false});
    panel.curves.push_back({label("wsr", "all", all_err), all_err, ours, true});
    if (!pub.all[nlos].empty()) {
      panel.curves.push_back({label("published toolbox", "kept", pub.kept[nlos]), pub.kept[nlos], published, false});
      panel.curves.push_back({label("published toolbox", "all", pub.all[nlos]), pub.all[nlos], published, true});
    }
    cdf.panels.push_back(std::move(panel));
  }
  DrawErrorCdfPng(cdf, png_path);
}

}  // namespace wsr::cli
