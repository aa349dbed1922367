// JPEG round trips (sizes, channels, error bounded by the quality) and the box-filter resize
// against a brute-force mean over each output pixel's footprint.
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include "render/image_resize.hpp"
#include "render/jpeg.hpp"

namespace emvlio::render {
namespace {

// A ramp without edges (values stay below 256 for w, h < 80): JPEG's best case.
Image smooth_image(int w, int h, int channels) {
  Image img(w, h, channels);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) img.at(x, y)[c] = static_cast<std::uint8_t>((x * 3 + y * 2 + 40 * c) / 2 + 40);
  return img;
}

double mean_abs_difference(const Image& a, const Image& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) sum += std::abs(a.pixels[i] - b.pixels[i]);
  return sum / static_cast<double>(a.pixels.size());
}

TEST(Jpeg, RoundTripsGreyAndRgbWithinTheQualitysError) {
  for (int channels : {1, 3}) {
    const Image img = smooth_image(75, 41, channels);
    const auto bytes = encode_jpeg(img, 90);
    EXPECT_EQ(bytes[0], 0xFF);
    EXPECT_EQ(bytes[1], 0xD8);
    const Image back = decode_jpeg(bytes);
    ASSERT_EQ(back.width, 75);
    ASSERT_EQ(back.height, 41);
    ASSERT_EQ(back.channels, channels);
    EXPECT_LT(mean_abs_difference(img, back), 3.0) << channels;
    EXPECT_EQ(encode_jpeg(img, 90), bytes) << "encoding must be deterministic";
  }
}

TEST(Jpeg, DropsAlphaAndRefusesBadInput) {
  const Image rgba = smooth_image(16, 16, 4);
  EXPECT_EQ(decode_jpeg(encode_jpeg(rgba)).channels, 3);
  EXPECT_THROW(encode_jpeg(Image{}), RenderError);
  EXPECT_THROW(encode_jpeg(smooth_image(4, 4, 3), 0), RenderError);
  EXPECT_THROW(decode_jpeg({0x00, 0x01, 0x02}), RenderError);
  auto bytes = encode_jpeg(smooth_image(32, 32, 3));
  bytes.resize(bytes.size() / 3);
  try {
    decode_jpeg(bytes);  // truncated: libjpeg pads with an EOI, or it fails; never crashes
  } catch (const RenderError&) {
  }
}

TEST(ImageResize, EachPixelIsTheMeanOfItsFootprint) {
  std::mt19937 rng(5);
  Image img(37, 23, 3);
  for (auto& p : img.pixels) p = static_cast<std::uint8_t>(rng() % 256);
  const Image out = resize_image(img, 10, 6);
  ASSERT_EQ(out.width, 10);
  ASSERT_EQ(out.height, 6);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 10; ++x)
      for (int c = 0; c < 3; ++c) {
        double sum = 0.0;
        int n = 0;
        for (int v = y * 23 / 6; v < (y + 1) * 23 / 6; ++v)
          for (int u = x * 37 / 10; u < (x + 1) * 37 / 10; ++u, ++n) sum += img.at(u, v)[c];
        EXPECT_NEAR(out.at(x, y)[c], sum / n, 0.5 + 1e-9) << x << "," << y;
      }
  const Image up = resize_image(img, 74, 46);  // upscaling repeats pixels
  EXPECT_EQ(up.at(3, 5)[1], img.at(1, 2)[1]);
  EXPECT_THROW(resize_image(img, 0, 5), RenderError);
}

}  // namespace
}  // namespace emvlio::render
