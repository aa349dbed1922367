#pragma once
// The visual residual of the multi-camera sliding window (EMV-LIO; VINS-Mono's projection
// factor with a per-camera extrinsic): a feature lives in one camera c, parameterized by its
// inverse distance lambda along the unit bearing b_i of its first observation, at keyframe i
// (the anchor). Seen again at keyframe j with unit bearing b_j, its error is the point's
// direction in camera c at j against b_j, on the tangent plane of the unit sphere at b_j
// (any lens: the bearings come from the camera model's unproject):
//   P_c,i  = b_i / lambda
//   P_w    = T_world_imu,i * T_imu_cam * P_c,i
//   P_c,j  = (T_world_imu,j * T_imu_cam)^-1 * P_w
//   r      = scale * B_j^T (P_c,j / |P_c,j| - b_j)        (2 residuals)
// with B_j an orthonormal basis of the tangent plane and scale = focal length / pixel sigma, so
// that r is in pixel sigmas. The extrinsic is *that* camera's (never cam0's for all: the bug
// the public EMV-LIO code has). Analytic Jacobians (ceres::SizedCostFunction) on the pose
// manifold of factors.hpp (right perturbation, tangent (dp, dphi)); Ceres wants them w.r.t.
// the 7 ambient parameters, so the rotation part is lifted through the pseudo-inverse of the
// manifold's Plus Jacobian (see lift_to_ambient).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <ceres/sized_cost_function.h>

namespace emvlio::backend {

struct ReprojectionJacobians {
  Eigen::Matrix<double, 2, 6> pose_i;  // tangent (dp, dphi) of T_world_imu,i
  Eigen::Matrix<double, 2, 6> pose_j;
  Eigen::Vector2d inverse_depth;
};

class ReprojectionFactor : public ceres::SizedCostFunction<2, 7, 7, 1> {
 public:
  // Throws std::invalid_argument for a bearing that is not finite and non-zero, or scale <= 0.
  ReprojectionFactor(const Eigen::Vector3d& bearing_i, const Eigen::Vector3d& bearing_j,
                     const Eigen::Isometry3d& T_imu_cam, double scale);

  // pose = (p_world_imu, q_world_imu as x y z w), as in factors.hpp. False (Ceres: this
  // evaluation failed) when the point is at the camera centre or lambda is not positive.
  bool evaluate(const double* pose_i, const double* pose_j, double inverse_depth, Eigen::Vector2d& residual,
                ReprojectionJacobians* jacobians) const;

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

  const Eigen::Vector3d& bearing_i() const { return b_i_; }
  const Eigen::Vector3d& bearing_j() const { return b_j_; }

 private:
  Eigen::Vector3d b_i_, b_j_;
  Eigen::Matrix<double, 3, 2> tangent_j_;  // B_j
  Eigen::Matrix3d R_imu_cam_;
  Eigen::Vector3d t_imu_cam_;
  double scale_;
};

// A LiDAR depth for a feature (vision's depth association) as a prior on its inverse depth:
// r = (lambda - 1/depth) / sigma_lambda, sigma_lambda = sigma_depth / depth^2 (first order).
// Two residual rows, the second always zero: with every row block touching an inverse depth
// two rows high, Ceres' Schur eliminator runs with a fixed row size (its <2, d, d> kernel)
// instead of fully dynamic sizes.
class InverseDepthPrior : public ceres::SizedCostFunction<2, 1> {
 public:
  // Throws std::invalid_argument unless depth_m > 0 and sigma_depth_m > 0.
  InverseDepthPrior(double depth_m, double sigma_depth_m);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  double lambda_, inv_sigma_;
};

// The 1 x 7 ambient row equivalent of a 1 x 6 tangent row at the pose `pose` (p, q x y z w):
// J_amb * PlusJacobian(pose) = J_tan for the manifold of factors.hpp. Exposed for its test.
Eigen::Matrix<double, 1, 7> lift_to_ambient(const Eigen::Matrix<double, 1, 6>& tangent_row, const double* pose);
// Both rows of a 2 x 6 tangent Jacobian at once (the lift matrix built once).
Eigen::Matrix<double, 2, 7> lift_to_ambient(const Eigen::Matrix<double, 2, 6>& tangent, const double* pose);

}  // namespace emvlio::backend
