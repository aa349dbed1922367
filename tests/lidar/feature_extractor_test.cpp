#include "estimator/lidar/feature_extractor.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "estimator/lidar/lidar_frontend.hpp"
#include "tests/lidar/synthetic_scene.hpp"

namespace emvlio::lidar {
namespace {

double distance_to_vertical_line(const Point& p, double x, double y) {
  return std::hypot(p.x() - x, p.y() - y);
}

// Distance to the nearest crease of the box street: vertical corners, wall foot and wall top.
double distance_to_crease(const Point& p) {
  double d = std::abs(p.z() + testing::kHeight);  // wall foot / pillar foot
  d = std::min(d, std::abs(p.z() - (testing::kWallTop - testing::kHeight)));
  for (double x : {testing::kPillarMin[0], testing::kPillarMax[0]})
    for (double y : {testing::kPillarMin[1], testing::kPillarMax[1]})
      d = std::min(d, distance_to_vertical_line(p, x, y));
  for (double x : {-testing::kWallX, testing::kWallX})
    for (double y : {-testing::kWallY, testing::kWallY}) d = std::min(d, distance_to_vertical_line(p, x, y));
  return d;
}

struct Extracted {
  FeatureCloud cloud;
  std::size_t kept = 0;
};

// LOAM's range curvature also flags oblique planes when the azimuth step is coarse (it grows
// with r''(azimuth) * step^2), so the feature tests use a fine 2048-column rig.
common::LidarParams fine_rig() {
  auto rig = testing::small_rig();
  rig.columns = 2048;
  return rig;
}

// A scan projected and noise-filtered, ready for the extractor.
struct PreparedScan {
  PreparedScan(const common::LidarParams& rig, const decltype(common::LidarScan::points)& points)
      : image(rig) {
    image.project(points);
    nr.apply(image);
  }
  RangeImage image;
  NoiseRemoval nr;
};

Extracted run(FeatureParams params) {
  const auto rig = fine_rig();
  const auto s = testing::make_static_scan(rig);
  RangeImage image(rig);
  image.project(s.scan.points);
  NoiseRemoval nr;
  Extracted out;
  out.kept = nr.apply(image).kept;
  FeatureExtractor fx(params);
  fx.extract(image, nr, Eigen::Isometry3d::Identity(), out.cloud);
  return out;
}

TEST(FeatureExtractor, EdgesLieOnCreasesAndPlanarPointsDominate) {
  FeatureParams p;
  p.edge_leaf_m = p.planar_leaf_m = 0.0;
  const auto e = run(p);
  ASSERT_GT(e.cloud.edges.size(), 20u);
  EXPECT_EQ(e.cloud.edges.size() + e.cloud.planar.size(), e.kept);
  std::size_t on_crease = 0, near_pillar_corner = 0;
  for (const auto& q : e.cloud.edges) {
    on_crease += distance_to_crease(q) < 0.4;
    near_pillar_corner += distance_to_vertical_line(q, testing::kPillarMin[0], testing::kPillarMin[1]) < 0.3;
  }
  EXPECT_GE(on_crease, e.cloud.edges.size() * 95 / 100);
  EXPECT_GT(near_pillar_corner, 3u);  // the convex pillar corner facing the sensor
  EXPECT_GT(e.cloud.planar.size(), 10 * e.cloud.edges.size());
}

// A gap of missing returns (grazing dropouts, removed noise) on a flat wall: the +-5 window
// of a point beside it spans the gap, and the range "curvature" there measures the gap, not
// the surface. Such points must never become edges.
TEST(FeatureExtractor, NoEdgesAtTheBordersOfAGapOnAFlatWall) {
  const auto rig = fine_rig();
  auto s = testing::make_static_scan(rig);
  constexpr double kGapFrom = -1.9, kGapTo = -1.75;  // ~49 columns of the y = -8 wall and ground
  auto azimuth = [](const auto& p) { return std::atan2(double(p.y), double(p.x)); };
  auto& pts = s.scan.points;
  pts.erase(std::remove_if(pts.begin(), pts.end(), [&](const common::LidarPoint& p) {
              return azimuth(p) > kGapFrom && azimuth(p) < kGapTo;
            }),
            pts.end());
  const PreparedScan scan(rig, pts);
  FeatureParams params;
  params.edge_leaf_m = params.planar_leaf_m = 0.0;
  FeatureExtractor fx(params);
  FeatureCloud cloud;
  fx.extract(scan.image, scan.nr, Eigen::Isometry3d::Identity(), cloud);
  ASSERT_GT(cloud.edges.size(), 20u);  // the real creases are still found
  std::size_t beside_gap = 0;
  for (const auto& q : cloud.edges) {
    const double az = std::atan2(double(q.y()), double(q.x()));
    const bool near_border = std::abs(az - kGapFrom) < 0.03 || std::abs(az - kGapTo) < 0.03;
    beside_gap += near_border && distance_to_crease(q) > 0.4;
  }
  EXPECT_EQ(beside_gap, 0u);
}

// A sparse scene (here: a coarse leaf on a small street) gets its planar leaf halved until
// enough features survive; a dense one keeps the configured leaf.
TEST(FeatureExtractor, SparseScenesGetAFinerPlanarLeaf) {
  const auto rig = fine_rig();
  const PreparedScan scan(rig, testing::make_static_scan(rig).scan.points);
  const RangeImage& image = scan.image;
  const NoiseRemoval& nr = scan.nr;
  FeatureParams params;
  params.planar_leaf_m = 4.0;
  params.min_feature_points = 0;
  FeatureExtractor coarse(params);
  FeatureCloud at_leaf;
  coarse.extract(image, nr, Eigen::Isometry3d::Identity(), at_leaf);
  EXPECT_EQ(coarse.planar_leaf_used(), 4.0);

  params.min_feature_points = static_cast<int>(at_leaf.edges.size() + at_leaf.planar.size()) + 1;
  params.max_planar_leaf_halvings = 3;
  FeatureExtractor adaptive(params);
  FeatureCloud refined;
  adaptive.extract(image, nr, Eigen::Isometry3d::Identity(), refined);
  EXPECT_LT(adaptive.planar_leaf_used(), 4.0);
  EXPECT_GE(adaptive.planar_leaf_used(), 0.5);  // at most three halvings
  EXPECT_GT(refined.planar.size(), at_leaf.planar.size());
  EXPECT_EQ(refined.edges.size(), at_leaf.edges.size());  // only the planar leaf adapts
  // It stops at the first leaf that is enough: one halving fewer would not have been.
  if (adaptive.planar_leaf_used() < 4.0) {
    FeatureParams one_less = params;
    one_less.planar_leaf_m = 2.0 * adaptive.planar_leaf_used();
    one_less.min_feature_points = 0;
    FeatureExtractor check(one_less);
    FeatureCloud c;
    check.extract(image, nr, Eigen::Isometry3d::Identity(), c);
    EXPECT_LT(c.edges.size() + c.planar.size(), static_cast<std::size_t>(params.min_feature_points));
  }
}

TEST(FeatureExtractor, AllPlanarModeHasNoEdges) {
  FeatureParams p;
  p.mode = FeatureMode::kAllPlanar;
  p.planar_leaf_m = 0.0;
  const auto e = run(p);
  EXPECT_TRUE(e.cloud.edges.empty());
  EXPECT_EQ(e.cloud.planar.size(), e.kept);
}

TEST(FeatureExtractor, OutputIsInTheBodyFrame) {
  const auto rig = testing::small_rig();
  const PreparedScan scan(rig, testing::make_static_scan(rig).scan.points);
  const RangeImage& image = scan.image;
  const NoiseRemoval& nr = scan.nr;
  FeatureParams p;
  p.edge_leaf_m = p.planar_leaf_m = 0.0;
  FeatureExtractor fx(p);
  FeatureCloud lidar_frame, body;
  fx.extract(image, nr, Eigen::Isometry3d::Identity(), lidar_frame);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  fx.extract(image, nr, T, body);
  ASSERT_EQ(lidar_frame.planar.size(), body.planar.size());
  for (std::size_t i = 0; i < body.planar.size(); ++i)
    ASSERT_LT((body.planar[i] - (T.cast<float>() * lidar_frame.planar[i])).norm(), 1e-5f);
}

using VoxelKey = std::tuple<long, long, long>;
VoxelKey brute_key(const Point& p, float leaf) {
  return {std::lround(std::floor(p.x() / leaf)), std::lround(std::floor(p.y() / leaf)),
          std::lround(std::floor(p.z() / leaf))};
}

// One filter object for every case, so the table grows and is reused across calls.
void expect_brute_force_centroids(VoxelFilter& f, const PointVector& in, float leaf) {
  std::map<VoxelKey, std::pair<Eigen::Vector3d, int>> voxels;
  for (const auto& p : in) {
    auto& v = voxels.try_emplace(brute_key(p, leaf), Eigen::Vector3d::Zero(), 0).first->second;
    v.first += p.cast<double>();
    v.second += 1;
  }
  PointVector out;
  f.apply(in, leaf, out);
  ASSERT_EQ(out.size(), voxels.size());
  for (const auto& q : out) {
    const auto it = voxels.find(brute_key(q, leaf));
    ASSERT_NE(it, voxels.end());
    EXPECT_LT((q.cast<double>() - it->second.first / it->second.second).norm(), 1e-4);
  }
}

TEST(VoxelFilter, MatchesBruteForceCentroids) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-20.f, 20.f);
  VoxelFilter f;
  PointVector in(5000);
  for (auto& p : in) p = Point(u(rng), u(rng), u(rng) * 0.1f);
  expect_brute_force_centroids(f, in, 1.5f);
  PointVector many(60000);  // ~60k voxels: the table doubles several times in one call
  for (auto& p : many) p = Point(u(rng), u(rng), u(rng));
  expect_brute_force_centroids(f, many, 0.05f);
  PointVector ring;  // a scan ring: long runs of neighbours in one voxel, voxels revisited
  for (int i = 0; i < 20000; ++i) {
    const float a = 0.001f * i;
    ring.emplace_back(10.f * std::cos(a), 10.f * std::sin(a), 0.01f * (i % 7));
  }
  expect_brute_force_centroids(f, ring, 0.4f);
  expect_brute_force_centroids(f, in, 1.5f);  // and back to a small cloud
}

TEST(LidarFrontend, ProcessesAScanDeterministically) {
  const auto rig = testing::small_rig();
  const auto s = testing::make_static_scan(rig);
  LidarFrontendParams params;
  LidarFrontend a(rig, params), b(rig, params);
  FeatureCloud fa, fb;
  const auto ra = a.process(s.scan, nullptr, fa);
  a.process(s.scan, nullptr, fa);  // buffers reused on the second scan
  b.process(s.scan, [](common::Timestamp) { return Eigen::Isometry3d::Identity(); }, fb);
  EXPECT_EQ(ra.input_points, s.scan.points.size());
  EXPECT_EQ(ra.noise.kept, ra.projected_points);  // a clean scene loses nothing
  ASSERT_EQ(fa.planar.size(), fb.planar.size());
  ASSERT_EQ(fa.edges.size(), fb.edges.size());
  for (std::size_t i = 0; i < fa.planar.size(); ++i) ASSERT_EQ(fa.planar[i], fb.planar[i]);
  EXPECT_GT(fa.planar.size(), 100u);
}

}  // namespace
}  // namespace emvlio::lidar
