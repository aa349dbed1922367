#pragma once
// The camera a View describes for a given scene: auto-fitting to the scene bounds (top,
// orbit) or following the current pose. Pure maths (Eigen), shared by the GL renderer, the
// CPU overlays and the tests.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/scene.hpp"

namespace emvlio::render {

struct Bounds {
  Eigen::Vector3d min{0.0, 0.0, 0.0};
  Eigen::Vector3d max{0.0, 0.0, 0.0};
  bool valid = false;
  void extend(const Eigen::Vector3d& p);
  Eigen::Vector3d center() const { return 0.5 * (min + max); }
  double radius() const { return 0.5 * (max - min).norm(); }
};

// Bounds of the map points, both trajectories and the current pose (finite values only).
Bounds scene_bounds(const Scene& scene);
// The bounds an auto-fitted view frames: scene_bounds() when fraction >= 1, else the centred
// `fraction` quantiles of the map points per axis, widened by `margin` x their size on each
// side (clipped to the points' extent), extended by trajectories and pose.
Bounds fit_bounds(const Scene& scene, double fraction, double margin = 0.0);

struct ViewCamera {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();        // eye from world (GL: -z ahead)
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();  // clip from eye
  Eigen::Matrix4d clip_from_world() const { return projection * view; }
  bool orthographic = false;
  double meters_per_pixel = 0.0;  // top view only (for the scale bar)
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
};

// Fits all of `bounds` inside the image with a 4 % margin (top, orbit); follow looks at
// `follow_pose` (T_world_imu) from behind. Throws RenderError on an invalid view.
ViewCamera make_view_camera(const Bounds& bounds, const View& view,
                            const Eigen::Isometry3d& follow_pose);

// Pixel coordinates (x right, y down, centre of top-left pixel = (0.5, 0.5)) and NDC depth of
// a world point; returns false behind the eye.
bool world_to_pixel(const ViewCamera& cam, int width, int height, const Eigen::Vector3d& p_world,
                    Eigen::Vector2d& pixel, double& ndc_depth);

}  // namespace emvlio::render
