#include "estimator/backend/reprojection_factor.hpp"

#include <cmath>
#include <stdexcept>

#include "estimator/common/lie.hpp"

namespace emvlio::backend {

namespace {

Eigen::Vector3d unit_bearing(const Eigen::Vector3d& b, const char* which) {
  const double n = b.norm();
  if (!std::isfinite(n) || n < 1e-12) throw std::invalid_argument(std::string("ReprojectionFactor: ") + which + " is not a direction");
  return b / n;
}

// Two unit vectors orthogonal to b and to each other.
Eigen::Matrix<double, 3, 2> tangent_basis(const Eigen::Vector3d& b) {
  const Eigen::Vector3d helper = std::abs(b.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = b.cross(helper).normalized();
  B.col(1) = b.cross(B.col(0));
  return B;
}

struct Pose {
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
};

Pose read_pose(const double* x) {
  return {Eigen::Map<const Eigen::Vector3d>(x), Eigen::Map<const Eigen::Quaterniond>(x + 3).normalized().toRotationMatrix()};
}

}  // namespace

ReprojectionFactor::ReprojectionFactor(const Eigen::Vector3d& bearing_i, const Eigen::Vector3d& bearing_j,
                                       const Eigen::Isometry3d& T_imu_cam, double scale)
    : b_i_(unit_bearing(bearing_i, "bearing_i")),
      b_j_(unit_bearing(bearing_j, "bearing_j")),
      tangent_j_(tangent_basis(b_j_)),
      R_imu_cam_(T_imu_cam.linear()),
      t_imu_cam_(T_imu_cam.translation()),
      scale_(scale) {
  if (!(scale > 0.0) || !std::isfinite(scale)) throw std::invalid_argument("ReprojectionFactor: scale must be > 0");
}

bool ReprojectionFactor::evaluate(const double* pose_i, const double* pose_j, double inverse_depth,
                                  Eigen::Vector2d& residual, ReprojectionJacobians* jacobians) const {
  if (!(inverse_depth > 0.0)) return false;
  const Pose xi = read_pose(pose_i), xj = read_pose(pose_j);
  const Eigen::Vector3d P_ci = b_i_ / inverse_depth;
  const Eigen::Vector3d P_imu_i = R_imu_cam_ * P_ci + t_imu_cam_;
  const Eigen::Vector3d P_w = xi.R * P_imu_i + xi.p;
  const Eigen::Vector3d P_imu_j = xj.R.transpose() * (P_w - xj.p);
  const Eigen::Vector3d P_cj = R_imu_cam_.transpose() * (P_imu_j - t_imu_cam_);
  const double range = P_cj.norm();
  if (!(range > 1e-9)) return false;
  const Eigen::Vector3d u = P_cj / range;
  residual = scale_ * tangent_j_.transpose() * (u - b_j_);
  if (!jacobians) return true;
  // dr/dP_cj: the tangent projection of d(P/|P|)/dP = (I - u u^T) / |P|.
  const Eigen::Matrix<double, 2, 3> dr_dPcj =
      scale_ * tangent_j_.transpose() * (Eigen::Matrix3d::Identity() - u * u.transpose()) / range;
  const Eigen::Matrix<double, 2, 3> dr_dPimuj = dr_dPcj * R_imu_cam_.transpose();
  const Eigen::Matrix<double, 2, 3> dr_dPw = dr_dPimuj * xj.R.transpose();
  // Right perturbations: R Exp(dphi) ~ R (I + [dphi]x).
  jacobians->pose_j.leftCols<3>() = -dr_dPw;
  jacobians->pose_j.rightCols<3>() = dr_dPimuj * common::hat(P_imu_j);
  jacobians->pose_i.leftCols<3>() = dr_dPw;
  jacobians->pose_i.rightCols<3>() = -dr_dPw * xi.R * common::hat(P_imu_i);
  jacobians->inverse_depth = dr_dPw * xi.R * R_imu_cam_ * (-b_i_ / (inverse_depth * inverse_depth));
  return true;
}

bool ReprojectionFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  Eigen::Vector2d r;
  ReprojectionJacobians J;
  if (!evaluate(parameters[0], parameters[1], parameters[2][0], r, jacobians ? &J : nullptr)) return false;
  residuals[0] = r[0];
  residuals[1] = r[1];
  if (!jacobians) return true;
  using Ambient = Eigen::Map<Eigen::Matrix<double, 2, 7, Eigen::RowMajor>>;
  if (jacobians[0]) Ambient(jacobians[0], 2, 7) = lift_to_ambient(J.pose_i, parameters[0]);
  if (jacobians[1]) Ambient(jacobians[1], 2, 7) = lift_to_ambient(J.pose_j, parameters[1]);
  if (jacobians[2]) {
    jacobians[2][0] = J.inverse_depth[0];
    jacobians[2][1] = J.inverse_depth[1];
  }
  return true;
}

// The manifold's Plus Jacobian at the pose is blockdiag(I3, M) with M = d(q Exp(dphi))/d dphi
// = 0.5 [qw I + [qv]x ; -qv^T] (rows x y z w). M^T M = I/4 for a unit q, so 4 M^T is its
// left inverse and J_amb = (J_dp, 4 J_dphi M^T) gives J_amb * PlusJacobian = J_tan exactly.
template <int Rows>
Eigen::Matrix<double, Rows, 7> lift_rows(const Eigen::Matrix<double, Rows, 6>& tangent, const double* pose) {
  const Eigen::Quaterniond q = Eigen::Map<const Eigen::Quaterniond>(pose + 3).normalized();
  Eigen::Matrix<double, 4, 3> M;
  M.topRows<3>() = 0.5 * (q.w() * Eigen::Matrix3d::Identity() + common::hat(q.vec()));
  M.row(3) = -0.5 * q.vec().transpose();
  Eigen::Matrix<double, Rows, 7> out;
  out.template leftCols<3>() = tangent.template leftCols<3>();
  out.template rightCols<4>() = 4.0 * tangent.template rightCols<3>() * M.transpose();
  return out;
}

Eigen::Matrix<double, 1, 7> lift_to_ambient(const Eigen::Matrix<double, 1, 6>& tangent_row, const double* pose) {
  return lift_rows<1>(tangent_row, pose);
}

Eigen::Matrix<double, 2, 7> lift_to_ambient(const Eigen::Matrix<double, 2, 6>& tangent, const double* pose) {
  return lift_rows<2>(tangent, pose);
}

InverseDepthPrior::InverseDepthPrior(double depth_m, double sigma_depth_m) {
  if (!(depth_m > 0.0) || !(sigma_depth_m > 0.0) || !std::isfinite(depth_m) || !std::isfinite(sigma_depth_m))
    throw std::invalid_argument("InverseDepthPrior: depth and sigma must be > 0");
  lambda_ = 1.0 / depth_m;
  inv_sigma_ = depth_m * depth_m / sigma_depth_m;
}

bool InverseDepthPrior::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  residuals[0] = (parameters[0][0] - lambda_) * inv_sigma_;
  residuals[1] = 0.0;
  if (jacobians && jacobians[0]) {
    jacobians[0][0] = inv_sigma_;
    jacobians[0][1] = 0.0;
  }
  return true;
}

}  // namespace emvlio::backend
