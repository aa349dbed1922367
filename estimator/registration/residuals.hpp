#pragma once
// Point-to-plane and point-to-line residuals of a IMU-frame point p under the pose T (body
// to world), with Jacobians for the right perturbation T exp(xi), xi = (rho, phi):
//   T exp(xi) p ~= R (p + rho + phi x p) + t  =>  dq/drho = R, dq/dphi = -R [p]x.
// Plane (unit normal n, offset d; n.q + d = 0 on the plane):  r = n.q + d   (1-vector)
// Line (point a, unit direction u):                             r = u x (q - a)  (3-vector,
//   |r| = distance to the line; smooth where a distance is not).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/common/lie.hpp"

namespace emvlio::registration {

using Jacobian1x6 = Eigen::Matrix<double, 1, 6>;
using Jacobian3x6 = Eigen::Matrix<double, 3, 6>;

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
};

struct Line {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
};

// dq/dxi at IMU-frame point p for rotation R.
inline Jacobian3x6 point_jacobian(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Jacobian3x6 J;
  J.leftCols<3>() = R;
  J.rightCols<3>() = -R * common::hat(p);
  return J;
}

inline double plane_residual(const Plane& plane, const Eigen::Isometry3d& T,
                             const Eigen::Vector3d& p, Jacobian1x6* J = nullptr) {
  const Eigen::Vector3d q = T * p;
  if (J) *J = plane.normal.transpose() * point_jacobian(T.linear(), p);
  return plane.normal.dot(q) + plane.offset;
}

inline Eigen::Vector3d line_residual(const Line& line, const Eigen::Isometry3d& T,
                                     const Eigen::Vector3d& p, Jacobian3x6* J = nullptr) {
  const Eigen::Vector3d q = T * p;
  const Eigen::Matrix3d U = common::hat(line.direction);
  if (J) *J = U * point_jacobian(T.linear(), p);
  return U * (q - line.point);
}

}  // namespace emvlio::registration
