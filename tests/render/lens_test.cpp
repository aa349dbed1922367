// The lens as data: the table, and the remap MeshRenderer builds from it (no GL).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "render/lens_remap.hpp"
#include "tests/render/test_lens.hpp"

namespace emvlio::render {
namespace {

PinholeCamera camera(double strength) {
  PinholeCamera c;  // the simulator's 720 x 540
  c.fx = c.fy = 360.0;
  c.cx = 359.5;
  c.cy = 269.5;
  c.lens = testing::warped_lens(c, strength);
  return c;
}

TEST(LensTable, HoldsTheRayOfEveryPixelAndAOnePixelFrame) {
  const PinholeCamera cam = camera(0.1);
  const LensTable& t = *cam.lens;
  ASSERT_EQ(t.rays.size(), static_cast<std::size_t>(cam.width + 2) * (cam.height + 2));
  for (const auto& [u, v] : {std::pair{-1, -1}, {cam.width, -1}, {-1, cam.height},
                             {cam.width, cam.height}, {0, 0}, {100, 50}, {719, 539}}) {
    EXPECT_EQ(t.ray(u, v), testing::warped_ray(cam, 0.1, u, v)) << u << " " << v;
  }
  // No ray: NaN, and such tables still equal themselves.
  auto none = [](double u, double v) -> std::optional<Eigen::Vector2d> {
    if (u == 3 && v == 2) return std::nullopt;
    return Eigen::Vector2d(u, v);
  };
  const LensTable a = make_lens_table(8, 6, none), b = make_lens_table(8, 6, none);
  EXPECT_TRUE(std::isnan(a.ray(3, 2).x()));
  EXPECT_EQ(a.ray(4, 2), Eigen::Vector2d(4, 2));
  EXPECT_TRUE(same_lens_table(a, b));
  LensTable c = a;
  c.rays[17].x() = std::nextafter(c.rays[17].x(), 1e9);
  EXPECT_FALSE(same_lens_table(a, c));
  EXPECT_FALSE(same_lens_table(a, make_lens_table(6, 8, none)));
}

TEST(LensRemap, CamerasAreTheSameByLensContent) {
  const PinholeCamera a = camera(0.1);
  PinholeCamera b = camera(0.1);  // another table, same rays
  EXPECT_NE(a.lens, b.lens);
  EXPECT_TRUE(same_camera(a, b));
  b.lens = camera(0.11).lens;
  EXPECT_FALSE(same_camera(a, b));
  b.lens = nullptr;
  EXPECT_FALSE(same_camera(a, b));
  b = a;
  b.far_m = 100.0;
  EXPECT_FALSE(same_camera(a, b));
}

// Each output pixel's tap is where the rendered pinhole source sees that pixel's table ray,
// and the source covers every ray of the table including the frame.
TEST(LensRemap, TapsSampleTheSourceAtTheTableRays) {
  for (double strength : {0.0, 0.1, -0.05}) {
    const PinholeCamera cam = camera(strength);
    const LensRemap remap = make_lens_remap(cam, 4096);
    const PinholeCamera& s = remap.source;
    EXPECT_EQ(s.lens, nullptr);
    EXPECT_LE(s.width, 4096);
    double worst = 0.0;
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) {
        const LensRemap::Tap& tap = remap.taps[static_cast<std::size_t>(v) * cam.width + u];
        ASSERT_GE(tap.base, 0) << u << " " << v;
        const Eigen::Vector2d& ray = cam.lens->ray(u, v);
        const double su = s.fx * ray.x() + s.cx, sv = s.fy * ray.y() + s.cy;
        worst = std::max(worst, std::abs(tap.base % s.width + tap.wx - su));
        worst = std::max(worst, std::abs(tap.base / s.width + tap.wy - sv));
        EXPECT_EQ(tap.nearest, std::lround(sv) * s.width + std::lround(su));
        EXPECT_EQ(remap.base_bottom_up[static_cast<std::size_t>(v) * cam.width + u],
                  (s.height - 1 - tap.base / s.width) * s.width + tap.base % s.width);
      }
    EXPECT_LT(worst, 1e-4) << strength;  // float weights
    for (const Eigen::Vector2d& ray : cam.lens->rays) {
      EXPECT_GE(s.fx * ray.x() + s.cx, 0.0);
      EXPECT_LT(s.fx * ray.x() + s.cx, s.width - 1.0);
      EXPECT_GE(s.fy * ray.y() + s.cy, 0.0);
      EXPECT_LT(s.fy * ray.y() + s.cy, s.height - 1.0);
    }
  }
}

TEST(LensRemap, RejectsMissingRaysWrongSizesAndFieldsOfViewNoPinholeCanCover) {
  PinholeCamera cam = camera(0.1);
  LensTable holed = *cam.lens;
  holed.rays[1234] = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  cam.lens = std::make_shared<const LensTable>(holed);
  EXPECT_THROW(make_lens_remap(cam, 4096), RenderError);
  cam = camera(0.1);
  cam.width = 640;
  EXPECT_THROW(make_lens_remap(cam, 4096), RenderError);
  cam = camera(0.0);
  cam.lens = std::make_shared<const LensTable>(make_lens_table(
      cam.width, cam.height, [&cam](double u, double v) -> std::optional<Eigen::Vector2d> {
        return testing::warped_ray(cam, 0.0, u, v) * 60.0;  // ~175 deg across
      }));
  EXPECT_THROW(make_lens_remap(cam, 4096), RenderError);
}

}  // namespace
}  // namespace emvlio::render
