#include "demo_report.hpp"

#include <cstdio>

#include "wsr/core/angles.hpp"
#include "wsr/core/statistics.hpp"
#include "wsr/pipeline/bearing_pipeline.hpp"

namespace wsr::cli {
namespace {

using nlohmann::json;

json BearingJson(const DemoTeam& team, const std::string& robot, const std::string& neighbour,
                 const std::optional<DemoAnswer>& answer) {
  json j = {{"robot", robot}, {"neighbour", neighbour}, {"run", team.run}};
  if (!answer) {
    j["status"] = "NO_ANSWER";
    return j;
  }
  const DemoAnswer& b = *answer;
  j["status"] = b.status_name;
  j["latency_ms"] = b.latency_ms;
  j["packets_used"] = b.packets_used;
  if (!b.ok) {
    j["status_message"] = b.status_message;
    j["accepted"] = false;
    return j;
  }
  j["azimuth_deg"] = b.azimuth_deg;
  j["elevation_deg"] = b.elevation_deg;
  j["profile_variance"] = b.profile_variance;
  j["accepted"] = b.accepted;
  const DemoRobot* from = team.Find(robot);
  const std::optional<Eigen::Vector3d> nb_m = team.NeighbourTruthM(robot, neighbour);
  if (from && nb_m) {
    const pipeline::TrueBearing truth = pipeline::BearingBetween(from->truth_origin_m, *nb_m);
    j["groundtruth_azimuth_deg"] = truth.azimuth_deg;
    if (team.spatial) {
      const double truth_elevation_deg = 90.0 - truth.polar_deg;
      j["groundtruth_elevation_deg"] = truth_elevation_deg;
      j["elevation_error_deg"] = truth_elevation_deg - b.elevation_deg;
    }
    j["error_deg"] = WrapDeg180(truth.azimuth_deg - b.azimuth_deg);
  }
  return j;
}

json LocalizationJson(const DemoTeam& team, const std::string& robot, const DemoOutcome& outcome) {
  json j = {{"robot", robot}, {"run", team.run}};
  const auto it = outcome.located.find(robot);
  if (it == outcome.located.end()) {
    j["ok"] = false;
    j["status"] = "no localization published";
    return j;
  }
  const DemoLocalization& l = it->second;
  j["ok"] = l.ok;
  j["status"] = l.ok ? "ok" : l.status_message;
  j["rays_used"] = l.rays_used;
  const DemoRobot* r = team.Find(robot);
  if (r) j["truth"] = {r->truth_origin_m.x(), r->truth_origin_m.y()};
  if (l.ok && r) {
    j["position"] = {l.x_m, l.y_m};
    j["error_m"] = (Eigen::Vector2d(l.x_m, l.y_m) - r->truth_origin_m.head<2>()).norm();
  }
  return j;
}

// std::to_string's six decimals cut to 'width' characters (the table's format since its first version).
std::string Cut(double v, std::size_t width) { return std::to_string(v).substr(0, width); }

void PrintBearingRow(const json& j) {
  const std::string robot = j["robot"], nb = j["neighbour"], status = j["status"];
  if (status == "NO_ANSWER") {
    std::printf("%-4s %-4s %10s %10s %9s %9s %-9s %6s %10s  no answer\n", robot.c_str(), nb.c_str(), "-", "-", "-", "-",
                "-", "-", "-");
  } else if (status == "OK") {
    const bool truth = j.contains("groundtruth_azimuth_deg");
    std::printf(
        "%-4s %-4s %10.2f %10s %9s %9.3f %-9s %6u %10.1f  OK\n", robot.c_str(), nb.c_str(),
        j["azimuth_deg"].get<double>(), truth ? Cut(j["groundtruth_azimuth_deg"].get<double>(), 7).c_str() : "-",
        truth ? Cut(j["error_deg"].get<double>(), 6).c_str() : "-", j["profile_variance"].get<double>(),
        j["accepted"].get<bool>() ? "yes" : "no", j["packets_used"].get<unsigned>(), j["latency_ms"].get<double>());
  } else {
    std::printf("%-4s %-4s %10s %10s %9s %9s %-9s %6u %10s  %s: %s\n", robot.c_str(), nb.c_str(), "-", "-", "-", "-",
                "no", j["packets_used"].get<unsigned>(), "-", status.c_str(),
                j["status_message"].get<std::string>().c_str());
  }
}

}  // namespace

json DemoReportJson(const DemoTeam& team, const DemoOutcome& outcome) {
  json out = {{"bearings", json::array()}, {"localizations", json::array()}};
  for (const auto& [key, answer] : outcome.answers)
    out["bearings"].push_back(BearingJson(team, key.first, key.second, answer));
  for (const DemoRobot& r : team.robots) {
    if (r.moving) out["localizations"].push_back(LocalizationJson(team, r.name, outcome));
  }
  const DemoRounds& rep = outcome.repeats;
  if (rep.rounds > 0) {
    json j = {{"rounds", rep.rounds},
              {"requested", rep.requested},
              {"by_status", rep.by_status},
              {"pending_at_end", rep.pending_at_end}};
    if (!rep.latency_ms.empty()) {
      j["latency_p50_ms"] = Percentile(rep.latency_ms, 0.5);
      j["latency_p99_ms"] = Percentile(rep.latency_ms, 0.99);
    }
    out["repeats"] = j;
  }
  return out;
}

bool AnyUnanswered(const DemoOutcome& outcome) {
  for (const auto& [key, answer] : outcome.answers) {
    if (!answer) return true;
  }
  return false;
}

void PrintDemoReport(const json& report) {
  std::printf("\n%-4s %-4s %10s %10s %9s %9s %-9s %6s %10s  %s\n", "from", "to", "az_deg", "truth_deg", "error_deg",
              "variance", "accepted", "pkts", "latency_ms", "status");
  for (const json& b : report["bearings"]) PrintBearingRow(b);
  for (const json& l : report["localizations"]) {
    const std::string robot = l["robot"];
    if (l["ok"].get<bool>()) {
      std::printf("\nlocalization %s: (%.3f, %.3f) m from %d rays, truth (%.3f, %.3f) m, error %.3f m\n", robot.c_str(),
                  l["position"][0].get<double>(), l["position"][1].get<double>(), l["rays_used"].get<int>(),
                  l["truth"][0].get<double>(), l["truth"][1].get<double>(), l["error_m"].get<double>());
    } else {
      std::printf("\nlocalization %s: failed: %s\n", robot.c_str(), l["status"].get<std::string>().c_str());
    }
  }
  if (report.contains("repeats")) {
    const json& r = report["repeats"];
    std::printf("\nrepeated rounds: %d, %d bearings asked, %d pending at the end; by status:", r["rounds"].get<int>(),
                r["requested"].get<int>(), r["pending_at_end"].get<int>());
    for (const auto& [status, n] : r["by_status"].items()) std::printf(" %s %d", status.c_str(), n.get<int>());
    if (r.contains("latency_p50_ms")) {
      std::printf("; latency p50 %.1f ms, p99 %.1f ms", r["latency_p50_ms"].get<double>(),
                  r["latency_p99_ms"].get<double>());
    }
    std::printf("\n");
  }
}

}  // namespace wsr::cli
