#include "estimator/common/pose_table.hpp"

#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "estimator/common/lie.hpp"

namespace emvlio::common {
namespace {

Eigen::Isometry3d pose_at(double s) {
  Vector6d xi;
  xi << 1.5 * s, 0.3 * s, -0.2 * s, 0.2 * s, -0.1 * s, 2.0 * s;
  return make_isometry(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5, -1.0, 0.0)) * se3_exp(xi);
}

// Between two entries the table is common::interpolate of them, at every fraction; outside
// its span it holds the end poses.
TEST(PoseTable, InterpolatesBetweenNeighboursAndHoldsOutside) {
  PoseTable table;
  for (int k = 0; k <= 20; ++k) table.add(k * 5'000'000, pose_at(k * 0.005));
  ASSERT_EQ(table.size(), 21u);
  std::mt19937 rng(3);
  std::uniform_int_distribution<Timestamp> t_of(0, 100'000'000);
  for (int i = 0; i < 200; ++i) {
    const Timestamp t = t_of(rng);
    const Timestamp lo = t / 5'000'000 * 5'000'000;
    const Timestamp hi = std::min<Timestamp>(lo + 5'000'000, 100'000'000);
    const double s = hi == lo ? 0.0 : double(t - lo) / double(hi - lo);
    const Eigen::Isometry3d expected = interpolate(pose_at(lo * 1e-9), pose_at(hi * 1e-9), s);
    ASSERT_LT((table.at(t).matrix() - expected.matrix()).norm(), 1e-12) << "t " << t;
  }
  EXPECT_LT((table.at(-5).matrix() - pose_at(0).matrix()).norm(), 1e-12);
  EXPECT_LT((table.at(200'000'000).matrix() - pose_at(0.1).matrix()).norm(), 1e-12);
  EXPECT_TRUE(table.covers(0, 100'000'000));
  EXPECT_FALSE(table.covers(0, 100'000'001));
  EXPECT_FALSE(table.covers(-1, 10));
}

TEST(PoseTable, SameStampReplacesEarlierStampThrows) {
  PoseTable table;
  table.add(0, pose_at(0.0));
  table.add(100, pose_at(0.1));
  table.add(100, pose_at(0.2));  // a zero-length IMU interval: the newest pose wins
  EXPECT_EQ(table.size(), 2u);
  EXPECT_LT((table.at(100).matrix() - pose_at(0.2).matrix()).norm(), 1e-12);
  EXPECT_THROW(table.add(50, pose_at(0.0)), std::invalid_argument);
  EXPECT_EQ(table.size(), 2u);  // nothing was added
  EXPECT_THROW(PoseTable().at(0), std::logic_error);
  const auto f = table.as_function();
  EXPECT_LT((f(50).matrix() - table.at(50).matrix()).norm(), 0.0 + 1e-15);
}

}  // namespace
}  // namespace emvlio::common
