#include "wsr/trajectory/trajectory.hpp"

#include "wsr/trajectory/plausibility.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "wsr/core/error.hpp"

namespace wsr::trajectory {
namespace {

std::size_t ColumnCount(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kMocap:
      return 5;
    case TrajectoryFormat::kT265:
    case TrajectoryFormat::kOdom:
      return 15;
    case TrajectoryFormat::kGeneric:
      return 9;
  }
  return 0;
}

std::string Trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

}  // namespace

const char* ToString(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kMocap:
      return "mocap";
    case TrajectoryFormat::kT265:
      return "t265";
    case TrajectoryFormat::kOdom:
      return "odom";
    case TrajectoryFormat::kGeneric:
      return "generic";
  }
  return "unknown";
}

std::optional<TrajectoryFormat> ParseTrajectoryFormat(const std::string& name) {
  if (name == "mocap" || name == "gt") return TrajectoryFormat::kMocap;
  if (name == "t265") return TrajectoryFormat::kT265;
  if (name == "odom") return TrajectoryFormat::kOdom;
  if (name == "generic") return TrajectoryFormat::kGeneric;
  return std::nullopt;
}

std::vector<PoseSample> ParseTrajectoryCsv(const std::string& text, TrajectoryFormat format,
                                           const std::string& source_name, TrajectoryReport* report) {
  TrajectoryReport local;
  TrajectoryReport& rep = report ? *report : local;
  rep = TrajectoryReport{};
  const std::size_t want = ColumnCount(format);
  std::vector<PoseSample> poses;
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  std::vector<double> v;
  while (std::getline(in, line)) {
    ++line_no;
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    if (line.back() == ',') line.pop_back();  // every dataset line ends with a comma
    v.clear();
    std::size_t start = 0;
    std::size_t column = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      const std::string field =
          Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      ++column;
      char* end = nullptr;
      errno = 0;
      const double value = std::strtod(field.c_str(), &end);
      if (field.empty() || end != field.c_str() + field.size()) {
        throw InputError(source_name + ":" + std::to_string(line_no) + ": column " + std::to_string(column) +
                         ": not a number: '" + field + "'");
      }
      if (!std::isfinite(value)) {
        throw InputError(source_name + ":" + std::to_string(line_no) + ": column " + std::to_string(column) +
                         ": non-finite value '" + field + "'");
      }
      v.push_back(value);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (v.size() != want) {
      throw InputError(source_name + ":" + std::to_string(line_no) + ": " + std::to_string(v.size()) + " values, the " +
                       ToString(format) + " layout has " + std::to_string(want));
    }
    PoseSample p;
    p.t_s = v[0] + 1e-9 * v[1];
    p.position_m = Eigen::Vector3d(v[2], v[3], v[4]);
    // The same bound as every position taken from the wire (plausibility.hpp says why).
    if (!PositionWithinBounds(p.position_m)) {
      throw InputError(source_name + ":" + std::to_string(line_no) + ": position (columns 3-5) outside ±" +
                       std::to_string(static_cast<int>(kMaxAbsPositionM)) + " m");
    }
    if (format != TrajectoryFormat::kMocap) {
      const Eigen::Quaterniond q(v[8], v[5], v[6], v[7]);  // w, x, y, z
      // A component beyond ~1e154 overflows the norm to infinity, and normalizing then gives the zero
      // quaternion (found by fuzz_trajectory_csv): no rotation at all, so refused like a zero norm.
      const double norm = q.norm();
      if (!(norm >= 1e-6) || !std::isfinite(norm)) {
        throw InputError(source_name + ":" + std::to_string(line_no) + ": quaternion (columns 6-9) has " +
                         (std::isfinite(norm) ? "zero norm" : "a norm beyond the double range"));
      }
      p.orientation = q.normalized();
    }
    if (!poses.empty() && p.t_s < poses.back().t_s) {
      if (rep.rows_out_of_order++ == 0) rep.first_out_of_order_line = line_no;
    }
    poses.push_back(p);
  }
  if (poses.empty()) throw InputError(source_name + ": no trajectory rows");
  rep.rows = poses.size();
  if (rep.rows_out_of_order > 0) {
    std::stable_sort(poses.begin(), poses.end(),
                     [](const PoseSample& a, const PoseSample& b) { return a.t_s < b.t_s; });
  }
  return poses;
}

