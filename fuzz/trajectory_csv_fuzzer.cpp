// The trajectory CSV reader on arbitrary text. Input: [format][CSV text], format = byte % 4 (mocap,
// t265, odom, generic). Bad text is an InputError; what parses is sorted by time, finite, survives
// FormatTrajectoryCsv and a second parse with the same rows, and feeds the pose helpers.
#include <cmath>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "wsr/core/error.hpp"
#include "wsr/trajectory/trajectory.hpp"

using wsr::trajectory::PoseSample;
using wsr::trajectory::TrajectoryFormat;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const TrajectoryFormat kFormats[] = {TrajectoryFormat::kMocap, TrajectoryFormat::kT265,
                                              TrajectoryFormat::kOdom, TrajectoryFormat::kGeneric};
  const TrajectoryFormat format = kFormats[data[0] % 4];
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  std::vector<PoseSample> poses;
  wsr::trajectory::TrajectoryReport report;
  try {
    poses = wsr::trajectory::ParseTrajectoryCsv(text, format, "fuzz.csv", &report);
  } catch (const wsr::InputError&) {
    return 0;
  }
  if (report.rows != poses.size()) wsr::fuzz::Violated("report.rows differs from the rows returned");
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (!std::isfinite(poses[i].t_s) || !poses[i].position_m.allFinite()) wsr::fuzz::Violated("a non-finite pose");
    if (i > 0 && poses[i].t_s < poses[i - 1].t_s) wsr::fuzz::Violated("poses not sorted by time");
  }
  const std::string again = wsr::trajectory::FormatTrajectoryCsv(poses, format);
  try {
    if (wsr::trajectory::ParseTrajectoryCsv(again, format, "again.csv").size() != poses.size()) {
      wsr::fuzz::Violated("FormatTrajectoryCsv output parses to a different number of rows");
    }
  } catch (const wsr::InputError& e) {
    wsr::fuzz::Violated(std::string("FormatTrajectoryCsv output does not parse: ") + e.what());
  }
  const std::vector<PoseSample> moved = wsr::trajectory::ApplyAntennaOffset(poses, Eigen::Vector3d(0.1, -0.07, 0.06));
  const wsr::trajectory::MotionSegment segment = wsr::trajectory::DetectMotionSegment(moved);
  if (segment.end > moved.size()) wsr::fuzz::Violated("motion segment past the end");
  if (!moved.empty()) {
    std::size_t hint = 0;
    const double t0 = moved.front().t_s, t1 = moved.back().t_s;
    for (int k = 0; k <= 4; ++k) (void)wsr::trajectory::InterpolatePosition(moved, t0 + (t1 - t0) * k / 4.0, &hint);
  }
  return 0;
}
