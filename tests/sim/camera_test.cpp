// The cameras: a world point projected with the rig's camera model lands where the rendered
// image shows it (a marker disc on a wall); faults change the frames as the scenario says;
// same seed, same pixels.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator/vision/camera_model.hpp"
#include "sim/camera_synth.hpp"
#include "sim/preview.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "sim_test_util.hpp"

namespace emvlio::sim {
namespace {

// A 1 m marker (a black disc of radius 0.25 m with a white centre on mid grey) at `centre`,
// facing -x (towards a camera looking along +x), in front of a white wall that fills even a
// fisheye image (background would count as dark).
World marker_world(const Eigen::Vector3d& centre) {
  World w;
  w.textures.push_back(make_texture(TextureKind::kMarker, 512, 1));
  w.textures.push_back(make_texture(TextureKind::kWhite, 16, 1));
  const Eigen::Vector3d u(0, -0.5, 0), v(0, 0, -0.5);  // image right = -y, down = -z
  Mesh& m = w.meshes.emplace_back();
  MeshBuilder(m, 1.0).quad_uv(centre - u - v, centre + u - v, centre + u + v, centre - u + v, {0, 0}, {1, 1});
  Mesh& wall = w.meshes.emplace_back();
  wall.texture = 1;
  const Eigen::Vector3d back = centre + Eigen::Vector3d(0.05, 0, 0);
  MeshBuilder(wall, 1.0).quad(back - 400 * u - 400 * v, back + 400 * u - 400 * v, back + 400 * u + 400 * v, back - 400 * u + 400 * v);
  return w;
}

struct Blob {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  int pixels = 0;
};

Blob dark_blob(const render::Image& img) {
  Blob b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const double darkness = std::max(0.0, 64.0 - *img.at(x, y)) / 64.0;
      if (darkness <= 0.0) continue;
      b.centroid += darkness * Eigen::Vector2d(x, y);
      b.pixels += 1;
    }
  double weight = 0.0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) weight += std::max(0.0, 64.0 - *img.at(x, y)) / 64.0;
  if (weight > 0) b.centroid /= weight;
  return b;
}

// The simulator's radtan camera, EuRoC's (strong radtan) and Newer College's fisheye.
std::vector<common::CameraParams> lenses() {
  std::vector<common::CameraParams> out = {testing::default_rig().cameras[0]};
  common::CameraParams& euroc = out.emplace_back();
  euroc.id = "euroc";
  euroc.intrinsics << 458.654, 457.296, 367.215, 248.375;
  euroc.distortion << -0.28340811, 0.07395907, 0.00019359, 1.76187114e-05;
  euroc.width = 752;
  euroc.height = 480;
  common::CameraParams& ncd = out.emplace_back();
  ncd.id = "ncd_cam0";
  ncd.model = common::CameraModel::kPinholeEquidistant;
  ncd.intrinsics << 352.779, 354.609, 359.035, 260.546;
  ncd.distortion << -0.04217, -0.00413, 0.00179, -0.00063;
  return out;
}

TEST(SimCamera, ProjectedWorldPointLandsOnTheRenderedMarker) {
  // The camera looks along world +x from the origin; markers at several image positions,
  // including the distorted corners.
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  T_world_cam.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  for (const common::CameraParams& cam : lenses()) {
    const vision::CameraModel model(cam);
    for (const Eigen::Vector3d& centre : {Eigen::Vector3d(8, 0, 0), Eigen::Vector3d(6, -3.5, 2.5),
                                         Eigen::Vector3d(7, 4.2, -3.0)}) {
      const World world = marker_world(centre);
      CameraSynthesizer synth(world, {cam});
      const render::Image img = synth.render(0, T_world_cam).grey;
      const vision::ProjectResult expected = model.project(T_world_cam.inverse() * centre);
      ASSERT_TRUE(expected.valid);
      const Blob blob = dark_blob(img);
      ASSERT_GT(blob.pixels, 200) << cam.id << ": marker not visible at " << centre.transpose();
      EXPECT_LT((blob.centroid - expected.pixel).norm(), 0.5)
          << cam.id << ": expected " << expected.pixel.transpose() << " rendered "
          << blob.centroid.transpose();
    }
  }
}

// The renderer's lens is the camera model's inverse: each table ray projects back onto its
// pixel, the frame around the image included.
TEST(SimCamera, LensTableRaysProjectOntoTheirPixels) {
  for (const common::CameraParams& cam : lenses()) {
    const vision::CameraModel model(cam);
    const render::PinholeCamera pinhole = to_pinhole(cam);
    ASSERT_NE(pinhole.lens, nullptr);
    EXPECT_EQ(pinhole.fx, cam.intrinsics[0]);
    EXPECT_EQ(pinhole.cy, cam.intrinsics[3]);
    double worst = 0.0;
    for (int v = -1; v <= cam.height; ++v)
      for (int u = -1; u <= cam.width; ++u) {
        const Eigen::Vector2d& ray = pinhole.lens->ray(u, v);
        const vision::ProjectResult px = model.project({ray.x(), ray.y(), 1.0});
        ASSERT_TRUE(px.valid) << cam.id << " " << u << " " << v;
        worst = std::max(worst, (px.pixel - Eigen::Vector2d(u, v)).norm());
      }
    EXPECT_LT(worst, 1e-7) << cam.id;
  }
}

