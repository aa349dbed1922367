#include "render/feature_overlay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "render/colormap.hpp"
#include "render/scene.hpp"

namespace emvlio::render {

namespace {

void put(Image& img, int x, int y, Rgba c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  std::uint8_t* p = img.at(x, y);
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

// Midpoint circle: the ring of integer pixels at `r` around (cx, cy).
void ring(Image& img, int cx, int cy, int r, Rgba c) {
  for (int x = r, y = 0, err = 1 - r; x >= y; ++y) {
    for (const auto& [ox, oy] : {std::pair{x, y}, {y, x}, {-y, x}, {-x, y}, {-x, -y}, {-y, -x}, {y, -x}, {x, -y}})
      put(img, cx + ox, cy + oy, c);
    if (err < 0) {
      err += 2 * y + 3;
    } else {
      --x;
      err += 2 * (y - x) + 3;
    }
  }
}

void disc(Image& img, int cx, int cy, int r, Rgba c) {
  for (int y = -r; y <= r; ++y)
    for (int x = -r; x <= r; ++x)
      if (x * x + y * y <= r * r) put(img, cx + x, cy + y, c);
}

// A straight line by steps of at most one pixel along its longer axis.
void line(Image& img, double x0, double y0, double x1, double y1, Rgba c) {
  const int steps = static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0))));
  for (int k = 0; k <= steps; ++k) {
    const double t = steps == 0 ? 0.0 : static_cast<double>(k) / steps;
    put(img, static_cast<int>(std::lround(x0 + t * (x1 - x0))), static_cast<int>(std::lround(y0 + t * (y1 - y0))), c);
  }
}

}  // namespace

Image draw_features(const std::vector<std::uint8_t>& grey, int width, int height,
                    const std::vector<DrawnFeature>& features, const FeatureOverlayParams& params) {
  if (width <= 0 || height <= 0 || grey.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("draw_features: the grey image must hold width x height pixels");
  Image img(width, height, 3);
  for (std::size_t i = 0; i < grey.size(); ++i) std::fill_n(img.pixels.data() + 3 * i, 3, grey[i]);
  for (const auto& f : features) {
    if (!std::isfinite(f.x) || !std::isfinite(f.y) || !std::isfinite(f.dx) || !std::isfinite(f.dy)) continue;
    const double t = std::clamp((f.track_length - 1.0) / std::max(1, params.long_track_frames - 1), 0.0, 1.0);
    const Rgba c = colormap(Colormap::kTurbo, t);
    const int cx = static_cast<int>(std::lround(f.x)), cy = static_cast<int>(std::lround(f.y));
    if (std::hypot(f.dx, f.dy) * params.tail_scale >= 1.0)  // no tail, not a dot, for a feature at rest
      line(img, f.x, f.y, f.x - params.tail_scale * f.dx, f.y - params.tail_scale * f.dy, c);
    ring(img, cx, cy, params.radius_px, c);
    if (f.has_depth) disc(img, cx, cy, std::max(1, params.radius_px / 2), c);
  }
  return img;
}

}  // namespace emvlio::render
