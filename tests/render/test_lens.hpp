#pragma once
// Lens tables for the render tests. render/ takes a lens as data, so its tests supply made-up
// tables (no camera model): a smooth warp that is different in x and y and not centred, so a
// remap that transposed, flipped or shifted the table would put points in the wrong place.
#include <memory>

#include "render/lens.hpp"
#include "render/mesh_renderer.hpp"

namespace emvlio::render::testing {

// The ray of pixel (u, v) of `cam`: its pinhole ray n, pushed outwards (as undistorting a
// barrel lens does) by `strength` and sheared.
inline Eigen::Vector2d warped_ray(const PinholeCamera& cam, double strength, double u, double v) {
  const Eigen::Vector2d n((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy);
  const double r2 = n.squaredNorm();
  return {n.x() * (1.0 + strength * r2) + 0.01, n.y() * (1.0 + 0.5 * strength * r2) - 0.02 * n.x()};
}

inline std::shared_ptr<const LensTable> warped_lens(const PinholeCamera& cam, double strength) {
  return std::make_shared<const LensTable>(make_lens_table(
      cam.width, cam.height, [&cam, strength](double u, double v) -> std::optional<Eigen::Vector2d> {
        return warped_ray(cam, strength, u, v);
      }));
}

}  // namespace emvlio::render::testing
