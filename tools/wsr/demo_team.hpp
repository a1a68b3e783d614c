#pragma once
// The team `wsr demo` runs, with what their services need — MACs, ground-truth positions, files — and the
// replay's timing. Either from one run of a dataset (recorded, or written by `wsr simulate`): the moving
// robot "rx" and one static robot per neighbour log; or, for a live simulation with several requesters,
// from the scenario itself: every requester moving, the truth from the scenario's geometry.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wsr/csi/csi_record.hpp"
#include "wsr/dataset/dataset_layout.hpp"
#include "wsr/sim/scenario.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::cli {

struct DemoRobot {
  std::string name;
  csi::MacAddress mac{};
  std::string csi_path;                       // its .dat log (replayed by its csi-capture)
  std::optional<Eigen::Vector3d> position_m;  // a robot that never moves: where it stands (ground truth)
  bool moving = false;
  double csi_first_s = 0.0;  // host time of its first wsr-format record, s (0: none)
  // A live simulation: the scenario robot whose streams the simulated sources give this robot ("" = replay).
  std::string sim_name;
  // A moving robot: where its first motion starts, and where each neighbour stands meanwhile (none for a
  // neighbour that moves then): the truth of its first round of bearings and the positions its localizer
  // is given.
  Eigen::Vector3d truth_origin_m{0, 0, 0};
  std::map<std::string, Eigen::Vector3d> neighbour_truth_m;
};

struct DemoTeam {
  std::string location, run;          // of the dataset run
  std::vector<DemoRobot> robots;      // the moving robots first, then the neighbours by name
  std::vector<std::string> left_out;  // one line per neighbour left out, and why
  int channel = 108;                  // from the run's ground truth
  trajectory::TrajectoryFormat displacement = trajectory::TrajectoryFormat::kT265;
  std::string trajectory_path;                // the moving robot's displacement trajectory
  Eigen::Vector3d antenna_offset_m{0, 0, 0};  // of the displacement (the dataset config's)
  // A ground robot's aperture is planar; a drone's needs spatial steering (azimuth and elevation):
  // more than 10 cm of height change over the motion (mocap) tells them apart.
  bool spatial = false;
  // Replay timing. The moving robot's trajectory and CSI share its clock; the neighbours' logs start
  // with the same lead over it as the moving robot's CSI has over its trajectory.
  double rx_reference_time_s = 0.0;  // the moving robot's time that maps to the replay start
  double lead_s = 0.0;               // its CSI's lead over that instant
  double duration_s = 0.0;           // recorded length from the reference, s
  const DemoRobot* Find(const std::string& name) const;
  // Where 'neighbour' stood during 'robot's first motion (ground truth), if known.
  std::optional<Eigen::Vector3d> NeighbourTruthM(const std::string& robot, const std::string& neighbour) const;
  // The time in 'robot's log that maps to the replay start (never negative).
  double ReferenceTimeOf(const DemoRobot& robot) const;
};

// The run of 'runs' that 'which' names (a run stamp, a location, or LOCATION/STAMP; "" = the first).
// Throws InputError naming 'root' when there is none.
const dataset::RunFiles& SelectRun(const std::vector<dataset::RunFiles>& runs, const std::string& which,
                                   const std::string& root);

// Reads the run's logs, ground truth and trajectories (dataset::ReadRunTeam: the team resolved as
// `wsr eval` does). Throws InputError when the run lacks the displacement, the motion-capture
// trajectory or the ground truth. A neighbour whose MAC cannot be told is left out.
DemoTeam ResolveDemoTeam(const dataset::RunFiles& run, const dataset::DatasetConfig& config,
                         trajectory::TrajectoryFormat displacement);

// The team of a live simulation with several requesters, straight from the scenario (`wsr simulate` writes
// one run per requester, so no single run describes it): every requester moving, first in the file's
// order, then the neighbours by name; each requester's truth is its position where its first drive
// starts and every other robot's position then (none for a robot that drives during that drive). The
// services step 'scenario_file' live. Throws InputError when a requester never drives.
DemoTeam ResolveScenarioTeam(const sim::Scenario& scenario, trajectory::TrajectoryFormat displacement);

}  // namespace wsr::cli
