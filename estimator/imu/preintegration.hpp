#pragma once
// On-manifold IMU preintegration (Forster et al. 2017, "On-Manifold Preintegration for
// Real-Time Visual-Inertial Odometry", Sec. V-VI). Measurements between two states are
// summarized as relative motion increments (dR, dv, dp) in the frame of the first state,
// with their 9x9 covariance and their Jacobians with respect to the bias, so that a bias
// change in the optimizer is applied to first order without re-integration (eq. (44)).
#include <Eigen/Core>

#include "estimator/common/nav_state.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/imu/imu_buffer.hpp"

namespace emvlio::imu {

using Vector9d = Eigen::Matrix<double, 9, 1>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;

// The relative motion increments for one bias value.
struct PreintegratedDelta {
  Eigen::Matrix3d dR = Eigen::Matrix3d::Identity();
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();
};

class Preintegration {
 public:
  // Noise densities come from the rig (continuous time, Kalibr convention); `bias` is the
  // linearization point b-bar of the increments.
  Preintegration(const common::ImuParams& noise, const common::ImuBias& bias);

  // Adds one interval of length dt [s] over which the readings are held constant
  // (Forster eqs. (35)-(38) for the increments, (59)-(63) for covariance and Jacobians).
  void integrate(const Eigen::Vector3d& acc, const Eigen::Vector3d& gyro, double dt);

  // Re-integrating is exact; this first-order update (eq. (44)) is what the optimizer uses
  // when the bias moves away from the linearization point.
  PreintegratedDelta corrected(const common::ImuBias& bias) const;

  // Predicted state at the end of the interval from `start` with the given bias (eq. (38)).
  // gravity is the world gravity vector (0, 0, -g).
  common::NavState predict(const common::NavState& start, const common::ImuBias& bias,
                           const Eigen::Vector3d& gravity) const;

  // Residual (rotation, velocity, position) of two states against the increments (eq. (45)).
  Vector9d residual(const common::NavState& i, const common::NavState& j,
                    const common::ImuBias& bias_i, const Eigen::Vector3d& gravity) const;

  // Resets the increments to empty at a new linearization point.
  void reset(const common::ImuBias& bias);

  double delta_t() const { return delta_t_; }
  const PreintegratedDelta& delta() const { return delta_; }
  const common::ImuBias& linearization_bias() const { return bias_; }
  // Covariance of (dphi, dv, dp), the order of residual().
  const Matrix9d& covariance() const { return covariance_; }
  const Eigen::Matrix3d& dR_dbg() const { return dR_dbg_; }
  const Eigen::Matrix3d& dv_dba() const { return dv_dba_; }
  const Eigen::Matrix3d& dv_dbg() const { return dv_dbg_; }
  const Eigen::Matrix3d& dp_dba() const { return dp_dba_; }
  const Eigen::Matrix3d& dp_dbg() const { return dp_dbg_; }
  const common::ImuParams& noise() const { return noise_; }

 private:
  common::ImuParams noise_;
  common::ImuBias bias_;
  PreintegratedDelta delta_;
  double delta_t_ = 0.0;
  int steps_since_orthonormalize_ = 0;
  Matrix9d covariance_ = Matrix9d::Zero();
  Eigen::Matrix3d dR_dbg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dv_dba_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dv_dbg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dba_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dbg_ = Eigen::Matrix3d::Zero();
};

// The buffered IMU from t0 to t1 (ImuBuffer::intervals) integrated at the linearization bias.
Preintegration preintegrate(const ImuBuffer& buffer, common::Timestamp t0, common::Timestamp t1,
                            const common::ImuParams& noise, const common::ImuBias& bias);

}  // namespace emvlio::imu
