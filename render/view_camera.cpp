#include "render/view_camera.hpp"

#include <algorithm>
#include <array>
#include <vector>
#include <cmath>

#include "render/image.hpp"

namespace emvlio::render {

namespace {

constexpr double kMargin = 1.04;   // fitted views leave 4 % around the bounds
constexpr double kMinHalfExtent = 0.5;  // m: a single point still gets a sensible view

Eigen::Matrix4d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                        const Eigen::Vector3d& up_hint) {
  const Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d up = up_hint;
  if (std::abs(f.dot(up)) > 0.999) up = Eigen::Vector3d::UnitY();  // looking straight down
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

// gluPerspective: eye -z ahead, depth [near, far] -> NDC [-1, 1].
Eigen::Matrix4d perspective(double fov_y, double aspect, double near, double far) {
  const double t = 1.0 / std::tan(0.5 * fov_y);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = -(far + near) / (far - near);
  p(2, 3) = -2.0 * far * near / (far - near);
  p(3, 2) = -1.0;
  return p;
}

Eigen::Matrix4d orthographic(double half_w, double half_h, double near, double far) {
  Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
  p(0, 0) = 1.0 / half_w;
  p(1, 1) = 1.0 / half_h;
  p(2, 2) = -2.0 / (far - near);
  p(2, 3) = -(far + near) / (far - near);
  return p;
}

ViewCamera top_camera(const Bounds& b, double aspect) {
  ViewCamera cam;
  cam.orthographic = true;
  const Eigen::Vector3d c = b.center();
  const double ex = std::max(kMinHalfExtent, 0.5 * (b.max.x() - b.min.x())) * kMargin;
  const double ey = std::max(kMinHalfExtent, 0.5 * (b.max.y() - b.min.y())) * kMargin;
  const double half_w = std::max(ex, ey * aspect);
  const double half_h = half_w / aspect;
  const double height = b.max.z() - b.min.z();
  cam.eye = Eigen::Vector3d(c.x(), c.y(), b.max.z() + 1.0);
  cam.target = Eigen::Vector3d(c.x(), c.y(), b.min.z());
  // Eye axes = world axes (x right, y = north up): the view is a pure translation.
  cam.view = Eigen::Matrix4d::Identity();
  cam.view.block<3, 1>(0, 3) = -cam.eye;
  cam.projection = orthographic(half_w, half_h, 0.5, height + 2.0);
  return cam;
}

// The smallest eye distance along `dir` from `target` that keeps the 8 bounding-box corners
// inside the frustum with the margin. For a corner q = p - target, eye-space depth is
// d - dir.q and the side condition |s.q| <= tan(half_fov_x) (d - dir.q) gives
// d >= |s.q| / tan(half_fov_x) + dir.q (same for u and the vertical fov). The frustum is
// convex, so the whole box (and every point in it) is inside once the corners are.
double fit_distance(const Bounds& b, const Eigen::Vector3d& target, const Eigen::Vector3d& dir,
                    double fov_y, double aspect) {
  const Eigen::Matrix4d view = look_at(target + dir, target, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d s = view.block<1, 3>(0, 0).transpose(), u = view.block<1, 3>(1, 0).transpose();
  const double tan_y = std::tan(0.5 * fov_y) / kMargin, tan_x = std::tan(0.5 * fov_y) * aspect / kMargin;
  const double r = std::max(kMinHalfExtent, b.radius());
  double d = 0.0;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p((i & 1) ? b.max.x() : b.min.x(), (i & 2) ? b.max.y() : b.min.y(),
                            (i & 4) ? b.max.z() : b.min.z());
    const Eigen::Vector3d q = p - target;
    d = std::max(d, std::max(std::abs(s.dot(q)) / tan_x, std::abs(u.dot(q)) / tan_y) + dir.dot(q));
    d = std::max(d, dir.dot(q) + 0.05 * r);  // every corner in front of the eye
  }
  return std::max(d, kMinHalfExtent / tan_y);
}

ViewCamera orbit_camera(const Bounds& b, const View& v, double aspect) {
  ViewCamera cam;
  const double r = std::max(kMinHalfExtent, b.radius());
  cam.target = b.center();
  const double ce = std::cos(v.elevation_rad);
  const Eigen::Vector3d dir(ce * std::cos(v.azimuth_rad), ce * std::sin(v.azimuth_rad),
                            std::sin(v.elevation_rad));
  const double d = v.distance_m > 0.0 ? v.distance_m
                                      : fit_distance(b, cam.target, dir, v.fov_y_rad, aspect);
  cam.eye = cam.target + d * dir;
  cam.view = look_at(cam.eye, cam.target, Eigen::Vector3d::UnitZ());
  const double far = d + 1.1 * r;
  const double near = std::max(1e-3 * far, d - 1.1 * r);
  cam.projection = perspective(v.fov_y_rad, aspect, near, far);
  return cam;
}

ViewCamera follow_camera(const Bounds& b, const View& v, const Eigen::Isometry3d& pose,
                         double aspect) {
  ViewCamera cam;
  Eigen::Vector3d forward = pose.linear() * Eigen::Vector3d::UnitX();
  forward.z() = 0.0;
  forward = forward.norm() > 1e-6 ? forward.normalized() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d p = pose.translation();
  cam.eye = p - v.follow_back_m * forward + v.follow_up_m * Eigen::Vector3d::UnitZ();
  cam.target = p + 0.3 * v.follow_back_m * forward;
  cam.view = look_at(cam.eye, cam.target, Eigen::Vector3d::UnitZ());
  const double reach = b.valid ? (b.center() - cam.eye).norm() + b.radius() : 100.0;
  const double far = std::max(100.0, 1.1 * reach);
  cam.projection = perspective(v.fov_y_rad, aspect, 0.05, far);
  return cam;
}

}  // namespace

void Bounds::extend(const Eigen::Vector3d& p) {
  if (!p.allFinite()) return;
  if (!valid) {
    min = max = p;
    valid = true;
    return;
  }
  min = min.cwiseMin(p);
  max = max.cwiseMax(p);
}

Bounds scene_bounds(const Scene& scene) {
  Bounds b;
  for (const auto& p : scene.points) b.extend(p.cast<double>());
  for (const auto& p : scene.trajectory.points) b.extend(p);
  for (const auto& p : scene.ground_truth.points) b.extend(p);
  if (scene.current_pose) b.extend(scene.current_pose->translation());
  return b;
}

Bounds fit_bounds(const Scene& scene, double fraction, double margin) {
  if (fraction >= 1.0 || scene.points.empty()) return scene_bounds(scene);
  constexpr std::size_t kSample = 200000;  // quantiles from an even stride sample
  const std::size_t n = scene.points.size(), step = std::max<std::size_t>(1, n / kSample);
  std::array<std::vector<float>, 3> axis;
  for (std::size_t i = 0; i < n; i += step)
    if (scene.points[i].allFinite())
      for (int a = 0; a < 3; ++a) axis[a].push_back(scene.points[i][a]);
  if (axis[0].empty()) return scene_bounds(scene);
  Bounds extent;  // of the finite map points, every one (not the sample)
  for (const auto& p : scene.points)
    if (p.allFinite()) extent.extend(p.cast<double>());
  Bounds b;
  Eigen::Vector3d lo, hi;
  for (int a = 0; a < 3; ++a) {
    auto& v = axis[a];
    const auto rank = [&](double q) {
      return static_cast<std::ptrdiff_t>(std::lround(q * static_cast<double>(v.size() - 1)));
    };
    std::nth_element(v.begin(), v.begin() + rank(0.5 * (1.0 - fraction)), v.end());
    lo[a] = v[static_cast<std::size_t>(rank(0.5 * (1.0 - fraction)))];
    std::nth_element(v.begin(), v.begin() + rank(0.5 * (1.0 + fraction)), v.end());
    hi[a] = v[static_cast<std::size_t>(rank(0.5 * (1.0 + fraction)))];
    const double widen = margin * (hi[a] - lo[a]);
    lo[a] = std::max(extent.min[a], lo[a] - widen);
    hi[a] = std::min(extent.max[a], hi[a] + widen);
  }
  b.extend(lo);
  b.extend(hi);
  for (const auto& p : scene.trajectory.points) b.extend(p);
  for (const auto& p : scene.ground_truth.points) b.extend(p);
  if (scene.current_pose) b.extend(scene.current_pose->translation());
  return b;
}

ViewCamera make_view_camera(const Bounds& bounds, const View& view,
                            const Eigen::Isometry3d& follow_pose) {
  validate(view);
  const double aspect = static_cast<double>(view.width) / view.height;
  Bounds b = bounds;
  if (!b.valid) b.extend(Eigen::Vector3d::Zero());
  switch (view.mode) {
    case ViewMode::kTop: {
      ViewCamera cam = top_camera(b, aspect);
      cam.meters_per_pixel = 2.0 / (cam.projection(0, 0) * view.width);
      return cam;
    }
    case ViewMode::kOrbit: return orbit_camera(b, view, aspect);
    case ViewMode::kFollow: return follow_camera(b, view, follow_pose, aspect);
  }
  throw RenderError("make_view_camera: unknown view mode");
}

bool world_to_pixel(const ViewCamera& cam, int width, int height, const Eigen::Vector3d& p_world,
                    Eigen::Vector2d& pixel, double& ndc_depth) {
  const Eigen::Vector4d c = cam.clip_from_world() * p_world.homogeneous();
  if (c.w() <= 1e-12) return false;
  const Eigen::Vector3d ndc = c.head<3>() / c.w();
  pixel = Eigen::Vector2d(0.5 * (ndc.x() + 1.0) * width, 0.5 * (1.0 - ndc.y()) * height);
  ndc_depth = ndc.z();
  return true;
}

}  // namespace emvlio::render
