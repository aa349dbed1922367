#include "estimator/lidar/deskew.hpp"

#include <gtest/gtest.h>

#include "estimator/common/lie.hpp"
#include "tests/lidar/synthetic_scene.hpp"

namespace emvlio::lidar {
namespace {

// The IMU moves at constant body twist (1.5 m/s forward, 2 rad/s yaw, some roll) from pose T0.
Eigen::Isometry3d imu_pose(common::Timestamp t) {
  const double s = common::to_seconds(t);
  common::Vector6d xi;
  xi << 1.5 * s, 0.3 * s, 0.0, 0.2 * s, 0.0, 2.0 * s;
  return common::make_isometry(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5, -1.0, 0.0)) *
         common::se3_exp(xi);
}

TEST(Deskew, MovesEveryPointToTheScanEndFrame) {
  const auto rig = testing::small_rig();
  Eigen::Isometry3d T_imu_lidar = common::make_isometry(
      common::so3_exp(Eigen::Vector3d(0.01, -0.02, 0.5)), Eigen::Vector3d(0.1, 0.0, 0.2));
  const common::Timestamp stamp = 2'000'000'000;
  auto T_world_lidar = [&](std::int32_t offset) { return imu_pose(stamp + offset) * T_imu_lidar; };
  const auto s = testing::make_scan(rig, T_world_lidar);
  common::LidarScan scan = s.scan;
  scan.stamp = stamp;

  common::PoseTable table;  // 200 Hz IMU-rate poses, as the fusion side provides
  for (common::Timestamp t = stamp - 10'000'000; t <= stamp + 110'000'000; t += 5'000'000)
    table.add(t, imu_pose(t));

  Deskewer deskewer;
  common::LidarScan out;
  deskewer.apply(scan, table.as_function(), T_imu_lidar, out);
  ASSERT_EQ(out.points.size(), scan.points.size());
  const Eigen::Isometry3d T_end_world = T_world_lidar(scan.end_offset_ns()).inverse();
  double worst = 0.0, worst_raw = 0.0;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const auto& p = scan.points[i];
    const Eigen::Vector3d world = T_world_lidar(p.time_offset_ns) * Eigen::Vector3d(p.x, p.y, p.z);
    const Eigen::Vector3d expected = T_end_world * world;
    const auto& q = out.points[i];
    worst = std::max(worst, (Eigen::Vector3d(q.x, q.y, q.z) - expected).norm());
    worst_raw = std::max(worst_raw, (Eigen::Vector3d(p.x, p.y, p.z) - expected).norm());
    EXPECT_EQ(q.time_offset_ns, p.time_offset_ns);
    EXPECT_EQ(q.ring, p.ring);
  }
  // Interpolating 200 Hz poses of a curved motion, plus 10 us bins: millimetres; raw: metres.
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(worst_raw, 1.0);
}

TEST(Deskew, InPlaceAndDisabledAreConsistent) {
  const auto rig = testing::small_rig();
  auto s = testing::make_static_scan(rig);
  common::LidarScan copy = s.scan;
  DeskewParams off;
  off.enabled = false;
  Deskewer(off).apply(copy, imu_pose, Eigen::Isometry3d::Identity(), copy);
  for (std::size_t i = 0; i < copy.points.size(); ++i) ASSERT_EQ(copy.points[i].x, s.scan.points[i].x);
  common::LidarScan separate;
  Deskewer d;
  d.apply(s.scan, imu_pose, Eigen::Isometry3d::Identity(), separate);
  d.apply(copy, imu_pose, Eigen::Isometry3d::Identity(), copy);
  for (std::size_t i = 0; i < copy.points.size(); ++i) ASSERT_EQ(copy.points[i].x, separate.points[i].x);
}

}  // namespace
}  // namespace emvlio::lidar
