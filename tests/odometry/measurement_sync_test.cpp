// Scans wait for the IMU to cover their end, computed once from the points' offsets.
#include "estimator/odometry/measurement_sync.hpp"

#include <gtest/gtest.h>

namespace emvlio::odometry {
namespace {

common::LidarScan scan_at(common::Timestamp stamp, std::int32_t last_offset_ns) {
  common::LidarScan s;
  s.stamp = stamp;
  s.points.resize(3);
  s.points[1].time_offset_ns = last_offset_ns;  // not the last point: the end is the max
  return s;
}

common::ImuSample imu_at(common::Timestamp t) {
  common::ImuSample m;
  m.stamp = t;
  return m;
}

TEST(MeasurementSync, ReleasesAScanOnceTheImuReachesItsEnd) {
  MeasurementSync sync;
  sync.push(scan_at(1000, 500));
  EXPECT_FALSE(sync.pop_ready(false));  // no IMU yet
  EXPECT_TRUE(sync.push(imu_at(1400)));
  EXPECT_FALSE(sync.pop_ready(false));  // end 1500 not covered
  EXPECT_TRUE(sync.push(imu_at(1500)));
  const auto ready = sync.pop_ready(false);
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->end, 1500);
  EXPECT_EQ(ready->scan.stamp, 1000);
  EXPECT_EQ(sync.waiting(), 0u);
}

TEST(MeasurementSync, KeepsOrderAndForcesAtTheEnd) {
  MeasurementSync sync;
  sync.push(scan_at(1000, 100));
  sync.push(scan_at(2000, 100));
  sync.push(imu_at(1200));
  EXPECT_EQ(sync.pop_ready(false)->scan.stamp, 1000);
  EXPECT_FALSE(sync.pop_ready(false));
  EXPECT_EQ(sync.pop_ready(true)->scan.stamp, 2000);  // end of input
  EXPECT_FALSE(sync.pop_ready(true));
}

TEST(MeasurementSync, RejectsAnOlderImuSample) {
  MeasurementSync sync;
  EXPECT_TRUE(sync.push(imu_at(100)));
  EXPECT_FALSE(sync.push(imu_at(50)));
  EXPECT_EQ(sync.imu().newest(), 100);
}

}  // namespace
}  // namespace emvlio::odometry
