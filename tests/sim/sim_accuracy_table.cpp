// Prints the accuracy tables of docs/simulation.md: bearings from the production pipeline on
// simulated runs of the shipped scenarios, and how the error grows with noise, frame loss and
// odometry drift. Usage: sim_accuracy_table [seeds (default 10)]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim_support.hpp"
#include "wsr/config/scenario_loader.hpp"
#include "wsr/core/statistics.hpp"

using namespace wsr;

namespace {

struct Stats {
  std::vector<double> az_start, az_centroid, polar;
  std::vector<std::vector<double>> estimates_per_link;  // [link][seed]: the run-to-run spread
  std::vector<std::vector<double>> centroid_per_link;   // [link][seed]
  int failed = 0;
  int rejected = 0;
};

// The table's statistics are of absolute errors.
std::vector<double> Abs(std::vector<double> v) {
  for (double& x : v) x = std::abs(x);
  return v;
}
double MeanAbs(const std::vector<double>& v) { return Mean(Abs(v)); }
double PercentileAbs(const std::vector<double>& v, double q) { return Percentile(Abs(v), q); }

sim::Scenario Load(const std::string& name) {
  return config::LoadScenarioFile(std::string(WSR_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml");
}

// 'mode' empty = the pipeline's default (BearingConfig{}.subcarriers).
Stats Evaluate(sim::Scenario s, int seeds, sim::PoseSensor sensor, bool spatial,
               std::optional<pipeline::SubcarrierMode> mode = std::nullopt) {
  Stats st;
  for (int seed = 1; seed <= seeds; ++seed) {
    s.seed = static_cast<uint64_t>(seed) * 7919u;
    const auto run = simtest::RunScenario(s);
    pipeline::BearingConfig cfg = simtest::ConfigFor(s, spatial);
    if (mode) cfg.subcarriers = *mode;
    const auto links = simtest::EvaluateRun(s, run, sensor, cfg);
    for (std::size_t k = 0; k < links.size(); ++k) {
      const auto& l = links[k];
      if (l.status != pipeline::BearingStatus::kOk) {
        ++st.failed;
        continue;
      }
      if (l.profile_variance >= cfg.variance_threshold) ++st.rejected;
      if (st.estimates_per_link.size() <= k) st.estimates_per_link.resize(k + 1);
      st.estimates_per_link[k].push_back(l.azimuth_error_deg);
      if (st.centroid_per_link.size() <= k) st.centroid_per_link.resize(k + 1);
      st.centroid_per_link[k].push_back(WrapDeg180(run.truth.links[k].azimuth_from_centroid_deg - l.est_azimuth_deg));
      st.az_start.push_back(l.azimuth_error_deg);
      st.az_centroid.push_back(WrapDeg180(run.truth.links[k].azimuth_from_centroid_deg - l.est_azimuth_deg));
      st.polar.push_back(run.truth.links[k].polar_from_centroid_deg - l.est_polar_deg);
    }
  }
  return st;
}

// RMS over links of the standard deviation of the azimuth error across seeds: the random part of
// the error (the mean columns also hold the geometric near-field bias, identical for every seed).
double Spread(const Stats& st) {
  double sum = 0.0;
  int n = 0;
  for (const auto& v : st.estimates_per_link) {
    if (v.size() < 2) continue;
    double m = 0.0;
    for (double x : v) m += x;
    m /= v.size();
    double var = 0.0;
    for (double x : v) var += WrapDeg180(x - m) * WrapDeg180(x - m);
    sum += var / (v.size() - 1);
    ++n;
  }
  return n ? std::sqrt(sum / n) : NAN;
}

void Header(const char* first, bool with_polar) {
  std::printf(
      "| %s | links | mean abs az err vs start (deg) | mean abs az err vs centroid (deg) | median / p90 vs centroid "
      "(deg) | seed-to-seed spread (deg) |%s failed | variance-rejected |\n",
      first, with_polar ? " mean abs polar err vs centroid (deg) |" : "");
  std::printf("|---|---|---|---|---|---|%s---|---|\n", with_polar ? "---|" : "");
}

void Row(const std::string& label, const Stats& st, bool with_polar, bool spatial = false) {
  const std::size_t n = st.az_start.size() + st.failed;
  std::printf("| %s | %zu | %.2f | %.2f | %.2f / %.2f | %.2f |", label.c_str(), n, MeanAbs(st.az_start),
              MeanAbs(st.az_centroid), PercentileAbs(st.az_centroid, 0.5), PercentileAbs(st.az_centroid, 0.9),
              Spread(st));
  if (with_polar) {
    if (spatial)
      std::printf(" %.2f |", MeanAbs(st.polar));
    else
      std::printf(" (2D) |");
  }
  std::printf(" %d | %d |\n", st.failed, st.rejected);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 10;
  std::printf(
      "Seeds per row: %d (3 links each). Displacement from motion capture unless stated. Default BearingConfig\n"
      "(subcarrier mode %d = SubcarrierMode::%s) unless stated.\n\n",
      seeds, static_cast<int>(pipeline::BearingConfig{}.subcarriers),
      pipeline::BearingConfig{}.subcarriers == pipeline::SubcarrierMode::kCentre            ? "kCentre"
      : pipeline::BearingConfig{}.subcarriers == pipeline::SubcarrierMode::kAllSlopeRemoved ? "kAllSlopeRemoved"
                                                                                            : "other");

  std::printf("### Scenarios\n\n");
  Header("scenario", true);
  Row("LOS default (20 dB, 2 % loss)", Evaluate(Load("default"), seeds, sim::PoseSensor::kMocap, false), true);
  {
    sim::Scenario far = Load("default");
    far.room.x_min_m = far.room.y_min_m = -25;
    far.room.x_max_m = far.room.y_max_m = 25;
    const Eigen::Vector3d rx0 = far.robots[far.RequesterIndex()].trajectory.start_m;
    for (auto& r : far.robots) {
      if (r.role == sim::Role::kNeighbour)
        r.trajectory.start_m.head<2>() = rx0.head<2>() + 5.0 * (r.trajectory.start_m - rx0).head<2>();
    }
    Row("LOS default, links 5x farther (18-20 m)", Evaluate(far, seeds, sim::PoseSensor::kMocap, false), true);
  }
  Row("LOS default, t265 displacement", Evaluate(Load("default"), seeds, sim::PoseSensor::kT265, false), true);
  Row("LOS default, wheel-odometry displacement", Evaluate(Load("default"), seeds, sim::PoseSensor::kOdom, false),
      true);
  {
    const Stats nlos = Evaluate(Load("nlos_office"), seeds, sim::PoseSensor::kMocap, false);
    Row("NLOS office (all links)", nlos, true);
    const char* names[] = {"NLOS office: tx2 behind 12 dB wall", "NLOS office: tx3 behind 8 dB wall",
                           "NLOS office: tx4 in LOS"};
    for (std::size_t k = 0; k < nlos.estimates_per_link.size() && k < 3; ++k) {
      Stats one;
      one.az_start = nlos.estimates_per_link[k];
      one.az_centroid = nlos.centroid_per_link[k];
      one.estimates_per_link = {nlos.estimates_per_link[k]};
      Row(names[k], one, true);
    }
  }
  Row("3D drone, helix (spatial steering)", Evaluate(Load("drone_3d"), seeds, sim::PoseSensor::kMocap, true), true,
      true);
  Row("3D drone, t265 displacement", Evaluate(Load("drone_3d"), seeds, sim::PoseSensor::kT265, true), true, true);

  std::printf("\n### Noise (LOS default, SNR per record)\n\n");
  Header("SNR (dB)", false);
  for (double snr : {40.0, 20.0, 10.0, 0.0, -5.0, -8.0, -10.0, -12.0, -15.0}) {
    sim::Scenario s = Load("default");
    s.radio.snr_db = snr;
    Row(std::to_string(static_cast<int>(snr)), Evaluate(s, seeds, sim::PoseSensor::kMocap, false), false);
  }

  std::printf(
      "\n### Noise with one interpolated centre value per packet (SubcarrierMode::kCentre, the reference's rule)\n\n");
  Header("SNR (dB)", false);
  for (double snr : {20.0, 0.0, -1.0, -2.0, -5.0, -10.0}) {
    sim::Scenario s = Load("default");
    s.radio.snr_db = snr;
    Row(std::to_string(static_cast<int>(snr)),
        Evaluate(s, seeds, sim::PoseSensor::kMocap, false, pipeline::SubcarrierMode::kCentre), false);
  }

  std::printf("\n### Frame loss (LOS default, 20 dB)\n\n");
  Header("loss per frame", false);
  for (double loss : {0.0, 0.2, 0.5, 0.6, 0.7, 0.8}) {
    sim::Scenario s = Load("default");
    s.radio.loss_probability = loss;
    char label[32];
    std::snprintf(label, sizeof label, "%.2f", loss);
    Row(label, Evaluate(s, seeds, sim::PoseSensor::kMocap, false), false);
  }

  std::printf("\n### Odometry drift (LOS default, 20 dB, displacement from the t265 log)\n\n");
  Header("t265 error model", false);
  struct Drift {
    const char* label;
    double pos, yaw, scale;
  };
  for (const Drift& d :
       {Drift{"none", 0.0, 0.0, 0.0}, Drift{"0.005 m/sqrt(m), 0.5 deg/sqrt(m) (default)", 0.005, 0.5, 0.0},
        Drift{"0.02 m/sqrt(m)", 0.02, 0.0, 0.0}, Drift{"0.05 m/sqrt(m)", 0.05, 0.0, 0.0},
        Drift{"0.1 m/sqrt(m)", 0.1, 0.0, 0.0}, Drift{"yaw 2 deg/sqrt(m)", 0.0, 2.0, 0.0},
        Drift{"yaw 5 deg/sqrt(m)", 0.0, 5.0, 0.0}, Drift{"yaw 10 deg/sqrt(m)", 0.0, 10.0, 0.0},
        Drift{"scale +5 %", 0.0, 0.0, 0.05}, Drift{"scale +10 %", 0.0, 0.0, 0.10},
        Drift{"scale -10 %", 0.0, 0.0, -0.10}}) {
    sim::Scenario s = Load("default");
    s.sensors.t265.noise_std_m = 0.001;
    s.sensors.t265.drift_std_m_per_sqrt_m = d.pos;
    s.sensors.t265.yaw_drift_std_deg_per_sqrt_m = d.yaw;
    s.sensors.t265.scale_error_ratio = d.scale;
    Row(d.label, Evaluate(s, seeds, sim::PoseSensor::kT265, false), false);
  }
  return 0;
}
