// RViz markers: the geometry each marker must have, derived by hand in the comments.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "wsr/core/constants.hpp"
#include "wsr/dds/markers.hpp"

namespace wd = wsr::dds;
namespace mk = visualization_msgs::msg::Marker_Constants;

namespace {

wd::MarkerScene Scene() {
  wd::MarkerScene s;
  s.robot = "rx";
  s.stamp_s = 1624839918.5;
  wd::MarkerBearing good;
  good.neighbour = "tx2";
  good.frame_id = "odom";
  good.origin_m = Eigen::Vector3d(1.0, 2.0, 0.5);
  good.azimuth_rad = wsr::kPi / 2;  // +y
  good.profile_variance = 0.25;
  good.accepted = true;
  good.peak_azimuth_rad = {0.0};
  good.peak_magnitude = {0.5};
  wd::MarkerBearing bad = good;
  bad.neighbour = "tx3";
  bad.azimuth_rad = wsr::kPi;  // -x
  bad.profile_variance = 0.95;
  bad.accepted = false;
  bad.peak_azimuth_rad.clear();
  bad.peak_magnitude.clear();
  s.bearings = {good, bad};
  return s;
}

}  // namespace

TEST_CASE("Markers: every namespace is cleared first, so an older window never stays on screen") {
  const auto a = wd::ToMarkerArrayMsg(Scene());
  REQUIRE(a.markers().size() >= 4);
  for (int i = 0; i < 4; ++i) CHECK(a.markers()[i].action() == mk::DELETEALL);
  CHECK(a.markers()[0].ns() == "wsr/rx/bearings");
  CHECK(a.markers()[3].ns() == "wsr/rx/covariance");
}

TEST_CASE("Markers: a bearing is an arrow from its origin, in its frame, longer the lower its variance") {
  const auto a = wd::ToMarkerArrayMsg(Scene());
  // 4 clears, arrow tx2, peaks tx2, arrow tx3 (no peaks), no position (not localized).
  REQUIRE(a.markers().size() == 7);
  const auto& arrow = a.markers()[4];
  CHECK(arrow.type() == mk::ARROW);
  CHECK(arrow.header().frame_id() == "odom");
  REQUIRE(arrow.points().size() == 2);
  CHECK(arrow.points()[0].x() == 1.0);
  CHECK(arrow.points()[0].y() == 2.0);
  // Length 0.3 + 1.7 * (1 - 0.25) = 1.575 m along +y.
  CHECK(arrow.points()[1].x() == Approx(1.0).margin(1e-12));
  CHECK(arrow.points()[1].y() == Approx(2.0 + 1.575));
  CHECK(arrow.color().g() > arrow.color().r());  // accepted: green
  const auto& peaks = a.markers()[5];
  CHECK(peaks.type() == mk::LINE_LIST);
  REQUIRE(peaks.points().size() == 2);
  CHECK(peaks.points()[1].x() == Approx(1.0 + 0.5 * wd::kMaxArrowM));  // 0 rad, half the maximum
  const auto& rejected = a.markers()[6];
  CHECK(rejected.color().r() > rejected.color().g());  // rejected: red
  CHECK(rejected.points()[1].x() == Approx(1.0 - (0.3 + 1.7 * 0.05)));
  CHECK(wd::ArrowLengthM(1.5) == wd::kMinArrowM);  // variance above 1 is no confidence at all
}

TEST_CASE("Markers: the covariance ellipse has 2-sigma semi-axes along the covariance's eigenvectors") {
  wd::MarkerScene s = Scene();
  s.localized = true;
  s.position_m = Eigen::Vector2d(-0.84, -0.29);
  // Variances 0.09 and 0.01 m^2 along axes rotated by 30 degrees: C = R diag(0.09, 0.01) R^T.
  const double c = std::cos(wsr::kPi / 6), sn = std::sin(wsr::kPi / 6);
  Eigen::Matrix2d r;
  r << c, -sn, sn, c;
  s.covariance_m2 = r * Eigen::Vector2d(0.09, 0.01).asDiagonal() * r.transpose();
  const auto a = wd::ToMarkerArrayMsg(s);
  const auto& e = a.markers().back();
  CHECK(e.type() == mk::CYLINDER);
  CHECK(e.header().frame_id() == "map");
  // Diameters 4 sigma: 4 * 0.3 = 1.2 m along the major axis, 4 * 0.1 = 0.4 m across.
  CHECK(e.scale().x() == Approx(1.2));
  CHECK(e.scale().y() == Approx(0.4));
  // Yaw 30 degrees (or 30 - 180: the same ellipse): the quaternion's z/w ratio is tan(15 degrees).
  const double yaw = 2.0 * std::atan2(e.pose().orientation().z(), e.pose().orientation().w());
  CHECK(std::abs(std::remainder(yaw - wsr::kPi / 6, wsr::kPi)) < 1e-9);
  CHECK(e.pose().position().x() == -0.84);
}
