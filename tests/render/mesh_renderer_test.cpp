#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/mesh_renderer.hpp"
#include "tests/render/test_lens.hpp"

namespace emvlio::render {
namespace {

// A smooth texture (low-frequency sines): bilinear and trilinear sampling reproduce the
// function closely, so the rendered grey at a pixel can be checked against the texture value
// of the world point the camera model projects there.
double smooth_value(double u, double v) {
  return 128.0 + 60.0 * std::sin(2.0 * M_PI * u) + 50.0 * std::cos(2.0 * M_PI * v);
}

GreyTexture smooth_texture(int n) {
  GreyTexture t;
  t.width = t.height = n;
  t.pixels.resize(static_cast<std::size_t>(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      t.pixels[static_cast<std::size_t>(y) * n + x] =
          static_cast<std::uint8_t>(std::lround(smooth_value((x + 0.5) / n, (y + 0.5) / n)));
  return t;
}

// A plane through `origin` spanned by a and b (each one texture period of uv).
TexturedMesh plane(const Eigen::Vector3f& origin, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                   float periods) {
  TexturedMesh m;
  m.vertices = {origin - a * periods - b * periods, origin + a * periods - b * periods,
                origin + a * periods + b * periods, origin - a * periods + b * periods};
  m.uvs = {{-periods, -periods}, {periods, -periods}, {periods, periods}, {-periods, periods}};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

// No lens, and two made-up lens tables (tests/render/test_lens.hpp): barrel-like and its
// opposite.
enum class Lens { kNone, kBarrel, kPincushion };

PinholeCamera camera(Lens lens) {
  PinholeCamera c;  // 720 x 540, like the simulator's
  c.fx = c.fy = 360.0;
  c.cx = 359.5;
  c.cy = 269.5;
  if (lens == Lens::kBarrel) c.lens = testing::warped_lens(c, 0.12);
  if (lens == Lens::kPincushion) c.lens = testing::warped_lens(c, -0.06);
  return c;
}

// The ray the camera sees at pixel centre (u, v): from its lens table, or the pinhole's.
Eigen::Vector2d pixel_ray(const PinholeCamera& c, int u, int v) {
  if (c.lens) return c.lens->ray(u, v);
  return {(u - c.cx) / c.fx, (v - c.cy) / c.fy};
}

Eigen::Isometry3d look_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix() *
               Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.3, -0.2, 0.0);
  return T;
}

// A slanted plane 6 m ahead of the camera: z_world = 6 + 0.3 x (in the camera's start frame).
MeshWorld slanted_world() {
  MeshWorld w;
  w.textures.push_back(smooth_texture(256));
  const Eigen::Vector3f a = Eigen::Vector3f(1.f, 0.f, 0.3f) * 4.f;
  const Eigen::Vector3f b = Eigen::Vector3f(0.f, 1.f, 0.f) * 4.f;
  w.meshes.push_back(plane({0.f, 0.f, 6.f}, a, b, 4.f));
  return w;
}

class MeshRendererLens : public ::testing::TestWithParam<Lens> {};

// Property: at every sampled pixel the renderer shows the world point on that pixel's ray (the
// lens table's, or the pinhole's): grey = texture value at its uv, depth = its camera z.
TEST_P(MeshRendererLens, EachPixelShowsTheWorldAlongItsTableRay) {
  OffscreenContext ctx;
  MeshRenderer renderer(ctx, slanted_world());
  const PinholeCamera cam = camera(GetParam());
  const Eigen::Isometry3d T_world_cam = look_pose();
  const CameraFrame f = renderer.render(cam, T_world_cam);
  ASSERT_EQ(f.grey.width, cam.width);
  ASSERT_EQ(f.depth.height, cam.height);
  const Eigen::Vector3d o(0, 0, 6), a = Eigen::Vector3d(1, 0, 0.3) * 4, b = Eigen::Vector3d(0, 1, 0) * 4;
  int checked = 0;
  double worst_grey = 0.0, worst_depth = 0.0;
  for (int v = 2; v < cam.height - 2; v += 9)
    for (int u = 2; u < cam.width - 2; u += 11) {
      // Camera ray (x, y, 1) meets the plane o + s a + t b: [d, -a, -b] (z, s, t) = o - c.
      const Eigen::Vector2d n = pixel_ray(cam, u, v);
      Eigen::Matrix3d A;
      A << T_world_cam.linear() * Eigen::Vector3d(n.x(), n.y(), 1.0), -a, -b;
      const Eigen::Vector3d zst = A.partialPivLu().solve(o - T_world_cam.translation());
      if (std::abs(zst.y()) > 1.0 || std::abs(zst.z()) > 1.0) continue;  // off the plane
      ++checked;
      worst_grey = std::max(worst_grey, std::abs(f.grey.at(u, v)[0] - smooth_value(zst.y(), zst.z())));
      worst_depth = std::max(worst_depth, std::abs(f.depth.at(u, v) - zst.x()));
    }
  EXPECT_GT(checked, 2000);
  EXPECT_LT(worst_grey, 4.0);   // quantization + bilinear/trilinear filtering of a smooth texture
  EXPECT_LT(worst_depth, 0.03);  // nearest sample of the source (<= 0.5 px off) on a slanted plane
}

INSTANTIATE_TEST_SUITE_P(Lenses, MeshRendererLens,
                         ::testing::Values(Lens::kNone, Lens::kBarrel, Lens::kPincushion));

// The same camera with two lens tables: the images differ where the tables do, so the
// renderer does not reuse one lens's remap for the other.
TEST(MeshRenderer, ADifferentLensTableGivesADifferentImage) {
  OffscreenContext ctx;
  MeshRenderer renderer(ctx, slanted_world());
  const CameraFrame barrel = renderer.render(camera(Lens::kBarrel), look_pose());
  const CameraFrame pincushion = renderer.render(camera(Lens::kPincushion), look_pose());
  const CameraFrame barrel_again = renderer.render(camera(Lens::kBarrel), look_pose());  // new table
  EXPECT_NE(barrel.grey.pixels, pincushion.grey.pixels);
  EXPECT_EQ(barrel.grey.pixels, barrel_again.grey.pixels);
}

TEST(MeshRenderer, PinholeDepthIsExactMetricZ) {
  OffscreenContext ctx;
  MeshRenderer renderer(ctx, slanted_world());
  const PinholeCamera cam = camera(Lens::kNone);
  const CameraFrame f = renderer.render(cam, Eigen::Isometry3d::Identity());
  // The ray through pixel (u, v) hits z = 6 + 0.3 x at z = 6 / (1 - 0.3 (u - cx) / fx).
  double worst = 0.0;
  for (int v = 0; v < cam.height; v += 7)
    for (int u = 0; u < cam.width; u += 7) {
      const double z = 6.0 / (1.0 - 0.3 * (u - cam.cx) / cam.fx);
      worst = std::max(worst, std::abs(f.depth.at(u, v) - z));
    }
  EXPECT_LT(worst, 1e-3);
}

TEST(MeshRenderer, BackgroundIsZeroAndPosesAreReusedDeterministically) {
  OffscreenContext ctx;
  MeshRenderer renderer(ctx, slanted_world());
  const PinholeCamera cam = camera(Lens::kBarrel);
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const CameraFrame empty = renderer.render(cam, away);  // looking away from the plane
  for (std::size_t i = 0; i < empty.depth.depth_m.size(); i += 97) {
    ASSERT_EQ(empty.depth.depth_m[i], 0.0f);
    ASSERT_EQ(empty.grey.pixels[i], 0);
  }
  const CameraFrame a = renderer.render(cam, look_pose());
  renderer.render(camera(Lens::kPincushion), look_pose());
  const CameraFrame b = renderer.render(cam, look_pose());
  EXPECT_EQ(a.grey.pixels, b.grey.pixels);
  EXPECT_EQ(a.depth.depth_m, b.depth.depth_m);
}

// Oracle: render_grey is render().grey without the depth work, pixel for pixel, for every
// lens model, also when the scratch buffer is reused across models and sizes.
TEST(MeshRenderer, GreyOnlyRenderEqualsTheGreyOfTheFullRender) {
  OffscreenContext ctx;
  MeshRenderer renderer(ctx, slanted_world());
  Image grey;
  for (int round = 0; round < 2; ++round)
    for (Lens lens : {Lens::kBarrel, Lens::kNone, Lens::kPincushion}) {
      PinholeCamera cam = camera(lens);
      if (round == 1) {
        cam.width = 640, cam.height = 480, cam.cx = 319.5, cam.cy = 239.5;
        if (cam.lens) cam.lens = testing::warped_lens(cam, lens == Lens::kBarrel ? 0.12 : -0.06);
      }
      const CameraFrame full = renderer.render(cam, look_pose());
      renderer.render_grey(cam, look_pose(), grey);
      ASSERT_EQ(grey.width, cam.width);
      ASSERT_EQ(grey.height, cam.height);
      ASSERT_EQ(grey.channels, 1);
      EXPECT_EQ(grey.pixels, full.grey.pixels) << "lens " << static_cast<int>(lens) << " round " << round;
      EXPECT_GT(*std::max_element(grey.pixels.begin(), grey.pixels.end()), 100);  // not blank
    }
}

TEST(MeshRenderer, RejectsBadWorldsAndCameras) {
  OffscreenContext ctx;
  MeshWorld w = slanted_world();
  w.meshes[0].indices.push_back(99);
  w.meshes[0].indices.push_back(0);
  w.meshes[0].indices.push_back(1);
  EXPECT_THROW(MeshRenderer(ctx, w), RenderError);
  w = slanted_world();
  w.meshes[0].texture = 3;
  EXPECT_THROW(MeshRenderer(ctx, w), RenderError);
  MeshRenderer ok(ctx, slanted_world());
  PinholeCamera cam = camera(Lens::kNone);
  cam.near_m = -1.0;
  EXPECT_THROW(ok.render(cam, Eigen::Isometry3d::Identity()), RenderError);
  cam = camera(Lens::kBarrel);
  cam.width = 640;  // the table is 720 x 540
  EXPECT_THROW(ok.render(cam, Eigen::Isometry3d::Identity()), RenderError);
}

}  // namespace
}  // namespace emvlio::render
