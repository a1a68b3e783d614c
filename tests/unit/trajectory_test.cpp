// Trajectory parsing, antenna offset, motion segment and interpolation.
#include <catch2/catch.hpp>

#include <cmath>

#include "test_data.hpp"
#include "wsr/core/angles.hpp"
#include "wsr/core/error.hpp"
#include "wsr/trajectory/trajectory.hpp"

using wsr::trajectory::TrajectoryFormat;

TEST_CASE("The dataset's three CSV layouts parse, trailing commas included") {
  const auto mocap = wsr::trajectory::ParseTrajectoryCsv(
      "1624839912.660650,0.000000,0.044950,-0.479776,0.197820,\n"
      "1624839912.665066,0.000000,0.044944,-0.479783,0.197828,\n",
      TrajectoryFormat::kMocap, "m.csv");
  REQUIRE(mocap.size() == 2);
  CHECK(mocap[0].t_s == Approx(1624839912.660650).epsilon(1e-15));
  CHECK(mocap[1].position_m.z() == Approx(0.197828));
  CHECK_FALSE(mocap[0].orientation.has_value());
  const auto t265 = wsr::trajectory::ParseTrajectoryCsv(
      "1624839923.000000,403224945.000000,0.000253,-0.000034,0.000268,-0.001950,0.028855,-0.000180,0.999582,"
      "0.002219,-0.000297,0.007829,-0.001493,0.004880,0.005087,\n",
      TrajectoryFormat::kT265, "t.csv");
  REQUIRE(t265.size() == 1);
  CHECK(t265[0].t_s == Approx(1624839923.403224945).epsilon(1e-15));
  REQUIRE(t265[0].orientation.has_value());
  CHECK(t265[0].orientation->w() == Approx(0.999582).epsilon(1e-3));
  const auto generic = wsr::trajectory::ParseTrajectoryCsv("10,500000000,1,2,3,0,0,0.7071068,0.7071068\n",
                                                           TrajectoryFormat::kGeneric, "g.csv");
  CHECK(generic[0].t_s == Approx(10.5));
  CHECK(wsr::trajectory::HeadingRad(*generic[0].orientation) == Approx(wsr::kPi / 2).margin(1e-6));
}

TEST_CASE("Malformed rows, NaN and zero quaternions are errors naming file, line and column") {
  CHECK_THROWS_WITH(wsr::trajectory::ParseTrajectoryCsv("1,0,1,2,3,\n2,0,1,x,3,\n", TrajectoryFormat::kMocap, "m.csv"),
                    Catch::Contains("m.csv:2: column 4"));
  CHECK_THROWS_WITH(wsr::trajectory::ParseTrajectoryCsv("1,0,1,2,nan,\n", TrajectoryFormat::kMocap, "m.csv"),
                    Catch::Contains("non-finite"));
  // Finite but beyond any arena (a 1e154 m pose once stalled the aoa-engine for 34 s).
  CHECK_THROWS_WITH(
      wsr::trajectory::ParseTrajectoryCsv("1,0,1,2,3,\n2,0,1e154,2,3,\n", TrajectoryFormat::kMocap, "m.csv"),
      Catch::Contains("m.csv:2: position (columns 3-5) outside ±10000 m"));
  CHECK_THROWS_WITH(wsr::trajectory::ParseTrajectoryCsv("1,0,1,2,\n", TrajectoryFormat::kMocap, "m.csv"),
                    Catch::Contains("4 values, the mocap layout has 5"));
  CHECK_THROWS_WITH(wsr::trajectory::ParseTrajectoryCsv("1,0,1,2,3,0,0,0,0\n", TrajectoryFormat::kGeneric, "g.csv"),
                    Catch::Contains("zero norm"));
  // Finite components whose norm overflows (a fuzz_trajectory_csv find): once the zero quaternion.
  CHECK_THROWS_WITH(wsr::trajectory::ParseTrajectoryCsv("1,0,1,2,3,0,0,1e160,1\n", TrajectoryFormat::kGeneric, "g.csv"),
                    Catch::Contains("g.csv:1: quaternion (columns 6-9) has a norm beyond the double range"));
  CHECK_THROWS_WITH(wsr::trajectory::ParseTrajectoryCsv("\n\n", TrajectoryFormat::kMocap, "e.csv"),
                    Catch::Contains("no trajectory rows"));
  CHECK_THROWS_AS(wsr::trajectory::ReadTrajectoryFile("/nonexistent/t.csv", TrajectoryFormat::kMocap), wsr::InputError);
}

TEST_CASE("Rows out of time order are counted and sorted, as real mocap logs need") {
  wsr::trajectory::TrajectoryReport report;
  const auto poses = wsr::trajectory::ParseTrajectoryCsv("1,0,0,0,0,\n3,0,3,0,0,\n2,0,2,0,0,\n4,0,4,0,0,\n",
                                                         TrajectoryFormat::kMocap, "m.csv", &report);
  CHECK(report.rows_out_of_order == 1);
  CHECK(report.first_out_of_order_line == 3);
  REQUIRE(poses.size() == 4);
  const double expected_x[] = {0, 2, 3, 4};  // stable sort by time: t = 1, 2, 3, 4
  for (std::size_t i = 0; i < 4; ++i) CHECK(poses[i].position_m.x() == Approx(expected_x[i]));
}

