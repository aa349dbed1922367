// The bounded memory of a run: the decimated trajectory and the map sample stay within their
// caps however long the run, and keep their promises (even spacing, newest pose, one point per
// voxel); the streaming quantiles agree with the exact nearest-rank definition.
#include "estimator/odometry/run_record.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <tuple>

namespace emvlio::odometry {
namespace {

common::StampedPose pose_number(std::int64_t i) {
  common::StampedPose p;
  p.stamp = i;
  p.T_world_imu.translation().x() = static_cast<double>(i);
  return p;
}

TEST(TrajectorySample, BoundedEvenlySpacedEndingWithTheNewest) {
  for (std::size_t capacity : {2u, 7u, 64u}) {
    TrajectorySample t(capacity);
    for (std::int64_t n = 1; n <= 5000; ++n) {
      t.add(pose_number(n - 1));
      const auto poses = t.poses().to_vector();
      ASSERT_LE(poses.size(), capacity + 1) << n;
      ASSERT_EQ(poses.front().stamp, 0);
      ASSERT_EQ(poses.back().stamp, n - 1);  // the newest is always there
      // Every kept pose but the newest is a multiple of the stride, consecutive multiples.
      for (std::size_t i = 0; i + 1 < poses.size(); ++i)
        ASSERT_EQ(poses[i].stamp, static_cast<std::int64_t>(i * t.stride())) << n;
    }
    EXPECT_GE(t.poses().size(), capacity / 2);  // thinning keeps half, not a handful
  }
}

TEST(MapSample, OnePointPerVoxelAndCappedByCoarsening) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-20.f, 20.f);
  MapSample sample(0.1, 1000);
  common::PointVector all;
  for (int batch = 0; batch < 50; ++batch) {
    common::PointVector pts;
    for (int i = 0; i < 500; ++i) pts.emplace_back(u(rng), u(rng), 0.1f * u(rng));
    all.insert(all.end(), pts.begin(), pts.end());
    sample.add(pts);
    ASSERT_LE(sample.points().size(), 1000u);
  }
  EXPECT_GT(sample.voxel_m(), 0.1);
  // No two kept points share a voxel of the final size, and each came from the input.
  std::set<std::tuple<long, long, long>> voxels;
  const double v = sample.voxel_m();
  for (const auto& p : sample.points().to_vector()) {
    const auto key = std::make_tuple(std::lround(std::floor(p.x() / v)), std::lround(std::floor(p.y() / v)),
                                     std::lround(std::floor(p.z() / v)));
    EXPECT_TRUE(voxels.insert(key).second);
    EXPECT_NE(std::find(all.begin(), all.end(), p), all.end());
  }
  // Every input point's voxel is represented (a sample of everything mapped, not a prefix).
  for (const auto& p : all) {
    const auto key = std::make_tuple(std::lround(std::floor(p.x() / v)), std::lround(std::floor(p.y() / v)),
                                     std::lround(std::floor(p.z() / v)));
    ASSERT_TRUE(voxels.count(key)) << p.transpose();
  }
}

// The snapshot's keyframes come from the record: only keyframe scans, decimated to the cap.
TEST(RunRecord, KeyframePosesAreTheKeyframeScansWithinTheCap) {
  RunRecordParams params;
  params.max_trajectory_poses = 16;
  RunRecord record(params);
  for (std::int64_t i = 0; i < 1000; ++i) {
    ScanReport r;
    r.stamp = i;
    r.keyframe = i % 3 == 0;
    record.add(r);
  }
  const auto keyframes = record.keyframes().poses().to_vector();
  ASSERT_LE(keyframes.size(), 17u);
  ASSERT_GE(keyframes.size(), 8u);
  for (const auto& k : keyframes) EXPECT_EQ(k.stamp % 3, 0) << k.stamp;
  EXPECT_EQ(keyframes.back().stamp, 999);
}

TEST(MapSample, SamePointsTwiceAddNothing) {
  MapSample sample(0.5, 100);
  const common::PointVector pts = {common::Point(0.1f, 0.1f, 0.1f), common::Point(3.f, 0.f, 0.f)};
  sample.add(pts);
  sample.add(pts);
  EXPECT_EQ(sample.points().size(), 2u);
  sample.add({common::Point(std::nanf(""), 0.f, 0.f)});
  EXPECT_EQ(sample.points().size(), 2u);
}

// Oracle: the exact summary of the same samples.
TEST(StreamingQuantiles, WithinHalfAPercentOfTheExactNearestRank) {
  std::mt19937 rng(11);
  std::lognormal_distribution<double> timing(1.0, 1.2);  // ms, skewed like stage times
  for (int n : {1, 2, 3, 10, 101, 5000}) {
    StreamingQuantiles q;
    std::vector<double> v;
    for (int i = 0; i < n; ++i) {
      const double x = i % 17 == 0 ? 0.0 : timing(rng);  // some stages report zeros
      v.push_back(x);
      q.add(x);
    }
    const StageTiming exact = summarize(v);
    const StageTiming s = q.summary();
    EXPECT_EQ(s.count, exact.count);
    EXPECT_NEAR(s.mean_ms, exact.mean_ms, 1e-9 * std::max(1.0, exact.mean_ms));
    EXPECT_NEAR(s.median_ms, exact.median_ms, 0.005 * exact.median_ms + 1e-12) << n;
    EXPECT_NEAR(s.p95_ms, exact.p95_ms, 0.005 * exact.p95_ms + 1e-12) << n;
  }
  EXPECT_EQ(StreamingQuantiles().summary().count, 0);
}

TEST(StreamingQuantiles, AMillionSamplesStayAccurate) {
  StageStats s;
  for (int i = 0; i < 1'000'000; ++i) s.add("total", 5.0 + (i % 1000) * 0.01);
  const StageTiming t = s.summary("total");
  EXPECT_EQ(t.count, 1'000'000);
  EXPECT_NEAR(t.median_ms, 10.0, 0.06);
  EXPECT_NEAR(t.p95_ms, 14.5, 0.08);
}

}  // namespace
}  // namespace emvlio::odometry
