#include "estimator/imu/preintegration.hpp"

#include "estimator/common/lie.hpp"

namespace emvlio::imu {

using common::hat;
using common::so3_exp;
using common::so3_log;
using common::so3_right_jacobian;

namespace {
// Products of many small rotations drift off SO(3); re-project this often.
constexpr int kOrthonormalizeEvery = 64;
}  // namespace

Preintegration::Preintegration(const common::ImuParams& noise, const common::ImuBias& bias)
    : noise_(noise), bias_(bias) {}

void Preintegration::reset(const common::ImuBias& bias) {
  *this = Preintegration(noise_, bias);
}

void Preintegration::integrate(const Eigen::Vector3d& acc, const Eigen::Vector3d& gyro,
                               double dt) {
  if (!(dt > 0.0)) return;
  const Eigen::Vector3d a = acc - bias_.acc;
  const Eigen::Vector3d w = gyro - bias_.gyro;
  const Eigen::Matrix3d& R = delta_.dR;  // dR_{i,k}, before this step
  const Eigen::Matrix3d step = so3_exp(w * dt);
  const Eigen::Matrix3d Jr = so3_right_jacobian(w * dt);
  const Eigen::Matrix3d Ra_hat = R * hat(a);
  const double dt2 = dt * dt;

  // Covariance propagation, eq. (62): Sigma <- A Sigma A^T + B Sigma_eta B^T, state order
  // (dphi, dv, dp). Discrete noise of a density sigma held over dt: sigma^2 / dt.
  Matrix9d A = Matrix9d::Identity();
  A.block<3, 3>(0, 0) = step.transpose();
  A.block<3, 3>(3, 0) = -Ra_hat * dt;
  A.block<3, 3>(6, 0) = -0.5 * Ra_hat * dt2;
  A.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity() * dt;
  Eigen::Matrix<double, 9, 6> B = Eigen::Matrix<double, 9, 6>::Zero();  // (eta_a, eta_g)
  B.block<3, 3>(0, 3) = Jr * dt;
  B.block<3, 3>(3, 0) = R * dt;
  B.block<3, 3>(6, 0) = 0.5 * R * dt2;
  const double var_a = noise_.acc_noise_density * noise_.acc_noise_density / dt;
  const double var_g = noise_.gyro_noise_density * noise_.gyro_noise_density / dt;
  Eigen::Matrix<double, 6, 1> eta;
  eta << var_a, var_a, var_a, var_g, var_g, var_g;
  covariance_ = A * covariance_ * A.transpose() + B * eta.asDiagonal() * B.transpose();

  // Bias Jacobians, Forster appendix B (eq. (69)), using the pre-step dR and dR_dbg.
  dp_dba_ += dv_dba_ * dt - 0.5 * R * dt2;
  dp_dbg_ += dv_dbg_ * dt - 0.5 * Ra_hat * dR_dbg_ * dt2;
  dv_dba_ -= R * dt;
  dv_dbg_ -= Ra_hat * dR_dbg_ * dt;
  dR_dbg_ = step.transpose() * dR_dbg_ - Jr * dt;

  // Increments, eq. (35): position first (uses the old dv and dR), then velocity, rotation.
  delta_.dp += delta_.dv * dt + 0.5 * R * a * dt2;
  delta_.dv += R * a * dt;
  delta_.dR = delta_.dR * step;
  if (++steps_since_orthonormalize_ >= kOrthonormalizeEvery) {
    delta_.dR = common::orthonormalize(delta_.dR);
    steps_since_orthonormalize_ = 0;
  }
  delta_t_ += dt;
}

PreintegratedDelta Preintegration::corrected(const common::ImuBias& bias) const {
  const Eigen::Vector3d dba = bias.acc - bias_.acc;
  const Eigen::Vector3d dbg = bias.gyro - bias_.gyro;
  PreintegratedDelta out;
  out.dR = delta_.dR * so3_exp(dR_dbg_ * dbg);  // eq. (44)
  out.dv = delta_.dv + dv_dba_ * dba + dv_dbg_ * dbg;
  out.dp = delta_.dp + dp_dba_ * dba + dp_dbg_ * dbg;
  return out;
}

common::NavState Preintegration::predict(const common::NavState& start,
                                         const common::ImuBias& bias,
                                         const Eigen::Vector3d& gravity) const {
  const PreintegratedDelta d = corrected(bias);
  const Eigen::Matrix3d Ri = start.q_world_imu.toRotationMatrix();
  const double T = delta_t_;
  common::NavState out;
  out.stamp = start.stamp + common::from_seconds(T);
  out.q_world_imu = Eigen::Quaterniond(common::orthonormalize(Ri * d.dR));
  out.v_world = start.v_world + gravity * T + Ri * d.dv;
  out.p_world_imu = start.p_world_imu + start.v_world * T + 0.5 * gravity * T * T + Ri * d.dp;
  out.bias = bias;
  return out;
}

Vector9d Preintegration::residual(const common::NavState& i, const common::NavState& j,
                                  const common::ImuBias& bias_i,
                                  const Eigen::Vector3d& gravity) const {
  const PreintegratedDelta d = corrected(bias_i);
  const Eigen::Matrix3d Ri = i.q_world_imu.toRotationMatrix();
  const Eigen::Matrix3d Rj = j.q_world_imu.toRotationMatrix();
  const double T = delta_t_;
  Vector9d r;
  r.segment<3>(0) = so3_log(d.dR.transpose() * Ri.transpose() * Rj);
  r.segment<3>(3) = Ri.transpose() * (j.v_world - i.v_world - gravity * T) - d.dv;
  r.segment<3>(6) =
      Ri.transpose() * (j.p_world_imu - i.p_world_imu - i.v_world * T - 0.5 * gravity * T * T) -
      d.dp;
  return r;
}

Preintegration preintegrate(const ImuBuffer& buffer, common::Timestamp t0, common::Timestamp t1,
                            const common::ImuParams& noise, const common::ImuBias& bias) {
  Preintegration pre(noise, bias);
  std::vector<ImuInterval> intervals;
  buffer.intervals(t0, t1, intervals);
  for (const auto& in : intervals) pre.integrate(in.acc, in.gyro, in.dt);
  return pre;
}

}  // namespace emvlio::imu
