#include "render/lens.hpp"

#include <cstring>
#include <limits>

namespace emvlio::render {

LensTable make_lens_table(int width, int height, const PixelRay& ray) {
  LensTable t;
  t.width = width;
  t.height = height;
  const Eigen::Vector2d none = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  t.rays.reserve(static_cast<std::size_t>(width + 2) * static_cast<std::size_t>(height + 2));
  for (int v = -1; v <= height; ++v)
    for (int u = -1; u <= width; ++u) t.rays.push_back(ray(u, v).value_or(none));
  return t;
}

bool same_lens_table(const LensTable& a, const LensTable& b) {
  // Bitwise: a table is data handed in, and NaN (no ray) must equal itself.
  return a.width == b.width && a.height == b.height && a.rays.size() == b.rays.size() &&
         (a.rays.empty() || std::memcmp(a.rays.data(), b.rays.data(), a.rays.size() * sizeof(Eigen::Vector2d)) == 0);
}

}  // namespace emvlio::render