double mean(const common::CameraImage& img) {
  double s = 0;
  for (auto p : img.pixels) s += p;
  return s / static_cast<double>(img.pixels.size());
}
double stddev(const common::CameraImage& img) {
  const double m = mean(img);
  double s = 0;
  for (auto p : img.pixels) s += (p - m) * (p - m);
  return std::sqrt(s / static_cast<double>(img.pixels.size()));
}

TEST(SimCamera, FaultWindowsShapeTheFrames) {
  const auto rig = testing::default_rig();
  ScenarioParams s = load_scenario("ci_faults");
  s.duration_s = 4.6;  // past the last camera fault window
  auto src = make_sim_source(s, rig, {});
  int front = 0, front_saturated = 0, left_black = 0, right_frozen = 0;
  double front_mean_ok = 0, front_mean_saturated = 0;
  std::vector<std::uint8_t> right_first_frozen;
  while (auto m = src->next()) {
    const auto* img = std::get_if<common::CameraImage>(&*m);
    if (!img) continue;
    ASSERT_EQ(img->width, 720);
    ASSERT_EQ(img->height, 540);
    const double t = common::to_seconds(img->stamp);
    if (img->camera_id == "front") {
      ++front;
      EXPECT_FALSE(t >= 4.0 && t < 4.5) << "dropped window delivered a frame at " << t;
      if (t >= 1.5 && t < 2.5) front_mean_saturated += mean(*img), ++front_saturated;
      else if (t < 1.5) front_mean_ok += mean(*img);
    }
    if (img->camera_id == "left" && t >= 2.0 && t < 3.0) {
      EXPECT_LT(stddev(*img), 5.0);
      EXPECT_LT(mean(*img), 30.0);
      ++left_black;
    } else if (img->camera_id == "left") {
      EXPECT_GT(stddev(*img), 10.0) << "a normal frame has texture, t=" << t;
    }
    if (img->camera_id == "right" && t >= 3.0 && t < 4.0) {
      if (right_first_frozen.empty()) right_first_frozen = img->pixels;
      EXPECT_TRUE(img->pixels == right_first_frozen);
      ++right_frozen;
    }
  }
  EXPECT_EQ(front, 93 - 10);
  EXPECT_EQ(front_saturated, 20);
  EXPECT_GT(front_mean_saturated / front_saturated, front_mean_ok / 30.0 + 60.0);
  EXPECT_EQ(left_black, 20);
  EXPECT_EQ(right_frozen, 20);
  EXPECT_EQ(src->stats().dropped.at("camera_dropped_frame"), 10);
}

// The LiDAR worker casts while the cameras render: frames and scans as without it.
TEST(SimCamera, LidarPrefetchGivesTheSameFramesAndScans) {
  const auto rig = testing::default_rig();
  ScenarioParams s = load_scenario("ci_quad");
  s.duration_s = 0.35;
  const auto sim = std::make_shared<const Simulation>(s, rig);
  SimOptions on, off;
  on.cameras = off.cameras = "left,right";
  off.prefetch_lidar = false;
  auto a = make_sim_source(sim, on), b = make_sim_source(sim, off);
  const std::string sa = testing::serialize(*a), sb = testing::serialize(*b);
  EXPECT_GT(sa.size(), 2u * 8u * 720u * 540u);  // frames at 0, 0.05, ..., 0.35 s
  EXPECT_TRUE(sa == sb);
  EXPECT_EQ(a->stats().camera_images, 16);
  EXPECT_EQ(a->stats().lidar_scans, 3);
}

// The cheaper texture filter changes the frames only slightly: mip-nearest against trilinear
// on the noiseless quad (the scenario key reaches the renderer, and the images stay alike).
TEST(SimCamera, MipmapNearestFramesStayCloseToTrilinear) {
  const auto rig = testing::default_rig();
  ScenarioParams s = load_scenario("ci_quad", {{"camera_texture_filter", "trilinear"}});
  EXPECT_EQ(s.camera_texture_filter, CameraTextureFilter::kTrilinear);
  const Simulation tri(s, rig);
  s.camera_texture_filter = CameraTextureFilter::kMipmapNearest;
  const Simulation near(s, rig);
  const auto a = camera_frames(tri, common::from_seconds(4.0)), b = camera_frames(near, common::from_seconds(4.0));
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t c = 0; c < a.size(); ++c) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a[c].pixels.size(); ++i) sum += std::abs(a[c].pixels[i] - b[c].pixels[i]);
    const double mean = sum / static_cast<double>(a[c].pixels.size());
    EXPECT_GT(mean, 0.0) << "camera " << c << ": the filter did not reach the renderer";
    EXPECT_LT(mean, 2.0) << "camera " << c;
  }
}

TEST(SimCamera, SameSeedSamePixels) {
  const auto rig = testing::default_rig();
  ScenarioParams s = load_scenario("ci_quad");
  s.duration_s = 0.3;
  const auto sim = std::make_shared<const Simulation>(s, rig);
  auto frames = [&](std::uint64_t seed) {
    SimOptions o;
    o.seed = seed;
    auto src = make_sim_source(sim, o);
    std::vector<std::uint8_t> all;
    while (auto m = src->next())
      if (const auto* img = std::get_if<common::CameraImage>(&*m)) all.insert(all.end(), img->pixels.begin(), img->pixels.end());
    return all;
  };
  const auto a = frames(1), b = frames(1), c = frames(2);
  EXPECT_EQ(a.size(), 7u * 3u * 720u * 540u);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
}

}  // namespace
}  // namespace emvlio::sim
