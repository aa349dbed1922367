#pragma once
// SO(3) and SE(3) helpers. Conventions: exp/log are the usual matrix exponential and its
// inverse; Jr is the right Jacobian, exp(phi + dphi) ~= exp(phi) exp(Jr(phi) dphi)
// (Forster et al. 2017, eq. (8)). SE(3) tangent vectors are ordered (rho, phi): translation
// first, rotation second.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace emvlio::common {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d hat(const Eigen::Vector3d& w);
Eigen::Vector3d vee(const Eigen::Matrix3d& W);

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& phi);
Eigen::Vector3d so3_log(const Eigen::Matrix3d& R);
Eigen::Quaterniond quat_exp(const Eigen::Vector3d& phi);

Eigen::Matrix3d so3_right_jacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d so3_right_jacobian_inverse(const Eigen::Vector3d& phi);
Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& phi);

// Nearest rotation matrix (SVD), used after accumulating many small products.
Eigen::Matrix3d orthonormalize(const Eigen::Matrix3d& R);

Eigen::Isometry3d make_isometry(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);
Eigen::Isometry3d make_isometry(const Eigen::Quaterniond& q, const Eigen::Vector3d& t);

// SE(3) exponential and logarithm with the (rho, phi) ordering.
Eigen::Isometry3d se3_exp(const Vector6d& xi);
Vector6d se3_log(const Eigen::Isometry3d& T);

// Pose at fraction s in [0, 1] between a and b: slerp on rotation, linear on translation
// (what deskew needs between two IMU-propagated poses).
Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s);

// Rotation angle [rad] of R, in [0, pi].
double rotation_angle(const Eigen::Matrix3d& R);

// The rotation about world z that takes R's heading (yaw, from its x axis) to zero:
// unyaw(R) * R has zero yaw and R's roll and pitch.
Eigen::Quaterniond unyaw(const Eigen::Matrix3d& R);

}  // namespace emvlio::common
