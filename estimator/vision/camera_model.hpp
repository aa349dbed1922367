#pragma once
// The camera models of the rig (common::CameraParams), once for the whole project: pinhole with
// radial-tangential (OpenCV order k1 k2 p1 p2) or equidistant (Kannala-Brandt, OpenCV fisheye
// k1..k4) distortion. The maths is in estimator/vision/README.md.
//
// Camera frame: x right, y down, z forward. Normalized coordinates are (x/z, y/z) of the
// undistorted pinhole; pixel (0, 0) is the centre of the top-left pixel: u = fx x_d + cx.
#include <Eigen/Core>

#include "estimator/common/rig.hpp"

namespace emvlio::vision {

struct ProjectResult {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  bool valid = false;  // the point is in front of the camera (z > 0); pixel is unset otherwise
};

struct UndistortResult {
  Eigen::Vector2d normalized = Eigen::Vector2d::Zero();  // undistorted (x/z, y/z)
  bool converged = false;  // |distort(normalized) - distorted| <= kUndistortTolerance
  int iterations = 0;
};

struct UnprojectResult {
  Eigen::Vector3d bearing = Eigen::Vector3d::UnitZ();  // unit vector in the camera frame
  bool converged = false;
};

// The inverse of the distortion must reproduce the distorted point to this, in normalized
// coordinates (1e-10 is ~4e-8 px at f = 400 px).
inline constexpr double kUndistortTolerance = 1e-10;

class CameraModel {
 public:
  // Throws std::invalid_argument unless fx, fy > 0 and every coefficient is finite.
  explicit CameraModel(const common::CameraParams& params);

  common::CameraModel model() const { return model_; }
  int width() const { return width_; }
  int height() const { return height_; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }

  // Undistorted normalized coordinates -> distorted normalized coordinates, and its 2x2
  // Jacobian.
  Eigen::Vector2d distort(const Eigen::Vector2d& undistorted) const;
  Eigen::Matrix2d distort_jacobian(const Eigen::Vector2d& undistorted) const;
  // The inverse of distort() by Newton's method.
  UndistortResult undistort(const Eigen::Vector2d& distorted) const;

  // Pixel of a camera-frame point, and the 2x3 Jacobian d pixel / d p_cam (z > 0).
  ProjectResult project(const Eigen::Vector3d& p_cam) const;
  Eigen::Matrix<double, 2, 3> project_jacobian(const Eigen::Vector3d& p_cam) const;
  // Unit bearing of the ray a pixel sees (equidistant: also beyond 90 deg off axis).
  UnprojectResult unproject(const Eigen::Vector2d& pixel) const;

  // Pixel <-> distorted normalized coordinates (the intrinsics alone).
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& distorted) const;
  Eigen::Vector2d from_pixel(const Eigen::Vector2d& pixel) const;

 private:
  common::CameraModel model_;
  double fx_, fy_, cx_, cy_;
  Eigen::Vector4d k_;  // radtan: k1 k2 p1 p2; equidistant: k1 k2 k3 k4
  int width_, height_;
};

}  // namespace emvlio::vision
