// Prints the near-field tables of docs/accuracy.md: bearings from the start pose and ranges from the
// production pipeline (origin start_pose) on simulated runs, against the simulator's geometry; and
// how the range error grows with distance and shrinks with aperture length.
// Usage: sim_near_field_table [seeds (default 5)]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim_support.hpp"
#include "wsr/config/scenario_loader.hpp"
#include "wsr/core/statistics.hpp"

using namespace wsr;

namespace {

sim::Scenario Load(const std::string& name) {
  return config::LoadScenarioFile(std::string(WSR_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml");
}

struct Stats {
  std::vector<double> az_near, az_plane;  // |error| vs the start pose, deg
  std::vector<double> range_abs, range_rel;
  int links = 0, failed = 0, unresolved = 0, in_1s = 0, in_2s = 0;
};

Stats Evaluate(sim::Scenario s, int seeds, sim::PoseSensor sensor) {
  Stats st;
  for (int seed = 1; seed <= seeds; ++seed) {
    s.seed = static_cast<uint64_t>(seed) * 7919u;
    const auto run = simtest::RunScenario(s);
    pipeline::BearingConfig near = simtest::ConfigFor(s, false);
    near.origin = pipeline::BearingOrigin::kStartPose;
    const pipeline::BearingConfig plane = simtest::ConfigFor(s, false);
    const auto near_links = simtest::EvaluateRun(s, run, sensor, near);
    const auto plane_links = simtest::EvaluateRun(s, run, sensor, plane);
    for (std::size_t k = 0; k < near_links.size(); ++k) {
      const auto& l = near_links[k];
      ++st.links;
      if (l.status != pipeline::BearingStatus::kOk) {
        ++st.failed;
        continue;
      }
      st.az_near.push_back(std::abs(l.azimuth_error_deg));
      st.az_plane.push_back(std::abs(plane_links[k].azimuth_error_deg));
      if (!l.range_resolved) {
        ++st.unresolved;
        continue;
      }
      const double err = std::abs(l.est_range_m - l.true_range_m);
      st.range_abs.push_back(err);
      st.range_rel.push_back(err / l.true_range_m);
      st.in_1s += err <= l.range_sigma_m;
      st.in_2s += err <= 2.0 * l.range_sigma_m;
    }
  }
  return st;
}

void Header(const char* first) {
  std::printf(
      "| %s | links | mean abs az err vs start, near field (deg) | same, plane wave (deg) | unresolved | median abs "
      "range err (m) | median rel. range err | within 1 sigma / 2 sigma |\n",
      first);
  std::printf("|---|---|---|---|---|---|---|---|\n");
}

void Row(const std::string& label, const Stats& st) {
  const int resolved = static_cast<int>(st.range_abs.size());
  const double ok = static_cast<double>(st.links - st.failed);
  std::printf("| %s | %d | %.2f | %.2f | %.0f %% |", label.c_str(), st.links, Mean(st.az_near), Mean(st.az_plane),
              ok > 0 ? 100.0 * st.unresolved / ok : NAN);
  if (resolved > 0) {
    std::printf(" %.2f | %.2f | %.0f %% / %.0f %% |\n", Percentile(st.range_abs, 0.5), Percentile(st.range_rel, 0.5),
                100.0 * st.in_1s / resolved, 100.0 * st.in_2s / resolved);
  } else {
    std::printf(" - | - | - |\n");
  }
  std::fflush(stdout);
}

// The default team with every neighbour moved to 'distance_m' from the requester's start (same
// direction and height) and the requester's semicircle 'aperture_m' long.
sim::Scenario Geometry(double distance_m, double aperture_m) {
  sim::Scenario s = Load("default");
  const double half = distance_m + 5.0;
  s.room.x_min_m = s.room.y_min_m = -half;
  s.room.x_max_m = s.room.y_max_m = half;
  sim::RobotSpec& rx = s.robots[s.RequesterIndex()];
  const Eigen::Vector3d rx0 = rx.trajectory.start_m;
  for (auto& r : s.robots) {
    if (r.role != sim::Role::kNeighbour) continue;
    const Eigen::Vector2d d = (r.trajectory.start_m - rx0).head<2>();
    r.trajectory.start_m.head<2>() = rx0.head<2>() + distance_m * d.normalized();
  }
  for (auto& seg : rx.trajectory.segments) {
    if (seg.kind == sim::MotionSegment::Kind::kArc) seg.radius_m = aperture_m / (std::abs(seg.sweep_deg) * kPi / 180.0);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 5;
  std::printf("Seeds per row: %d (3 links each). Origin start_pose against the plane wave (aperture_centroid).\n\n",
              seeds);
  std::printf("### Scenarios\n\n");
  Header("scenario");
  Row("LOS default, mocap", Evaluate(Load("default"), seeds, sim::PoseSensor::kMocap));
  Row("LOS default, t265", Evaluate(Load("default"), seeds, sim::PoseSensor::kT265));
  Row("NLOS office, mocap", Evaluate(Load("nlos_office"), seeds, sim::PoseSensor::kMocap));

  std::printf("\n### Distance x aperture (LOS default geometry, mocap, semicircle of the given length)\n\n");
  Header("distance (m), aperture (m)");
  for (double d : {2.0, 4.0, 8.0, 16.0}) {
    for (double a : {0.5, 1.0, 2.0}) {
      char label[48];
      std::snprintf(label, sizeof label, "%.0f, %.1f", d, a);
      Row(label, Evaluate(Geometry(d, a), seeds, sim::PoseSensor::kMocap));
    }
  }
  return 0;
}
