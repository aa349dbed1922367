#include "estimator/io/trajectory_io.hpp"

#include <filesystem>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "estimator/common/lie.hpp"

namespace emvlio::io {
namespace {

using common::StampedPose;

Trajectory random_trajectory(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  Trajectory t;
  common::Timestamp stamp = 1'626'000'000'123'456'789;
  for (int i = 0; i < n; ++i) {
    StampedPose p;
    stamp += 100'000'000 + static_cast<common::Timestamp>(i) * 7;
    p.stamp = stamp;
    p.T_world_imu = common::se3_exp(
        (common::Vector6d() << u(rng), u(rng), u(rng), u(rng) / 3, u(rng) / 3, u(rng) / 3)
            .finished());
    t.push_back(p);
  }
  return t;
}

void expect_same(const Trajectory& a, const Trajectory& b, double tol, bool stamps = true) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (stamps) {
      EXPECT_EQ(a[i].stamp, b[i].stamp) << i;
    }
    EXPECT_LT((a[i].T_world_imu.matrix() - b[i].T_world_imu.matrix()).cwiseAbs().maxCoeff(), tol)
        << i;
  }
}

template <class F>
TrajectoryFormatError expect_format_error(F f) {
  try {
    f();
  } catch (const TrajectoryFormatError& e) {
    return e;
  }
  ADD_FAILURE() << "no TrajectoryFormatError";
  return TrajectoryFormatError("", -1, "");
}