std::vector<PoseSample> ReadTrajectoryFile(const std::string& path, TrajectoryFormat format, TrajectoryReport* report) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open trajectory: " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseTrajectoryCsv(ss.str(), format, path, report);
}

std::string FormatTrajectoryCsv(const std::vector<PoseSample>& poses, TrajectoryFormat format) {
  std::string out;
  char buf[512];
  for (const PoseSample& p : poses) {
    const Eigen::Quaterniond q = p.orientation.value_or(Eigen::Quaterniond::Identity());
    if (format == TrajectoryFormat::kMocap) {
      std::snprintf(buf, sizeof(buf), "%.6f,0.000000,%.6f,%.6f,%.6f,\n", p.t_s, p.position_m.x(), p.position_m.y(),
                    p.position_m.z());
    } else {
      const double sec = std::floor(p.t_s);
      const double nsec = std::round((p.t_s - sec) * 1e9);
      int n = std::snprintf(buf, sizeof(buf), "%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,", sec, nsec,
                            p.position_m.x(), p.position_m.y(), p.position_m.z(), q.x(), q.y(), q.z(), q.w());
      if (format != TrajectoryFormat::kGeneric) {
        std::snprintf(buf + n, sizeof(buf) - static_cast<std::size_t>(n),
                      "0.000000,0.000000,0.000000,0.000000,0.000000,0.000000,");
      }
      std::strcat(buf, "\n");
    }
    out += buf;
  }
  return out;
}

double HeadingRad(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

std::vector<PoseSample> ApplyAntennaOffset(const std::vector<PoseSample>& poses, const Eigen::Vector3d& offset_m) {
  std::vector<PoseSample> out = poses;
  if (poses.empty()) return out;
  const double heading0 = poses.front().orientation ? HeadingRad(*poses.front().orientation) : 0.0;
  for (PoseSample& p : out) {
    if (p.orientation) {
      const double dpsi = HeadingRad(*p.orientation) - heading0;
      p.position_m += Eigen::AngleAxisd(dpsi, Eigen::Vector3d::UnitZ()) * offset_m;
    } else {
      p.position_m += offset_m;
    }
  }
  return out;
}

MotionSegment DetectMotionSegment(const std::vector<PoseSample>& poses, double threshold_m) {
  MotionSegment seg;
  const std::size_t n = poses.size();
  if (n == 0) return seg;
  const Eigen::Vector3d first = poses.front().position_m;
  const Eigen::Vector3d last = poses.back().position_m;
  std::size_t begin = n, end = 0;
  for (int a = 0; a < 3; ++a) {
    std::size_t b = n, e = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::abs(poses[i].position_m[a] - first[a]) > threshold_m) {
        b = i;
        break;
      }
    }
    for (std::size_t i = n; i-- > 0;) {
      if (std::abs(poses[i].position_m[a] - last[a]) > threshold_m) {
        e = i;
        break;
      }
    }
    begin = std::min(begin, b);
    end = std::max(end, e);
  }
  seg.begin = begin;
  seg.end = end;
  return seg;
}

std::optional<Eigen::Vector3d> InterpolatePosition(const std::vector<PoseSample>& poses, double t_s,
                                                   std::size_t* hint) {
  if (poses.empty() || t_s < poses.front().t_s || t_s > poses.back().t_s) return std::nullopt;
  std::size_t i = hint ? std::min(*hint, poses.size() - 1) : 0;
  if (poses[i].t_s > t_s) i = 0;
  while (i + 1 < poses.size() && poses[i + 1].t_s < t_s) ++i;
  if (hint) *hint = i;
  if (i + 1 >= poses.size()) return poses.back().position_m;
  const PoseSample& a = poses[i];
  const PoseSample& b = poses[i + 1];
  const double dt = b.t_s - a.t_s;
  if (dt <= 0.0) return a.position_m;
  const double w = (t_s - a.t_s) / dt;
  return a.position_m + w * (b.position_m - a.position_m);
}

}  // namespace wsr::trajectory
