#include "render/lens_remap.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace emvlio::render {

namespace {

// Bilinear grey at the tap whose top-left sample is p[0] (top-right p[1]) and whose lower
// row starts at p[below]. One definition for both remaps, so they give the same pixels.
// Rounds half up like std::lround for v >= 0 (the sum is exact in double), without its call.
inline std::uint8_t bilinear_grey(const std::uint8_t* p, std::ptrdiff_t below, float wx, float wy) {
  const float top = p[0] + wx * (p[1] - p[0]);
  const float bottom = p[below] + wx * (p[below + 1] - p[below]);
  const float v = top + wy * (bottom - top);
  return static_cast<std::uint8_t>(static_cast<int>(static_cast<double>(v) + 0.5));
}

bool has_ray(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

bool same_lens(const std::shared_ptr<const LensTable>& a, const std::shared_ptr<const LensTable>& b) {
  return a == b || (a && b && same_lens_table(*a, *b));
}

}  // namespace

bool same_camera(const PinholeCamera& a, const PinholeCamera& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && same_lens(a.lens, b.lens) &&
         a.near_m == b.near_m && a.far_m == b.far_m;
}

LensRemap make_lens_remap(const PinholeCamera& cam, int max_side) {
  if (!cam.lens || cam.lens->width != cam.width || cam.lens->height != cam.height ||
      cam.lens->rays.size() != static_cast<std::size_t>(cam.width + 2) * (cam.height + 2))
    throw RenderError("camera: the lens table does not match the image size");
  // Bounds of the rays over the image and its one-pixel frame (for the bilinear taps).
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  std::size_t failed = 0;
  for (const Eigen::Vector2d& p : cam.lens->rays) {
    if (!has_ray(p)) {
      ++failed;
      continue;
    }
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (failed > 0 || !(hi.x() > lo.x() && hi.y() > lo.y()))
    throw RenderError("camera lens: " + std::to_string(failed) +
                      " pixels have no ray in front of the camera (field of view near or "
                      "beyond 180 deg, or distortion not invertible there)");

  LensRemap remap;
  PinholeCamera& s = remap.source;
  s = cam;
  s.lens = nullptr;
  // Same focal length as the camera (the centre keeps its sampling density) unless the
  // covering image would exceed max_side.
  const double need_w = (hi.x() - lo.x()) * cam.fx + 4.0, need_h = (hi.y() - lo.y()) * cam.fy + 4.0;
  const double scale = std::min(1.0, max_side / std::max(need_w, need_h));
  if (scale < 0.25)
    throw RenderError("camera lens: field of view too wide for a pinhole render (" +
                      std::to_string(static_cast<int>(need_w)) + " px needed)");
  s.fx = cam.fx * scale;
  s.fy = cam.fy * scale;
  s.width = std::min(max_side, static_cast<int>(std::ceil(need_w * scale)));
  s.height = std::min(max_side, static_cast<int>(std::ceil(need_h * scale)));
  s.cx = -lo.x() * s.fx + 2.0;
  s.cy = -lo.y() * s.fy + 2.0;

  remap.taps.resize(static_cast<std::size_t>(cam.width) * cam.height);
  remap.base_bottom_up.assign(remap.taps.size(), -1);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      LensRemap::Tap& tap = remap.taps[static_cast<std::size_t>(v) * cam.width + u];
      const Eigen::Vector2d& p = cam.lens->ray(u, v);
      const double su = s.fx * p.x() + s.cx, sv = s.fy * p.y() + s.cy;
      const int x0 = static_cast<int>(std::floor(su)), y0 = static_cast<int>(std::floor(sv));
      if (x0 < 0 || y0 < 0 || x0 + 1 >= s.width || y0 + 1 >= s.height) continue;
      tap.base = y0 * s.width + x0;
      remap.base_bottom_up[static_cast<std::size_t>(v) * cam.width + u] = (s.height - 1 - y0) * s.width + x0;
      tap.wx = static_cast<float>(su - x0);
      tap.wy = static_cast<float>(sv - y0);
      tap.nearest = static_cast<int>(std::lround(sv)) * s.width + static_cast<int>(std::lround(su));
    }
  return remap;
}

CameraFrame apply_lens_remap(const LensRemap& remap, const PinholeCamera& cam,
                             const CameraFrame& src) {
  CameraFrame out;
  out.grey = Image(cam.width, cam.height, 1);
  out.depth.width = cam.width;
  out.depth.height = cam.height;
  out.depth.depth_m.assign(static_cast<std::size_t>(cam.width) * cam.height, 0.0f);
  const std::uint8_t* g = src.grey.pixels.data();
  const int sw = src.grey.width;
  for (std::size_t i = 0; i < remap.taps.size(); ++i) {
    const LensRemap::Tap& t = remap.taps[i];
    if (t.base < 0) continue;
    out.grey.pixels[i] = bilinear_grey(g + t.base, sw, t.wx, t.wy);
    out.depth.depth_m[i] = src.depth.depth_m[static_cast<std::size_t>(t.nearest)];
  }
  return out;
}

void apply_lens_remap_grey_bottom_up(const LensRemap& remap, const PinholeCamera& cam,
                                     const std::uint8_t* src, Image& out) {
  out.width = cam.width;
  out.height = cam.height;
  out.channels = 1;
  out.pixels.resize(remap.taps.size());  // every pixel is written below
  const std::ptrdiff_t below = -static_cast<std::ptrdiff_t>(remap.source.width);
  for (std::size_t i = 0; i < remap.taps.size(); ++i) {
    const LensRemap::Tap& t = remap.taps[i];
    const std::int32_t base = remap.base_bottom_up[i];
    out.pixels[i] = base < 0 ? std::uint8_t{0} : bilinear_grey(src + base, below, t.wx, t.wy);
  }
}

}  // namespace emvlio::render
