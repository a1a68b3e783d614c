#pragma once
// Robot trajectories: timestamped antenna positions, from the dataset's CSV layouts or any source.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace wsr::trajectory {

struct PoseSample {
  double t_s = 0.0;  // seconds on the logging robot's host clock
  Eigen::Vector3d position_m{0, 0, 0};
  std::optional<Eigen::Quaterniond> orientation;  // body → world, when the source has one
};

enum class TrajectoryFormat {
  kMocap,    // t, 0, x, y, z                         (motion capture, world frame)
  kT265,     // sec, nsec, x, y, z, qx, qy, qz, qw, vx, vy, vz, wx, wy, wz
  kOdom,     // same 15 columns as T265 (wheel odometry, z = 0)
  kGeneric,  // sec, nsec, x, y, z, qx, qy, qz, qw
};
const char* ToString(TrajectoryFormat format);
std::optional<TrajectoryFormat> ParseTrajectoryFormat(const std::string& name);

// What parsing found that the caller should report (it is not fatal).
struct TrajectoryReport {
  std::size_t rows = 0;
  std::size_t rows_out_of_order = 0;  // rows whose time is before the previous row's
  std::size_t first_out_of_order_line = 0;
};

// Parses CSV text; trailing commas and blank lines are accepted. Throws InputError naming
// 'source_name', the line and the column for malformed rows, NaN/Inf values and a quaternion of
// zero norm. Rows out of time order (real mocap logs have a few) are counted in 'report' and the
// result is stably sorted by time, as the reference does.
std::vector<PoseSample> ParseTrajectoryCsv(const std::string& text, TrajectoryFormat format,
                                           const std::string& source_name, TrajectoryReport* report = nullptr);
std::vector<PoseSample> ReadTrajectoryFile(const std::string& path, TrajectoryFormat format,
                                           TrajectoryReport* report = nullptr);
// Writes 'poses' in 'format' (mocap: t,0,x,y,z; others: the 15/9-column layouts), trailing comma
// on every line like the dataset.
std::string FormatTrajectoryCsv(const std::vector<PoseSample>& poses, TrajectoryFormat format);

// Heading (yaw about +z) of a quaternion: atan2 of the rotated x axis, radians.
double HeadingRad(const Eigen::Quaterniond& q);

// Adds the antenna's offset from the pose origin. When orientation is known, the offset is rotated
// by the heading change since the first pose (the offset is measured in the start pose's frame),
// which is how the dataset's offsets are defined; otherwise it is added unrotated.
std::vector<PoseSample> ApplyAntennaOffset(const std::vector<PoseSample>& poses, const Eigen::Vector3d& offset_m);

// The moving part of a trajectory: rows [begin, end) where the robot has left its start position
// by more than 'threshold_m' on some axis and not yet settled at its end position.
struct MotionSegment {
  std::size_t begin = 0;
  std::size_t end = 0;  // exclusive
  bool empty() const { return end <= begin; }
};
MotionSegment DetectMotionSegment(const std::vector<PoseSample>& poses, double threshold_m = 0.006);

// Linear interpolation of position at time 't_s'. nullopt outside [front().t_s, back().t_s].
// 'hint' speeds up monotone queries (pass the previous result's index, start at 0).
std::optional<Eigen::Vector3d> InterpolatePosition(const std::vector<PoseSample>& poses, double t_s,
                                                   std::size_t* hint = nullptr);

}  // namespace wsr::trajectory
