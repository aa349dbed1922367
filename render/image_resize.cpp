#include "render/image_resize.hpp"

#include <algorithm>
#include <vector>

namespace emvlio::render {

namespace {

// For each output index, the [begin, end) of input indices its footprint covers (at least one).
std::vector<std::pair<int, int>> footprints(int in, int out) {
  std::vector<std::pair<int, int>> spans(static_cast<std::size_t>(out));
  for (int o = 0; o < out; ++o) {
    const int begin = static_cast<int>(static_cast<long long>(o) * in / out);
    const int end = static_cast<int>(static_cast<long long>(o + 1) * in / out);
    spans[static_cast<std::size_t>(o)] = {std::min(begin, in - 1), std::max(end, begin + 1)};
  }
  return spans;
}

}  // namespace

Image resize_image(const Image& image, int width, int height) {
  if (image.empty() || width <= 0 || height <= 0)
    throw RenderError("resize_image: need a non-empty image and a positive size");
  if (width == image.width && height == image.height) return image;
  const auto xs = footprints(image.width, width), ys = footprints(image.height, height);
  Image out(width, height, image.channels);
  std::vector<unsigned> sum(static_cast<std::size_t>(image.channels));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const auto [x0, x1] = xs[static_cast<std::size_t>(x)];
      const auto [y0, y1] = ys[static_cast<std::size_t>(y)];
      std::fill(sum.begin(), sum.end(), 0u);
      for (int v = y0; v < std::min(y1, image.height); ++v)
        for (int u = x0; u < std::min(x1, image.width); ++u)
          for (int c = 0; c < image.channels; ++c) sum[static_cast<std::size_t>(c)] += image.at(u, v)[c];
      const unsigned n = static_cast<unsigned>((std::min(y1, image.height) - y0) * (std::min(x1, image.width) - x0));
      for (int c = 0; c < image.channels; ++c)
        out.at(x, y)[c] = static_cast<std::uint8_t>((sum[static_cast<std::size_t>(c)] + n / 2) / n);
    }
  return out;
}

}  // namespace emvlio::render
