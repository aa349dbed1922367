#include <gtest/gtest.h>

#include <random>

#include "render/image.hpp"
#include "render/snapshot_geometry.hpp"
#include "render/view_camera.hpp"

namespace emvlio::render {
namespace {

Scene random_scene(std::mt19937& rng) {
  std::uniform_real_distribution<double> c(-500.0, 500.0), s(0.01, 300.0);
  const Eigen::Vector3d center(c(rng), c(rng), 0.1 * c(rng));
  const Eigen::Vector3d size(s(rng), s(rng), 0.2 * s(rng));
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Scene scene;
  for (int i = 0; i < 300; ++i)
    scene.points.push_back((center + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(size)).cast<float>());
  for (int i = 0; i < 20; ++i)
    scene.trajectory.points.push_back(center + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(size));
  return scene;
}

// Property: auto-fitted top and orbit views put every point of the scene inside the image
// (and inside the depth range), for random scenes, aspect ratios and viewing angles.
TEST(ViewCamera, FittedViewsContainEveryPoint) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> side(8, 4096);
  std::uniform_real_distribution<double> az(-3.14, 3.14), el(-1.5, 1.5);
  for (int trial = 0; trial < 200; ++trial) {
    const Scene scene = random_scene(rng);
    View view;
    view.mode = trial % 2 == 0 ? ViewMode::kTop : ViewMode::kOrbit;
    view.width = side(rng);
    view.height = side(rng);
    view.azimuth_rad = az(rng);
    view.elevation_rad = el(rng);
    const ViewCamera cam = make_view_camera(scene_bounds(scene), view, Eigen::Isometry3d::Identity());
    auto check = [&](const Eigen::Vector3d& p) {
      Eigen::Vector2d px;
      double depth = 0.0;
      ASSERT_TRUE(world_to_pixel(cam, view.width, view.height, p, px, depth)) << "trial " << trial;
      EXPECT_GE(px.x(), 0.0) << "trial " << trial;
      EXPECT_LE(px.x(), view.width) << "trial " << trial;
      EXPECT_GE(px.y(), 0.0) << "trial " << trial;
      EXPECT_LE(px.y(), view.height) << "trial " << trial;
      EXPECT_GT(depth, -1.0);
      EXPECT_LT(depth, 1.0);
    };
    for (const auto& p : scene.points) check(p.cast<double>());
    for (const auto& p : scene.trajectory.points) check(p);
  }
}

TEST(ViewCamera, TopViewIsNorthUpAndEastRight) {
  Scene scene;
  scene.points = {{0.f, 0.f, 0.f}, {10.f, 0.f, 0.f}, {0.f, 10.f, 0.f}};
  View view;
  const ViewCamera cam = make_view_camera(scene_bounds(scene), view, Eigen::Isometry3d::Identity());
  Eigen::Vector2d origin, east, north;
  double d = 0.0;
  ASSERT_TRUE(world_to_pixel(cam, view.width, view.height, {0, 0, 0}, origin, d));
  ASSERT_TRUE(world_to_pixel(cam, view.width, view.height, {10, 0, 0}, east, d));
  ASSERT_TRUE(world_to_pixel(cam, view.width, view.height, {0, 10, 0}, north, d));
  EXPECT_GT(east.x(), origin.x() + 10.0);
  EXPECT_NEAR(east.y(), origin.y(), 1e-9);
  EXPECT_LT(north.y(), origin.y() - 10.0);  // image y grows downwards
  EXPECT_NEAR((east - origin).norm(), (north - origin).norm(), 1e-9);  // square pixels
  EXPECT_NEAR(cam.meters_per_pixel * (east - origin).norm(), 10.0, 1e-9);
}

TEST(ViewCamera, FollowViewLooksAlongTheHeading) {
  Scene scene;
  scene.points = {{0.f, 0.f, 0.f}};
  View view;
  view.mode = ViewMode::kFollow;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(5, 5, 0);
  const ViewCamera cam = make_view_camera(scene_bounds(scene), view, pose);
  EXPECT_LT(cam.eye.y(), 5.0 - 1.0);  // behind the body (heading +y)
  EXPECT_NEAR(cam.eye.x(), 5.0, 1e-9);
  Eigen::Vector2d px;
  double d = 0.0;
  ASSERT_TRUE(world_to_pixel(cam, view.width, view.height, {5, 5, 0}, px, d));
  EXPECT_NEAR(px.x(), view.width / 2.0, 1e-6);  // the pose is centred horizontally
}

TEST(ViewCamera, RejectsOversizedAndNonFiniteViews) {
  View view;
  view.width = 5000;
  EXPECT_THROW(validate(view), RenderError);
  view.width = 100;
  view.elevation_rad = std::nan("");
  EXPECT_THROW(validate(view), RenderError);
}

TEST(Decimation, StrideKeepsAtMostTheBudgetEvenlyAndDeterministically) {
  const auto idx = decimate_stride(1000003, 1000);
  ASSERT_EQ(idx.size(), 1000u);
  EXPECT_EQ(idx.front(), 0u);
  for (std::size_t i = 1; i < idx.size(); ++i) {
    EXPECT_GT(idx[i], idx[i - 1]);
    EXPECT_EQ(idx[i], i * 1000003 / 1000);  // exactly floor(i n / keep)
  }
  EXPECT_EQ(decimate_stride(10, 100).size(), 10u);
}

TEST(LineBuilder, SegmentsCrossingTheNearPlaneAreClipped) {
  View view;
  view.mode = ViewMode::kFollow;
  Scene scene;
  scene.points = {{0.f, 0.f, 0.f}};
  const ViewCamera cam = make_view_camera(scene_bounds(scene), view, Eigen::Isometry3d::Identity());
  LineBuilder lines(cam.clip_from_world(), view.width, view.height);
  lines.segment(cam.eye - Eigen::Vector3d(100, 0, 0), Eigen::Vector3d(10, 0, 0), 3.0, Rgba{});
  ASSERT_EQ(lines.vertices().size(), 6u);
  for (const auto& v : lines.vertices()) {
    EXPECT_GT(v.clip[3], 0.0f);
    EXPECT_GE(v.clip[2], -v.clip[3] - 1e-4f);
  }
}

}  // namespace
}  // namespace emvlio::render

