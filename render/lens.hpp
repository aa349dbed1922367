#pragma once
// A camera's lens as data. render/ knows no distortion model: whoever owns the camera model
// (the simulator, with estimator/vision's) says, per pixel, which ray that pixel sees, and
// MeshRenderer renders a covering pinhole image and resamples it at those rays.
#include <cstddef>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace emvlio::render {

struct LensTable {
  int width = 0;   // the image's size; the table has (width + 2) x (height + 2) entries:
  int height = 0;  // every pixel centre and a one-pixel frame around the image
  // Undistorted normalized coordinates (x/z, y/z) of the ray through pixel centre (u, v),
  // u in [-1, width], v in [-1, height], row-major from (-1, -1); NaN where the pixel sees no
  // ray in front of the camera. The frame bounds where the border pixels' bilinear taps fall.
  std::vector<Eigen::Vector2d> rays;

  const Eigen::Vector2d& ray(int u, int v) const {
    return rays[static_cast<std::size_t>(v + 1) * static_cast<std::size_t>(width + 2) +
                static_cast<std::size_t>(u + 1)];
  }
};

// The table of a width x height image from a per-pixel function (u, v) -> normalized ray,
// std::nullopt where there is none. Pixels are visited row by row, each once.
using PixelRay = std::function<std::optional<Eigen::Vector2d>(double u, double v)>;
LensTable make_lens_table(int width, int height, const PixelRay& ray);

// Same size and bit-identical rays (NaN entries compare equal to themselves).
bool same_lens_table(const LensTable& a, const LensTable& b);

}  // namespace emvlio::render