std::string scratch(const std::string& name) {
  const std::string dir = std::string(EMVLIO_TEST_OUTPUT_DIR) + "/trajectory_io";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

TEST(TrajectoryIo, SecondsParseExactlyAndFormatBack) {
  common::Timestamp s = 0;
  ASSERT_TRUE(parse_seconds("1626000000.123456789", s));
  EXPECT_EQ(s, 1'626'000'000'123'456'789);
  ASSERT_TRUE(parse_seconds("-0.25", s));
  EXPECT_EQ(s, -250'000'000);
  ASSERT_TRUE(parse_seconds("1.036e-01", s));
  EXPECT_EQ(s, 103'600'000);
  ASSERT_TRUE(parse_seconds("2.5E3", s));
  EXPECT_EQ(s, 2'500'000'000'000);
  ASSERT_TRUE(parse_seconds("0.0000000015", s));  // half a ns rounds away from zero
  EXPECT_EQ(s, 2);
  ASSERT_TRUE(parse_seconds("7", s));
  EXPECT_EQ(s, 7'000'000'000);
  for (const char* bad : {"", "-", "abc", "1.2.3", "1e", "1x", "nan", "1e40"})
    EXPECT_FALSE(parse_seconds(bad, s)) << bad;
  EXPECT_EQ(format_seconds(-12'000'000'500), "-12.000000500");
  EXPECT_EQ(format_seconds(-500), "-0.000000500");
  EXPECT_EQ(format_seconds(1'626'000'000'123'456'789), "1626000000.123456789");
  for (common::Timestamp t : {0LL, 1LL, -1LL, 999'999'999LL, 1'626'000'000'123'456'789LL}) {
    ASSERT_TRUE(parse_seconds(format_seconds(t), s));
    EXPECT_EQ(s, t);
  }
}

TEST(TrajectoryIo, TumRoundTripIsLossless) {
  const Trajectory t = random_trajectory(50, 1);
  const std::string path = scratch("rt.tum");
  write_tum(path, t);
  expect_same(t, read_tum(path), 1e-15);
}

TEST(TrajectoryIo, TumParsesCommentsTabsAndNormalizesQuaternions) {
  std::istringstream in(
      "# timestamp tx ty tz qx qy qz qw\n\n"
      "1.5 1 2 3 0 0 0 2\n"
      "  # indented comment\n"
      "2.0\t4\t5\t6\t0\t0\t1\t1\r\n");
  const Trajectory t = parse_tum(in, "mem");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].stamp, 1'500'000'000);
  EXPECT_TRUE(t[0].T_world_imu.linear().isIdentity(1e-15));
  EXPECT_EQ(t[0].T_world_imu.translation(), Eigen::Vector3d(1, 2, 3));
  // (0, 0, 1, 1)/sqrt(2): 90 degrees about z
  EXPECT_NEAR(common::rotation_angle(t[1].T_world_imu.linear()), M_PI / 2, 1e-15);
  EXPECT_NEAR(t[1].T_world_imu.linear()(1, 0), 1.0, 1e-15);
}

TEST(TrajectoryIo, TumErrorsNameTheLine) {
  auto parse = [](const std::string& text) {
    std::istringstream in(text);
    return parse_tum(in, "est.tum");
  };
  auto e = expect_format_error([&] { parse("# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n"); });
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.file(), "est.tum");
  EXPECT_NE(std::string(e.what()).find("est.tum:3: expected 8 fields"), std::string::npos)
      << e.what();
  e = expect_format_error([&] { parse("1 0 0 0 0 0 0 1\n2 0 x 0 0 0 0 1\n"); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos);
  e = expect_format_error([&] { parse("1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n"); });
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(std::string(e.what()).find("line 1"), std::string::npos) << e.what();
  e = expect_format_error([&] { parse("2 0 0 0 0 0 0 1\n\n1 0 0 0 0 0 0 1\n"); });
  EXPECT_EQ(e.line(), 3);
  e = expect_format_error([&] { parse("1 0 0 0 0 0 0 0\n"); });
  EXPECT_NE(std::string(e.what()).find("zero norm"), std::string::npos);
  e = expect_format_error([&] { parse("1 0 0 inf 0 0 0 1\n"); });
  EXPECT_EQ(e.line(), 1);
  e = expect_format_error([] { read_tum("/nonexistent/x.tum"); });
  EXPECT_NE(std::string(e.what()).find("/nonexistent/x.tum"), std::string::npos);
}

TEST(TrajectoryIo, KittiRoundTripWithAndWithoutTimes) {
  const Trajectory t = random_trajectory(20, 2);
  const std::string path = scratch("rt.kitti");
  const std::string times = scratch("rt.times");
  write_kitti(path, t);
  write_kitti_times(times, t);
  expect_same(t, read_kitti(path, times), 1e-15);
  const Trajectory indexed = read_kitti(path);
  expect_same(t, indexed, 1e-15, false);
  for (std::size_t i = 0; i < indexed.size(); ++i)
    EXPECT_EQ(indexed[i].stamp, static_cast<common::Timestamp>(i) * common::kNanosPerSecond);
}

TEST(TrajectoryIo, KittiReadsSevenDigitRotations) {
  // A line as KITTI's poses files print them ("%e": 7 significant digits), about 10 deg yaw.
  std::istringstream in(
      "9.848078e-01 -1.736482e-01 0.000000e+00 1.234568e+01 "
      "1.736482e-01 9.848078e-01 0.000000e+00 -3.000000e-01 "
      "0.000000e+00 0.000000e+00 1.000000e+00 5.000000e-02\n");
  const Trajectory t = parse_kitti(in, "00.txt");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(common::rotation_angle(t[0].T_world_imu.linear()), 10.0 * M_PI / 180.0, 1e-6);
  EXPECT_EQ(t[0].T_world_imu.translation(), Eigen::Vector3d(12.34568, -0.3, 0.05));
}

TEST(TrajectoryIo, KittiErrors) {
  std::istringstream bad_count("1 0 0 0 0 1 0 0 0 0 1\n");
  auto e = expect_format_error([&] { parse_kitti(bad_count, "k.txt"); });
  EXPECT_EQ(e.line(), 1);
  std::istringstream not_rotation("1 0 0 0 0 1 0 0 0 0 2 0\n");
  e = expect_format_error([&] { parse_kitti(not_rotation, "k.txt"); });
  EXPECT_NE(std::string(e.what()).find("rotation"), std::string::npos);
  std::istringstream times("0.0\n0.1\n0.1\n");
  e = expect_format_error([&] { parse_kitti_times(times, "times.txt"); });
  EXPECT_EQ(e.line(), 3);
  const std::string path = scratch("short.kitti");
  const std::string tpath = scratch("short.times");
  write_kitti(path, random_trajectory(3, 3));
  write_kitti_times(tpath, random_trajectory(4, 3));
  e = expect_format_error([&] { read_kitti(path, tpath); });
  EXPECT_NE(std::string(e.what()).find("4 times"), std::string::npos) << e.what();
}

TEST(TrajectoryIo, NewerCollegeCsv) {
  std::istringstream in(
      "# sec,nsec,x,y,z,qx,qy,qz,qw\n"
      "1625138320,12345678,1.5,-2.0,0.25,0,0,0,1\n"
      "1625138320, 112345678, 1.6, -2.0, 0.25, 0, 0, 0.7071067811865476, 0.7071067811865476\n");
  const Trajectory t = parse_newer_college_csv(in, "gt.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].stamp, 1'625'138'320'012'345'678);
  EXPECT_EQ(t[1].stamp, 1'625'138'320'112'345'678);
  EXPECT_EQ(t[0].T_world_imu.translation(), Eigen::Vector3d(1.5, -2.0, 0.25));
  EXPECT_NEAR(t[1].T_world_imu.linear()(1, 0), 1.0, 1e-15);

  std::istringstream bad_nsec("# h\n1,2000000000,0,0,0,0,0,0,1\n");
  auto e = expect_format_error([&] { parse_newer_college_csv(bad_nsec, "gt.csv"); });
  EXPECT_EQ(e.line(), 2);
  std::istringstream back("1,5,0,0,0,0,0,0,1\n1,4,0,0,0,0,0,0,1\n");
  e = expect_format_error([&] { parse_newer_college_csv(back, "gt.csv"); });
  EXPECT_EQ(e.line(), 2);
  std::istringstream short_line("1,5,0,0,0,0,0,1\n");
  e = expect_format_error([&] { parse_newer_college_csv(short_line, "gt.csv"); });
  EXPECT_NE(std::string(e.what()).find("gt.csv:1: expected 9 fields"), std::string::npos);
}

TEST(TrajectoryIo, FrameOffsetsComposeAsDocumented) {
  const Trajectory t = random_trajectory(10, 4);
  const Eigen::Isometry3d T_imu_gt = common::make_isometry(
      Eigen::Quaterniond(0.99998, 0.0032925, -0.004627, -0.0024302).normalized(),
      Eigen::Vector3d(0.013642, -0.011607, -0.10583));
  const Trajectory imu = groundtruth_to_imu(t, T_imu_gt);
  for (std::size_t i = 0; i < t.size(); ++i) {
    // A point p given in the IMU frame is T_imu_gt^-1 p in the gt frame: both routes agree.
    const Eigen::Vector3d p(0.3, -0.2, 1.0);
    const Eigen::Vector3d via_gt = t[i].T_world_imu * (T_imu_gt.inverse() * p);
    EXPECT_LT((imu[i].T_world_imu * p - via_gt).norm(), 1e-12);
    EXPECT_EQ(imu[i].stamp, t[i].stamp);
  }
  expect_same(change_body_frame(imu, T_imu_gt), t, 1e-12);
  const Eigen::Isometry3d W =
      common::make_isometry(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 3));
  const Trajectory moved = change_world_frame(W, t);
  EXPECT_LT((moved[3].T_world_imu.translation() - t[3].T_world_imu.translation() -
             Eigen::Vector3d(1, 2, 3))
                .norm(),
            1e-12);
}

}  // namespace
}  // namespace emvlio::io