namespace emvlio::render {
namespace {

TEST(ViewCamera, FitFractionIgnoresStrayPointsButKeepsTheTrajectory) {
  Scene scene;
  for (int i = 0; i < 1000; ++i) scene.points.emplace_back(i % 10, (i / 10) % 10, 0.f);
  scene.points.emplace_back(500.f, 0.f, 0.f);  // one far return
  scene.trajectory.points = {{0, 0, 0}, {0, -20, 0}};
  const Bounds all = fit_bounds(scene, 1.0), robust = fit_bounds(scene, 0.98);
  EXPECT_EQ(all.max.x(), 500.0);
  EXPECT_LE(robust.max.x(), 9.0);
  EXPECT_EQ(robust.min.y(), -20.0);
}

// The default framing (2-98 % widened by half its size per side, within the points): a
// compact map is framed exactly whole, a scan with 1 % of its returns 200 m out on its bulk.
TEST(ViewCamera, DefaultFramingIsRobustToFarReturnsAndExactOnCompactMaps) {
  const View v;
  Scene compact;
  for (int i = 0; i < 1000; ++i) compact.points.emplace_back(i % 10, (i / 10) % 10, 0.1f * (i % 7));
  const Bounds whole = scene_bounds(compact), fitted = fit_bounds(compact, v.fit_fraction, v.fit_margin);
  EXPECT_EQ(fitted.min, whole.min);
  EXPECT_EQ(fitted.max, whole.max);

  Scene stray = compact;
  for (int i = 0; i < 10; ++i) stray.points.emplace_back(200.f, -150.f + i, 40.f);
  const Bounds robust = fit_bounds(stray, v.fit_fraction, v.fit_margin);
  EXPECT_EQ(scene_bounds(stray).max.x(), 200.0);
  EXPECT_LE(robust.max.x(), 9.0 * 1.5);   // the grid's 0..9 and half of it each side
  EXPECT_GE(robust.min.y(), -9.0 * 0.5);
  EXPECT_LE(robust.max.z(), 1.0);
  EXPECT_GE(robust.max.x(), 9.0);  // and nothing of the bulk is cut
}

}  // namespace
}  // namespace emvlio::render
