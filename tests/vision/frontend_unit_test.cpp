// Pieces of the frontend without images of a world: feature ids, the health rules, the frame
// set grouping, the plane-ray depth and the bounded point window, against hand-worked answers.
#include <gtest/gtest.h>

#include "estimator/vision/depth_association.hpp"
#include "estimator/vision/multi_camera_frontend.hpp"
#include "estimator/vision/task_pool.hpp"

#include <stdexcept>

namespace emvlio::vision {
namespace {

TEST(FeatureIds, PackTheCameraIndexAboveTheLocalCounter) {
  EXPECT_EQ(camera_index_of(make_feature_id(2, 12345)), 2u);
  EXPECT_NE(make_feature_id(0, 7), make_feature_id(1, 7));
  EXPECT_EQ(make_feature_id(1, 7) & ((FeatureId{1} << kLocalIdBits) - 1), 7u);
}

common::CameraImage uniform(int grey, int w = 64, int h = 48) {
  common::CameraImage img;
  img.camera_id = "c";
  img.width = w;
  img.height = h;
  img.pixels.assign(static_cast<std::size_t>(w * h), static_cast<std::uint8_t>(grey));
  return img;
}

TEST(TaskPool, RunsEveryJobOnceAndRethrowsTheLowestFailingJob) {
  TaskPool pool(2);
  std::vector<int> out(7, 0);
  std::vector<std::function<void()>> jobs;
  for (int i = 0; i < 7; ++i)
    jobs.emplace_back([&out, i] {
      volatile double x = 0;  // a little CPU, so the workers' clock moves
      for (int k = 0; k < 200000; ++k) x = x + k;
      out[static_cast<std::size_t>(i)] += i * i;
    });
  pool.run(jobs);
  pool.run(jobs);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(out[static_cast<std::size_t>(i)], 2 * i * i);
  EXPECT_GT(pool.worker_cpu_ms(), 0.0);
  std::vector<std::function<void()>> failing = {
      [] {}, [] { throw std::runtime_error("job 1"); }, [] { throw std::runtime_error("job 2"); }};
  for (int repeat = 0; repeat < 20; ++repeat) {
    try {
      pool.run(failing);
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "job 1");
    }
  }
  TaskPool inline_pool(1);
  EXPECT_EQ(inline_pool.workers(), 0);
  inline_pool.run(jobs);
  EXPECT_EQ(out[3], 27);
  EXPECT_EQ(inline_pool.worker_cpu_ms(), 0.0);
}

TEST(CameraHealth, ImageRulesSaturatedDarkFrozen) {
  const CameraHealthParams p;
  EXPECT_EQ(judge_image(image_stats(uniform(255), {}, p), p).reason, HealthReason::kSaturated);
  EXPECT_EQ(judge_image(image_stats(uniform(10), {}, p), p).reason, HealthReason::kDark);
  const common::CameraImage mid = uniform(128);
  EXPECT_EQ(judge_image(image_stats(mid, {}, p), p).status, CameraStatus::kOk);
  const CameraVerdict frozen = judge_image(image_stats(mid, mid.pixels, p), p);
  EXPECT_EQ(frozen.status, CameraStatus::kBlind);
  EXPECT_EQ(frozen.reason, HealthReason::kFrozen);
  // A third of the image clipped: degraded, not blind.
  common::CameraImage part = uniform(128);
  for (int v = 0; v < 16; ++v)
    for (int u = 0; u < 64; ++u) part.pixels[static_cast<std::size_t>(v * 64 + u)] = 255;
  EXPECT_EQ(judge_image(image_stats(part, {}, p), p).status, CameraStatus::kDegraded);
  EXPECT_EQ(judge_tracks({}, 5, p).reason, HealthReason::kTooFewTracks);
  EXPECT_EQ(judge_tracks({}, 5, p).status, CameraStatus::kBlind);
  EXPECT_EQ(judge_tracks({}, 20, p).status, CameraStatus::kDegraded);
  EXPECT_EQ(judge_tracks({}, 100, p).status, CameraStatus::kOk);
}

TEST(FrameSets, GroupByStampWithinHalfAPeriod) {
  std::vector<common::CameraParams> cams(3);
  cams[0].id = "a";
  cams[1].id = "b";
  cams[2].id = "c";
  FrameSetAssembler assembler(cams, 0.5);  // 20 Hz: 25 ms
  auto img = [](const char* id, double t) {
    common::CameraImage i;
    i.camera_id = id;
    i.stamp = common::from_seconds(t);
    return i;
  };
  EXPECT_TRUE(assembler.push(img("a", 1.000)).empty());
  EXPECT_TRUE(assembler.push(img("b", 1.010)).empty());
  const auto full = assembler.push(img("c", 1.020));  // complete: released at once
  ASSERT_EQ(full.size(), 1u);
  EXPECT_EQ(full[0].stamp, common::from_seconds(1.0));
  EXPECT_TRUE(full[0].images[2].has_value());
  EXPECT_TRUE(assembler.push(img("a", 1.050)).empty());
  const auto closed = assembler.push(img("b", 1.100));  // beyond 25 ms: "a" alone
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_TRUE(closed[0].images[0].has_value());
  EXPECT_FALSE(closed[0].images[1].has_value());
  EXPECT_TRUE(assembler.push(img("x", 1.1)).empty());
  EXPECT_EQ(assembler.ignored(), 1);
  ASSERT_TRUE(assembler.finish().has_value());
}

TEST(DepthAssociation, PlaneThroughThreePointsMeetsTheRay) {
  const DepthAssociationParams p;
  // The plane z = 5 through three points; the ray at 30 deg off axis meets it at 5 / cos 30.
  const Eigen::Vector3d bearing(std::sin(M_PI / 6), 0.0, std::cos(M_PI / 6));
  const double d = plane_depth(bearing, {2.8, 0.1, 5.0}, {2.9, -0.1, 5.0}, {3.0, 0.1, 5.0}, p);
  EXPECT_NEAR(d, 5.0 / std::cos(M_PI / 6), 1e-12);
  // Neighbours on a near pole and the far wall: the range spread rejects them.
  EXPECT_EQ(plane_depth(Eigen::Vector3d::UnitZ(), {0.1, 0, 3}, {-0.1, 0, 3}, {0, 0.1, 9}, p), 0.0);
  // Too near.
  EXPECT_EQ(plane_depth(Eigen::Vector3d::UnitZ(), {0.1, 0, 0.3}, {-0.1, 0, 0.3}, {0, 0.1, 0.3}, p), 0.0);
  // Collinear: no plane.
  EXPECT_EQ(plane_depth(Eigen::Vector3d::UnitZ(), {0, 0, 4}, {0, 0, 5}, {0, 0, 6}, p), 0.0);
}

TEST(DepthAssociation, WindowStaysWithinItsBudget) {
  DepthAssociationParams p;
  p.window_scans = 2;
  p.max_window_points = 1000;
  LidarPointWindow w(p);
  for (int scan = 0; scan < 5; ++scan) w.add(std::vector<Eigen::Vector3f>(2000, Eigen::Vector3f::Ones()));
  EXPECT_LE(w.size(), 1000u);
  EXPECT_GE(w.size(), 900u);
}

TEST(DepthAssociation, WallInFrontGivesItsDepthToEveryFeature) {
  common::CameraParams cp;  // 400 px focal, 720 x 540, no distortion
  const CameraModel cam(cp);
  DepthAssociationParams p;
  LidarPointWindow w(p);
  std::vector<Eigen::Vector3f> wall;  // z = 8 m in the camera (= world) frame, 0.5 deg grid
  for (double a = -0.8; a <= 0.8; a += 0.0087)
    for (double b = -0.6; b <= 0.6; b += 0.0087)
      wall.emplace_back(static_cast<float>(8.0 * std::tan(a)), static_cast<float>(8.0 * std::tan(b)), 8.f);
  w.add(wall);
  std::vector<Feature> features(3);
  features[0].pixel = {360, 270};
  features[1].pixel = {100, 50};
  features[2].pixel = {700, 500};
  for (Feature& f : features) f.bearing = cam.unproject(f.pixel).bearing;
  EXPECT_EQ(associate_depth(w, cam, Eigen::Isometry3d::Identity(), p, features), 3u);
  for (const Feature& f : features) EXPECT_NEAR(f.depth_m * f.bearing.z(), 8.0, 1e-3);
}

}  // namespace
}  // namespace emvlio::vision
