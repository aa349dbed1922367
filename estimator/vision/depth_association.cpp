#include "estimator/vision/depth_association.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace emvlio::vision {

void LidarPointWindow::add(const std::vector<Eigen::Vector3f>& world_points) {
  const std::size_t share =
      static_cast<std::size_t>(params_.max_window_points / std::max(1, params_.window_scans));
  const std::size_t stride = std::max<std::size_t>(1, (world_points.size() + share - 1) / std::max<std::size_t>(share, 1));
  std::vector<Eigen::Vector3f> kept;
  kept.reserve(world_points.size() / stride + 1);
  for (std::size_t i = 0; i < world_points.size(); i += stride) kept.push_back(world_points[i]);
  scans_.push_back(std::move(kept));
  while (static_cast<int>(scans_.size()) > params_.window_scans) scans_.pop_front();
}

std::size_t LidarPointWindow::size() const {
  std::size_t n = 0;
  for (const auto& s : scans_) n += s.size();
  return n;
}

// The ray x = s * bearing meets the plane n.(x - a) = 0 at s = n.a / n.bearing.
double plane_depth(const Eigen::Vector3d& bearing, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   const Eigen::Vector3d& c, const DepthAssociationParams& p) {
  const double ra = a.norm(), rb = b.norm(), rc = c.norm();
  const double lo = std::min({ra, rb, rc}), hi = std::max({ra, rb, rc});
  if (hi - lo > p.max_range_spread_m) return 0.0;  // the neighbours straddle an edge
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double nn = n.norm();
  if (!(nn > 0.0)) return 0.0;
  const double along = n.dot(bearing);
  if (std::abs(along) < p.min_incidence_cos * nn) return 0.0;  // plane seen edge-on
  const double s = n.dot(a) / along;
  // The intersection must stay near the triangle: far outside it is extrapolation.
  if (!(s >= p.min_depth_m) || s > p.max_depth_m || s < lo - p.max_range_spread_m ||
      s > hi + p.max_range_spread_m)
    return 0.0;
  return s;
}

namespace {

struct SeenPoint {
  Eigen::Vector3d p_cam = Eigen::Vector3d::Zero();
  double range = std::numeric_limits<double>::infinity();  // inf: empty cell
};

// A z-buffer of cells over the image: the nearest LiDAR point per cell. Points of a surface
// hidden behind a nearer one in the same cell are dropped, so a feature on a pole does not
// take the wall behind it.
class CellGrid {
 public:
  CellGrid(const CameraModel& cam, double cell_px)
      : cell_(cell_px),
        cols_(static_cast<int>(std::ceil(cam.width() / cell_px))),
        rows_(static_cast<int>(std::ceil(cam.height() / cell_px))),
        cells_(static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_)) {}

  void offer(const Eigen::Vector2d& px, const Eigen::Vector3d& p_cam, double range) {
    SeenPoint& s = cells_[index(cell_of(px.x()), cell_of(px.y()))];
    if (range < s.range) s = {p_cam, range};
  }
  int cell_of(double px) const { return static_cast<int>(std::floor(px / cell_)); }
  int cols() const { return cols_; }
  int rows() const { return rows_; }
  const SeenPoint& at(int cx, int cy) const { return cells_[index(cx, cy)]; }

 private:
  std::size_t index(int cx, int cy) const {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(cx);
  }
  double cell_;
  int cols_, rows_;
  std::vector<SeenPoint> cells_;
};

CellGrid project_window(const LidarPointWindow& window, const CameraModel& cam,
                        const Eigen::Isometry3d& T_world_cam, const DepthAssociationParams& p) {
  CellGrid grid(cam, p.cell_px);
  const Eigen::Isometry3d T_cam_world = T_world_cam.inverse();
  const double w = cam.width(), h = cam.height();  // cells cover [0, w) x [0, h)
  window.for_each([&](const Eigen::Vector3f& pw) {
    const Eigen::Vector3d q = T_cam_world * pw.cast<double>();
    if (q.z() <= 1e-3) return;
    const double r = q.norm();
    if (r < p.min_depth_m || r > p.max_depth_m) return;
    const ProjectResult px = cam.project(q);
    if (!px.valid || !(px.pixel.x() >= 0.0) || !(px.pixel.y() >= 0.0) || px.pixel.x() >= w || px.pixel.y() >= h)
      return;
    grid.offer(px.pixel, q, r);
  });
  return grid;
}

struct Candidate {
  double cos_angle;
  Eigen::Vector3d p;
};

// The cells' points within the angle, nearest to the ray first (ties: scan order of cells).
std::vector<Candidate> neighbours(const CellGrid& grid, const Feature& f, int radius, double min_cos) {
  std::vector<Candidate> out;
  const int cx = grid.cell_of(f.pixel.x()), cy = grid.cell_of(f.pixel.y());
  for (int y = std::max(0, cy - radius); y <= std::min(grid.rows() - 1, cy + radius); ++y)
    for (int x = std::max(0, cx - radius); x <= std::min(grid.cols() - 1, cx + radius); ++x) {
      const SeenPoint& s = grid.at(x, y);
      if (!std::isfinite(s.range)) continue;
      const double c = s.p_cam.dot(f.bearing) / s.range;
      if (c >= min_cos) out.push_back({c, s.p_cam});
    }
  std::stable_sort(out.begin(), out.end(),
                   [](const Candidate& a, const Candidate& b) { return a.cos_angle > b.cos_angle; });
  return out;
}

// The two nearest neighbours and the nearest one that is not on their line (LiDAR points
// come in rings, so the three nearest are often collinear: no plane).
double depth_from(const std::vector<Candidate>& c, const Feature& f, const DepthAssociationParams& p) {
  if (c.size() < 3) return 0.0;
  const Eigen::Vector3d& a = c[0].p;
  const Eigen::Vector3d& b = c[1].p;
  constexpr double kMinSine = 0.17;  // ~10 deg between the triangle's sides at a
  for (std::size_t k = 2; k < c.size(); ++k) {
    const Eigen::Vector3d ab = b - a, ak = c[k].p - a;
    if (ab.cross(ak).norm() >= kMinSine * ab.norm() * ak.norm())
      return plane_depth(f.bearing, a, b, c[k].p, p);
  }
  return 0.0;
}

}  // namespace

std::size_t associate_depth(const LidarPointWindow& window, const CameraModel& camera,
                            const Eigen::Isometry3d& T_world_cam,
                            const DepthAssociationParams& params, std::vector<Feature>& features) {
  for (Feature& f : features) f.depth_m = 0.0;
  if (!params.enabled || window.empty() || features.empty()) return 0;
  const CellGrid grid = project_window(window, camera, T_world_cam, params);
  // Cells to search: the angle at the larger focal length, in cells, plus the cell itself.
  const double px = params.max_neighbour_angle_rad * std::max(camera.fx(), camera.fy());
  const int radius = static_cast<int>(std::ceil(px / params.cell_px)) + 1;
  const double min_cos = std::cos(params.max_neighbour_angle_rad);
  std::size_t with_depth = 0;
  for (Feature& f : features) {
    f.depth_m = depth_from(neighbours(grid, f, radius, min_cos), f, params);
    with_depth += f.depth_m > 0.0;
  }
  return with_depth;
}

}  // namespace emvlio::vision
