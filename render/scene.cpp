#include "render/scene.hpp"

#include <cmath>
#include <string>

#include "render/image.hpp"

namespace emvlio::render {

namespace {
constexpr int kMaxSide = 4096;

void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw RenderError("view." + field + ": " + what);
}
}  // namespace

void validate(const View& v) {
  require(v.width >= 1 && v.width <= kMaxSide, "width",
          std::to_string(v.width) + " is outside [1, 4096]");
  require(v.height >= 1 && v.height <= kMaxSide, "height",
          std::to_string(v.height) + " is outside [1, 4096]");
  require(std::isfinite(v.point_size_px) && v.point_size_px >= 1.0 && v.point_size_px <= 64.0,
          "point_size_px", "must be in [1, 64]");
  require(std::isfinite(v.azimuth_rad), "azimuth_rad", "must be finite");
  require(std::isfinite(v.elevation_rad) && std::abs(v.elevation_rad) <= 1.5707963268,
          "elevation_rad", "must be in [-pi/2, pi/2]");
  require(std::isfinite(v.distance_m) && v.distance_m >= 0.0, "distance_m", "must be >= 0");
  require(std::isfinite(v.fov_y_rad) && v.fov_y_rad > 0.01 && v.fov_y_rad < 3.0, "fov_y_rad",
          "must be in (0.01, 3)");
  require(v.fit_fraction > 0.5 && v.fit_fraction <= 1.0, "fit_fraction", "must be in (0.5, 1]");
  require(v.fit_margin >= 0.0 && v.fit_margin <= 10.0, "fit_margin", "must be in [0, 10]");
  require(std::isfinite(v.follow_back_m) && std::isfinite(v.follow_up_m), "follow_back_m",
          "must be finite");
}

}  // namespace emvlio::render
