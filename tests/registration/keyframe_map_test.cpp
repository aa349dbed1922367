#include "estimator/registration/keyframe_map.hpp"

#include <random>

#include <gtest/gtest.h>

#include "estimator/common/lie.hpp"
#include "estimator/registration/scan_matcher.hpp"
#include "tests/registration/grid_map.hpp"

namespace emvlio::registration {
namespace {

Eigen::Isometry3d pose(double x, double yaw) {
  return common::make_isometry(common::so3_exp(Eigen::Vector3d(0, 0, yaw)), Eigen::Vector3d(x, 0, 0));
}

KeyframeMap::MapFactory grid_factory() {
  return [](double) { return std::make_unique<testing::GridMap>(1.0f); };
}

TEST(KeyframeSelector, DistanceAndAngleThresholds) {
  KeyframeSelector s;  // 1 m, 0.2 rad
  EXPECT_TRUE(s.is_keyframe(pose(0, 0)));
  s.accept(pose(0, 0));
  EXPECT_FALSE(s.is_keyframe(pose(0.9, 0.1)));
  EXPECT_TRUE(s.is_keyframe(pose(1.0, 0.0)));
  EXPECT_TRUE(s.is_keyframe(pose(0.0, 0.21)));
}

common::PointVector marker(float z) { return {common::Point(0, 0, z), common::Point(0.5f, 0, z)}; }

TEST(KeyframeMap, KdTreeRebuildsFromKeyframesWithinTheRadius) {
  KeyframeParams kp;
  kp.surrounding_radius_m = 5.0;
  kp.max_keyframes = 8;
  KeyframeMap km(map::MapStructure::kKdTree, map::MapParams{}, kp, grid_factory());
  for (int i = 0; i < 10; ++i)
    EXPECT_TRUE(km.add_if_keyframe(i, pose(2.0 * i, 0), marker(1.f), marker(2.f)));
  EXPECT_FALSE(km.add_if_keyframe(10, pose(18.5, 0), {}, {}));  // too close to the last
  EXPECT_EQ(km.keyframes().size(), 8u);  // bounded: keyframes 0 and 1 dropped
  km.prepare(pose(4.0, 0));  // keyframes at x = 4, 6, 8 (0 and 2 are gone)
  EXPECT_EQ(km.keyframes_in_local_map(), 3u);
  EXPECT_EQ(km.planar_map().size(), 6u);
  EXPECT_EQ(km.edge_map().size(), 6u);
  // Points went to the world frame with their keyframe's pose.
  std::vector<map::Neighbor> nn;
  km.planar_map().knn(common::Point(6.f, 0.f, 2.f), 1, 0.1f, nn);
  ASSERT_EQ(nn.size(), 1u);
  EXPECT_EQ(nn[0].squared_distance, 0.f);
  // map.pcd: every stored keyframe (2..9), one point per map voxel (the two marker points of
  // a keyframe are 0.5 m apart: one voxel of 0.4 m each).
  EXPECT_EQ(km.all_points().size(), 8u * 4u);
}

TEST(KeyframeMap, IkdTreeInsertsEachKeyframeOnce) {
  KeyframeMap km(map::MapStructure::kIkdTree, map::MapParams{}, KeyframeParams{}, grid_factory());
  km.add_if_keyframe(0, pose(0, 0), marker(1.f), marker(2.f));
  km.prepare(pose(0.5, 0));
  km.prepare(pose(0.6, 0));
  EXPECT_EQ(km.planar_map().size(), 2u);
  km.add_if_keyframe(1, pose(1.5, 0), marker(1.f), marker(2.f));
  EXPECT_EQ(km.planar_map().size(), 4u);
  km.prepare(pose(1.5, 0));
  EXPECT_EQ(km.planar_map().size(), 4u);
  // The points live in the map: keyframes keep their poses only (bounded memory for hours).
  ASSERT_EQ(km.keyframes().size(), 2u);
  EXPECT_TRUE(km.keyframes().back().planar.empty());
  EXPECT_TRUE(km.keyframes().back().edges.empty());
  EXPECT_EQ(km.all_points().size(), 8u);
}

// A room (floor, four walls, a pillar) sampled on surfaces; the "scan" is the room seen from
// the body pose, so matching against the keyframe map should track a drive through it.
common::PointVector room(float step) {
  common::PointVector pts;
  for (float a = -15; a <= 15; a += step)
    for (float b = -8; b <= 8; b += step) pts.emplace_back(a, b, 0.f);
  for (float a = -15; a <= 15; a += step)
    for (float z = 0; z <= 3; z += step) pts.emplace_back(a, -8.f, z), pts.emplace_back(a, 8.f, z);
  for (float b = -8; b <= 8; b += step)
    for (float z = 0; z <= 3; z += step) pts.emplace_back(-15.f, b, z), pts.emplace_back(15.f, b, z);
  for (float a = 2; a <= 3; a += step)
    for (float z = 0; z <= 3; z += step)
      pts.emplace_back(a, 1.f, z), pts.emplace_back(a, 2.f, z), pts.emplace_back(2.f, a - 1.f, z);
  for (float a = -6; a <= -2; a += step)
    for (float b = -6; b <= -3; b += step) pts.emplace_back(a, b, 0.3f * (a + 6.f));
  return pts;
}

double drive(map::MapStructure structure) {
  map::MapParams mp;
  mp.voxel_size_m = 0.2;  // finer than the 0.5 m surface sampling, so 5-NN planes exist
  KeyframeMap km(structure, mp, KeyframeParams{});
  ScanMatcher matcher;
  const common::PointVector world = room(0.5f);
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.f, 0.01f);
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();
  estimate.translation() = Eigen::Vector3d(-5, 0, 1);
  double worst = 0.0;
  for (int k = 0; k < 16; ++k) {
    // Truth: 0.25 m per scan along x with a slow yaw; the guess is the last estimate.
    const Eigen::Isometry3d truth = common::make_isometry(
        common::so3_exp(Eigen::Vector3d(0, 0, 0.01 * k)), Eigen::Vector3d(-5 + 0.25 * k, 0, 1));
    common::PointVector scan;
    const Eigen::Isometry3f inv = truth.inverse().cast<float>();
    for (const auto& p : world) scan.push_back(inv * (p + common::Point(noise(rng), noise(rng), noise(rng))));
    if (k == 0) {
      km.add_if_keyframe(k, truth, {}, scan);
      continue;
    }
    km.prepare(estimate);
    const auto r = matcher.match({}, scan, nullptr, &km.planar_map(), estimate);
    EXPECT_TRUE(r.ok);
    estimate = r.T_world_imu;
    worst = std::max(worst, (estimate.translation() - truth.translation()).norm());
    km.add_if_keyframe(k, estimate, {}, scan);
  }
  return worst;
}

TEST(KeyframeMap, TracksADriveWithEitherStructure) {
  const double kd = drive(map::MapStructure::kKdTree);
  const double ikd = drive(map::MapStructure::kIkdTree);
  EXPECT_LT(kd, 0.03);
  EXPECT_LT(ikd, 0.03);
}

}  // namespace
}  // namespace emvlio::registration