TEST_CASE("Format and parse round trip for every layout") {
  std::vector<wsr::trajectory::PoseSample> poses(3);
  for (int i = 0; i < 3; ++i) {
    poses[i].t_s = 1624839912.25 + i * 0.01;
    poses[i].position_m = Eigen::Vector3d(0.1 * i, -0.2 * i, 0.05);
    poses[i].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()));
  }
  for (auto f :
       {TrajectoryFormat::kMocap, TrajectoryFormat::kT265, TrajectoryFormat::kOdom, TrajectoryFormat::kGeneric}) {
    const auto back = wsr::trajectory::ParseTrajectoryCsv(wsr::trajectory::FormatTrajectoryCsv(poses, f), f, "rt");
    REQUIRE(back.size() == 3);
    for (int i = 0; i < 3; ++i) {
      CHECK(back[i].t_s == Approx(poses[i].t_s).margin(2e-6));
      CHECK((back[i].position_m - poses[i].position_m).norm() < 2e-6);
    }
  }
}

TEST_CASE("The antenna offset turns with the robot's heading change since the start") {
  // A robot turning 90° in place: an antenna 0.1 m ahead (+x at the start) ends 0.1 m to +y.
  std::vector<wsr::trajectory::PoseSample> poses(2);
  poses[0].orientation = Eigen::Quaterniond::Identity();
  poses[1].t_s = 1;
  poses[1].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(wsr::kPi / 2, Eigen::Vector3d::UnitZ()));
  const auto out = wsr::trajectory::ApplyAntennaOffset(poses, Eigen::Vector3d(0.1, 0, 0.06));
  CHECK((out[0].position_m - Eigen::Vector3d(0.1, 0, 0.06)).norm() < 1e-12);
  CHECK((out[1].position_m - Eigen::Vector3d(0, 0.1, 0.06)).norm() < 1e-12);
  // Without orientation the offset is added as is.
  std::vector<wsr::trajectory::PoseSample> bare(1);
  CHECK((wsr::trajectory::ApplyAntennaOffset(bare, Eigen::Vector3d(1, 2, 3))[0].position_m - Eigen::Vector3d(1, 2, 3))
            .norm() == 0);
}

TEST_CASE("Motion segment follows the reference's per-axis 6 mm rule") {
  std::vector<wsr::trajectory::PoseSample> poses;
  // 10 still rows, 20 moving rows (1 cm each along x), 10 still rows.
  for (int i = 0; i < 40; ++i) {
    wsr::trajectory::PoseSample p;
    p.t_s = i;
    p.position_m.x() = 0.01 * std::clamp(i - 9, 0, 20);
    poses.push_back(p);
  }
  const auto seg = wsr::trajectory::DetectMotionSegment(poses);
  // First row > 6 mm from the start: x = 0.01·(i − 9) > 0.006 → i = 10; last row > 6 mm from the
  // end (x_end = 0.2): 0.2 − 0.01·(i − 9) > 0.006 → i ≤ 28; end is that index (exclusive bound).
  CHECK(seg.begin == 10);
  CHECK(seg.end == 28);
  std::vector<wsr::trajectory::PoseSample> still(5);
  CHECK(wsr::trajectory::DetectMotionSegment(still).empty());
}

TEST_CASE("The reference's motion segment of the LOS sample is rows 61 to 790") {
  const std::string root = wsr::test::RealRunsDir();
  const auto poses = wsr::trajectory::ReadTrajectoryFile(
      root + "/Dataset/2D-Displacement_raw_data/LOS_Set_A/0627_2D-multi-link_A_L1/rx_trajectory_2021-06-27_202550_.csv",
      TrajectoryFormat::kMocap);
  CHECK(poses.size() == 801);
  const auto seg = wsr::trajectory::DetectMotionSegment(poses);
  CHECK(seg.begin == 61);
  CHECK(seg.end == 790);
}

TEST_CASE("Interpolation is linear and refuses times outside the trajectory") {
  std::vector<wsr::trajectory::PoseSample> poses(3);
  for (int i = 0; i < 3; ++i) {
    poses[i].t_s = i;
    poses[i].position_m = Eigen::Vector3d(i * i, 0, 0);
  }
  std::size_t hint = 0;
  CHECK(wsr::trajectory::InterpolatePosition(poses, 0.5, &hint)->x() == Approx(0.5));
  CHECK(wsr::trajectory::InterpolatePosition(poses, 1.5, &hint)->x() == Approx(2.5));
  CHECK(wsr::trajectory::InterpolatePosition(poses, 0.25, &hint)->x() == Approx(0.25));  // hint past the query
  CHECK(wsr::trajectory::InterpolatePosition(poses, 2.0)->x() == Approx(4.0));
  CHECK_FALSE(wsr::trajectory::InterpolatePosition(poses, -0.1).has_value());
  CHECK_FALSE(wsr::trajectory::InterpolatePosition(poses, 2.1).has_value());
}
