#include "wsr/dds/markers.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "wsr/dds/conversions.hpp"

namespace wsr::dds {

namespace {

using visualization_msgs::msg::Marker;
namespace kind = visualization_msgs::msg::Marker_Constants;

std_msgs::msg::ColorRGBA Rgba(float r, float g, float b, float a) {
  std_msgs::msg::ColorRGBA c;
  c.r(r);
  c.g(g);
  c.b(b);
  c.a(a);
  return c;
}

Marker Base(const std::string& ns, int32_t id, int32_t type, const std::string& frame_id, double stamp_s) {
  Marker m;
  m.header().frame_id(frame_id);
  m.header().stamp(ToTimeMsg(stamp_s));
  m.ns(ns);
  m.id(id);
  m.type(type);
  m.action(kind::ADD);
  m.pose().orientation().w(1.0);
  return m;
}

Marker ClearNamespace(const std::string& ns) {
  Marker m;
  m.ns(ns);
  m.action(kind::DELETEALL);
  m.pose().orientation().w(1.0);
  return m;
}

geometry_msgs::msg::Point ToPoint(const Eigen::Vector3d& p) {
  geometry_msgs::msg::Point q;
  q.x(p.x());
  q.y(p.y());
  q.z(p.z());
  return q;
}

Eigen::Vector3d Direction(double azimuth_rad, double elevation_rad) {
  return {std::cos(elevation_rad) * std::cos(azimuth_rad), std::cos(elevation_rad) * std::sin(azimuth_rad),
          std::sin(elevation_rad)};
}

}  // namespace

double ArrowLengthM(double profile_variance) {
  const double confidence = std::clamp(1.0 - profile_variance, 0.0, 1.0);
  return kMinArrowM + (kMaxArrowM - kMinArrowM) * confidence;
}

visualization_msgs::msg::MarkerArray ToMarkerArrayMsg(const MarkerScene& s) {
  const std::string prefix = "wsr/" + s.robot + "/";
  visualization_msgs::msg::MarkerArray out;
  auto& markers = out.markers();
  for (const char* ns : {"bearings", "peaks", "position", "covariance"}) markers.push_back(ClearNamespace(prefix + ns));

  int32_t id = 0;
  for (const MarkerBearing& b : s.bearings) {
    // ARROW with two points: shaft diameter, head diameter, head length in scale x, y, z.
    Marker arrow = Base(prefix + "bearings", id, kind::ARROW, b.frame_id, s.stamp_s);
    arrow.points().push_back(ToPoint(b.origin_m));
    arrow.points().push_back(
        ToPoint(b.origin_m + ArrowLengthM(b.profile_variance) * Direction(b.azimuth_rad, b.elevation_rad)));
    arrow.scale().x(0.04);
    arrow.scale().y(0.09);
    arrow.scale().z(0.12);
    arrow.color(b.accepted ? Rgba(0.1f, 0.8f, 0.2f, 1.0f) : Rgba(0.9f, 0.15f, 0.1f, 0.8f));
    arrow.text(b.neighbour);
    markers.push_back(arrow);

    // The other multipaths: thin rays, as long as their share of the maximum.
    Marker peaks = Base(prefix + "peaks", id, kind::LINE_LIST, b.frame_id, s.stamp_s);
    peaks.scale().x(0.015);
    peaks.color(Rgba(1.0f, 0.65f, 0.0f, 0.9f));
    for (std::size_t k = 0; k < b.peak_azimuth_rad.size() && k < b.peak_magnitude.size(); ++k) {
      peaks.points().push_back(ToPoint(b.origin_m));
      peaks.points().push_back(ToPoint(b.origin_m + kMaxArrowM * std::clamp(b.peak_magnitude[k], 0.0, 1.0) *
                                                        Direction(b.peak_azimuth_rad[k], 0.0)));
    }
    if (!peaks.points().empty()) markers.push_back(peaks);
    ++id;
  }

  if (s.localized) {
    Marker dot = Base(prefix + "position", 0, kind::SPHERE, s.map_frame_id, s.stamp_s);
    dot.pose().position().x(s.position_m.x());
    dot.pose().position().y(s.position_m.y());
    dot.scale().x(0.15);
    dot.scale().y(0.15);
    dot.scale().z(0.15);
    dot.color(Rgba(0.2f, 0.4f, 1.0f, 1.0f));
    dot.text(s.robot);
    markers.push_back(dot);

    // A flat cylinder whose axes are the 2-sigma semi-axes (diameters 4 sigma), rotated to the
    // covariance's eigenvectors.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (s.covariance_m2 + s.covariance_m2.transpose()));
    const Eigen::Vector2d sigma_m = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    const Eigen::Vector2d major = eig.eigenvectors().col(1);
    const double yaw_rad = std::atan2(major.y(), major.x());
    Marker ellipse = Base(prefix + "covariance", 0, kind::CYLINDER, s.map_frame_id, s.stamp_s);
    ellipse.pose().position().x(s.position_m.x());
    ellipse.pose().position().y(s.position_m.y());
    ellipse.pose().orientation().z(std::sin(0.5 * yaw_rad));
    ellipse.pose().orientation().w(std::cos(0.5 * yaw_rad));
    ellipse.scale().x(std::max(4.0 * sigma_m(1), 0.01));
    ellipse.scale().y(std::max(4.0 * sigma_m(0), 0.01));
    ellipse.scale().z(0.01);
    ellipse.color(Rgba(0.2f, 0.4f, 1.0f, 0.3f));
    markers.push_back(ellipse);
  }
  return out;
}

}  // namespace wsr::dds
