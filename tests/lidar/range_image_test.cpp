#include "estimator/lidar/range_image.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tests/lidar/synthetic_scene.hpp"

namespace emvlio::lidar {
namespace {

TEST(RangeImage, EveryBeamLandsInItsRingAndColumn) {
  const auto rig = testing::small_rig();
  const auto s = testing::make_static_scan(rig);
  RangeImage image(rig);
  image.project(s.scan.points);
  EXPECT_EQ(image.valid_pixels(), s.scan.points.size());
  EXPECT_EQ(image.collisions(), 0u);
  // make_scan emits column-major, ring-minor; recover (ring, column) from the point itself.
  for (std::size_t i = 0; i < s.scan.points.size(); ++i) {
    const auto& p = s.scan.points[i];
    const int c = image.column_of(p.x, p.y);
    const int px = image.pixel(p.ring, c);
    ASSERT_EQ(image.point_index(px), static_cast<std::int32_t>(i));
    EXPECT_NEAR(image.range(px), std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), 1e-4);
  }
}

// The oracle: libm's atan2, as the column was defined before the fast path.
int reference_column(float x, float y, int cols) {
  const double two_pi = 6.283185307179586;
  const int c = static_cast<int>((std::atan2(double(y), double(x)) + two_pi / 2) * cols / two_pi);
  return c >= cols ? c - cols : (c < 0 ? 0 : c);
}

TEST(RangeImage, FastAzimuthColumnEqualsTheAtan2Column) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-60.f, 60.f);
  int mismatches = 0;
  for (const int cols : {512, 1024, 2048, 1800}) {
    for (int i = 0; i < 300000; ++i) {  // anywhere, and tiny or huge magnitudes
      const float scale = i % 3 == 0 ? 1e-3f : (i % 3 == 1 ? 1.f : 1e3f);
      const float x = scale * u(rng), y = scale * u(rng);
      mismatches += azimuth_column(x, y, cols) != reference_column(x, y, cols);
    }
    for (int c = 0; c <= cols; ++c) {  // on and a hair beside every bin boundary
      const double a = -M_PI + 2 * M_PI * c / cols;
      for (const double eps : {0.0, 1e-9, -1e-9, 1e-7, -1e-7, 1e-6, -1e-6}) {
        const float x = static_cast<float>(20.0 * std::cos(a + eps));
        const float y = static_cast<float>(20.0 * std::sin(a + eps));
        mismatches += azimuth_column(x, y, cols) != reference_column(x, y, cols);
      }
    }
    for (const float x : {0.f, -0.f, 1.f, -1.f, 5e-39f})  // axes, signed zeros, denormals
      for (const float y : {0.f, -0.f, 1.f, -1.f, 5e-39f})
        mismatches += azimuth_column(x, y, cols) != reference_column(x, y, cols);
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(RangeImage, RingZeroAtTopIsFlipped) {
  const auto rig = testing::small_rig();
  auto s = testing::make_static_scan(rig);
  RangeImage ref(rig);
  ref.project(s.scan.points);
  for (auto& p : s.scan.points) p.ring = static_cast<std::uint16_t>(rig.rings - 1 - p.ring);
  RangeImage flipped(rig);
  flipped.project(s.scan.points);
  for (int px = 0; px < rig.rings * rig.columns; ++px) ASSERT_EQ(ref.range(px), flipped.range(px));
}

TEST(RangeImage, MissingRingFieldFallsBackToElevation) {
  const auto rig = testing::small_rig();
  auto s = testing::make_static_scan(rig);
  RangeImage ref(rig);
  ref.project(s.scan.points);
  for (auto& p : s.scan.points) p.ring = 0;
  RangeImage by_elevation(rig);
  by_elevation.project(s.scan.points);
  std::size_t same = 0;
  for (int px = 0; px < rig.rings * rig.columns; ++px) same += ref.range(px) == by_elevation.range(px);
  EXPECT_EQ(same, static_cast<std::size_t>(rig.rings * rig.columns));
}

TEST(RangeImage, NearestPointWinsAndRangeLimitsApply) {
  const auto rig = testing::small_rig();
  RangeImage image(rig);
  std::vector<common::LidarPoint> pts(4);
  pts[0].x = 10.f, pts[0].ring = 5;
  pts[1].x = 6.f, pts[1].ring = 5;    // same pixel, nearer
  pts[2].x = 0.2f, pts[2].ring = 6;   // below min range
  pts[3].x = 500.f, pts[3].ring = 7;  // beyond max range
  pts[0].y = pts[1].y = 1e-3f;
  pts[1].ring = pts[0].ring = 31;  // a ring at the top so ring order detection sees ring 0 low
  image.project(pts);
  EXPECT_EQ(image.valid_pixels(), 1u);
  EXPECT_EQ(image.collisions(), 1u);
  EXPECT_EQ(image.out_of_range(), 2u);
  EXPECT_EQ(image.point_index(image.pixel(31, image.column_of(6.f, 1e-3f))), 1);
}

}  // namespace
}  // namespace emvlio::lidar
