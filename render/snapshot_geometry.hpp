#pragma once
// The CPU half of a snapshot (no GL): display-budget decimation, colours, and the overlay
// geometry (grid, trajectories, frusta, pose marker) as screen-space-wide triangles in clip
// coordinates. Lines are built here rather than with glLineWidth because wide lines do not
// exist in the core profile; building them in clip space keeps their width in pixels exact.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "render/colormap.hpp"
#include "render/scene.hpp"
#include "render/view_camera.hpp"

namespace emvlio::render {

struct PointVertex {  // 16 bytes, uploaded as is
  float x, y, z;      // relative to the snapshot's local origin (float precision far from 0)
  Rgba color;
};

struct LineVertex {  // 20 bytes
  float clip[4];
  Rgba color;
};

// Indices of at most `budget` points, evenly strided (deterministic).
std::vector<std::size_t> decimate_stride(std::size_t n, std::size_t budget);

// Points relative to `origin`, decimated to the budget, coloured by height (or as given).
std::vector<PointVertex> build_point_vertices(const Scene& scene, const RenderParams& params,
                                              const Eigen::Vector3d& origin,
                                              HeightRange& range_out);

class LineBuilder {
 public:
  LineBuilder(const Eigen::Matrix4d& clip_from_world, int width, int height);

  // A polyline `width_px` wide with square joins.
  void polyline(const std::vector<Eigen::Vector3d>& points, double width_px, Rgba color);
  void segment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double width_px, Rgba color);
  void triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                Rgba color);

  std::vector<LineVertex>& vertices() { return vertices_; }

 private:
  void join(const Eigen::Vector4d& c, double width_px, Rgba color);
  void emit(const Eigen::Vector4d& c, Rgba color);

  Eigen::Matrix4d clip_from_world_;
  Eigen::Vector2d half_size_;
  std::vector<LineVertex> vertices_;
};

// The ground grid at height z (1-2-5 spacing, about `cells` cells across the bounds).
void add_grid(LineBuilder& lines, const Bounds& bounds, double z, double cells);
// A camera frustum (pyramid) of depth `size` at T_world_cam.
void add_frustum(LineBuilder& lines, const Eigen::Isometry3d& T_world_cam, double size);
// An arrow in the body's x-y plane, `length` long, at T_world_imu.
void add_pose_marker(LineBuilder& lines, const Eigen::Isometry3d& T_world_imu, double length);

}  // namespace emvlio::render
