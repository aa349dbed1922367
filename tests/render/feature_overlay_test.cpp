// The feature overlay: the grey image comes through unchanged away from the features; each
// feature's ring lies at its radius (and nowhere else), coloured by track length through the
// turbo map; a LiDAR depth fills the centre; a bad image size throws.
#include <gtest/gtest.h>

#include <cmath>

#include "render/colormap.hpp"
#include "render/feature_overlay.hpp"

namespace emvlio::render {
namespace {

bool is(const Image& img, int x, int y, Rgba c) {
  const std::uint8_t* p = img.at(x, y);
  return p[0] == c.r && p[1] == c.g && p[2] == c.b;
}

TEST(FeatureOverlay, RingsAtTheirRadiusColouredByTrackLengthDepthFilled) {
  const int w = 64, h = 48;
  std::vector<std::uint8_t> grey(static_cast<std::size_t>(w * h));
  for (int i = 0; i < w * h; ++i) grey[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i % 200);
  FeatureOverlayParams params;  // radius 4, 30 frames to red
  const std::vector<DrawnFeature> features = {{16, 16, 0, 0, 1, false}, {44, 30, 0, 0, 30, true}};
  const Image img = draw_features(grey, w, h, features, params);
  ASSERT_EQ(img.channels, 3);
  const Rgba young = colormap(Colormap::kTurbo, 0.0), old = colormap(Colormap::kTurbo, 1.0);
  int ring_pixels = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double r1 = std::hypot(x - 16, y - 16), r2 = std::hypot(x - 44, y - 30);
      const std::uint8_t g = grey[static_cast<std::size_t>(y * w + x)];
      const bool untouched = img.at(x, y)[0] == g && img.at(x, y)[1] == g && img.at(x, y)[2] == g;
      if (r1 < 6.0 && !untouched) {  // a pixel of the young feature: on its ring only
        EXPECT_NEAR(r1, 4.0, 0.8) << x << "," << y;
        EXPECT_TRUE(is(img, x, y, young)) << x << "," << y;
        ++ring_pixels;
      }
      if (r2 <= 2.0) EXPECT_TRUE(is(img, x, y, old)) << x << "," << y;  // the depth disc
      if (r2 < 6.0 && !untouched) EXPECT_TRUE(r2 <= 2.0 || std::abs(r2 - 4.0) <= 0.8) << x << "," << y;
      if (r1 > 5.0 && r2 > 5.0) EXPECT_TRUE(untouched) << x << "," << y;
    }
  for (const auto& [dx, dy] : {std::pair{4, 0}, {-4, 0}, {0, 4}, {0, -4}}) {
    EXPECT_TRUE(is(img, 16 + dx, 16 + dy, young));
    EXPECT_TRUE(is(img, 44 + dx, 30 + dy, old));
  }
  EXPECT_GE(ring_pixels, 20);
  const std::uint8_t centre = grey[16 * w + 16];  // no depth: the centre stays the image's
  EXPECT_TRUE(is(img, 16, 16, Rgba{centre, centre, centre}));
}

TEST(FeatureOverlay, TheTailFollowsTheMotionBack) {
  const int w = 40, h = 40;
  const std::vector<std::uint8_t> grey(static_cast<std::size_t>(w * h), 0);
  const Image img = draw_features(grey, w, h, {{20, 20, 2, 0, 30, false}});  // moved 2 px right: tail 6 px left
  const Rgba c = colormap(Colormap::kTurbo, 1.0);
  for (int x = 14; x <= 20; ++x) EXPECT_TRUE(is(img, x, 20, c)) << x;
  EXPECT_FALSE(is(img, 21, 20, c));
  EXPECT_FALSE(is(img, 13, 20, c));
}

TEST(FeatureOverlay, AWrongImageSizeThrowsAndOffImageFeaturesAreClipped) {
  EXPECT_THROW(draw_features(std::vector<std::uint8_t>(10), 4, 4, {}), std::invalid_argument);
  const Image img = draw_features(std::vector<std::uint8_t>(16, 7), 4, 4, {{-50, 900, 0, 0, 5, true}, {NAN, 1, 0, 0, 1, false}});
  for (auto v : img.pixels) EXPECT_EQ(v, 7);
}

}  // namespace
}  // namespace emvlio::render
