#pragma once
// The team `wsr demo` runs, from one run of a dataset (recorded, or written by `wsr simulate`): the
// moving robot "rx" and one static robot per neighbour log, with what their services need — MACs,
// ground-truth positions, files — and the replay's timing.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wsr/csi/csi_record.hpp"
#include "wsr/dataset/dataset_layout.hpp"
#include "wsr/trajectory/trajectory.hpp"

namespace wsr::cli {

struct DemoRobot {
  std::string name;
  csi::MacAddress mac{};
  std::string csi_path;                       // its .dat log (replayed by its csi-capture)
  std::optional<Eigen::Vector3d> position_m;  // static robots: ground truth
  bool moving = false;
  double csi_first_s = 0.0;  // host time of its first wsr-format record, s (0: none)
};

struct DemoTeam {
  std::string location, run;          // of the dataset run
  std::vector<DemoRobot> robots;      // the moving robot first, then the neighbours by name
  std::vector<std::string> left_out;  // one line per neighbour left out, and why
  int channel = 108;                  // from the run's ground truth
  trajectory::TrajectoryFormat displacement = trajectory::TrajectoryFormat::kT265;
  std::string trajectory_path;                // the moving robot's displacement trajectory
  Eigen::Vector3d antenna_offset_m{0, 0, 0};  // of the displacement (the dataset config's)
  Eigen::Vector3d truth_origin_m{0, 0, 0};    // the moving robot at the start of its motion (mocap)
  // A ground robot's aperture is planar; a drone's needs spatial steering (azimuth and elevation):
  // more than 10 cm of height change over the motion (mocap) tells them apart.
  bool spatial = false;
  // Replay timing. The moving robot's trajectory and CSI share its clock; the neighbours' logs start
  // with the same lead over it as the moving robot's CSI has over its trajectory.
  double rx_reference_time_s = 0.0;  // the moving robot's time that maps to the replay start
  double lead_s = 0.0;               // its CSI's lead over that instant
  double duration_s = 0.0;           // recorded length from the reference, s
  const DemoRobot* Find(const std::string& name) const;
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

}  // namespace wsr::cli
