// Preintegration against oracles: a fine numeric integration of continuous motion, numeric
// differentiation for the bias Jacobians, and numeric noise Jacobians for the covariance.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "estimator/common/lie.hpp"
#include "estimator/imu/preintegration.hpp"
#include "estimator/imu/propagation.hpp"

namespace emvlio::imu {
namespace {

using common::so3_exp;
using common::so3_log;

// Body-frame angular rate and specific force (gravity excluded) of a smooth motion.
Eigen::Vector3d omega_at(double t) {
  return {0.6 * std::sin(2.0 * t), -0.4 * std::cos(1.3 * t), 1.2 + 0.5 * std::sin(0.7 * t)};
}
Eigen::Vector3d acc_at(double t) {
  return {2.0 * std::cos(3.0 * t), 1.0 + std::sin(2.5 * t), -0.5 * std::sin(1.1 * t)};
}

// Ground truth increments over [0, T]: dR' = dR hat(w), dv' = dR a, dp' = dv, integrated with
// the midpoint rule at 1e-5 s steps (errors ~1e-10, far below the tolerance tested).
PreintegratedDelta fine_integration(double T) {
  PreintegratedDelta d;
  const int n = static_cast<int>(std::lround(T / 1e-5));
  const double h = T / n;
  for (int k = 0; k < n; ++k) {
    const double tm = (k + 0.5) * h;
    const Eigen::Matrix3d Rm = d.dR * so3_exp(omega_at(tm) * 0.5 * h);
    const Eigen::Vector3d am = Rm * acc_at(tm);
    d.dp += d.dv * h + 0.5 * am * h * h;
    d.dv += am * h;
    d.dR = d.dR * so3_exp(omega_at(tm) * h);
  }
  return d;
}

// Intervals as the ImuBuffer builds them from 200 Hz samples: the mean of neighbouring samples.
std::vector<ImuInterval> sampled_intervals(double T, double rate, const common::ImuBias& bias) {
  std::vector<ImuInterval> out;
  const int n = static_cast<int>(std::lround(T * rate));
  const double h = T / n;
  for (int k = 0; k < n; ++k) {
    ImuInterval iv;
    iv.acc = 0.5 * (acc_at(k * h) + acc_at((k + 1) * h)) + bias.acc;
    iv.gyro = 0.5 * (omega_at(k * h) + omega_at((k + 1) * h)) + bias.gyro;
    iv.dt = h;
    iv.end = common::from_seconds((k + 1) * h);
    out.push_back(iv);
  }
  return out;
}

Preintegration integrate_all(const std::vector<ImuInterval>& ivs, const common::ImuBias& lin) {
  Preintegration pre(common::ImuParams{}, lin);
  for (const auto& iv : ivs) pre.integrate(iv.acc, iv.gyro, iv.dt);
  return pre;
}

TEST(Preintegration, MatchesFineNumericIntegration) {
  const double T = 1.0;
  const PreintegratedDelta truth = fine_integration(T);
  common::ImuBias bias;
  bias.acc = {0.05, -0.03, 0.1};
  bias.gyro = {0.01, 0.02, -0.015};
  const Preintegration pre = integrate_all(sampled_intervals(T, 200.0, bias), bias);
  EXPECT_NEAR(pre.delta_t(), T, 1e-12);
  // Forster's model holds the rotation of the step start over the step, so velocity and
  // position are first order in dt (rotation is second order with midpoint readings). With
  // 1.3 rad/s and 2 m/s^2 over 1 s at 200 Hz that is a few mm.
  EXPECT_LT(so3_log(truth.dR.transpose() * pre.delta().dR).norm(), 1e-5);
  EXPECT_LT((truth.dv - pre.delta().dv).norm(), 5e-3);
  EXPECT_LT((truth.dp - pre.delta().dp).norm(), 3e-3);
  // Convergence order: halving the step halves the v/p error and quarters the rotation error.
  const Preintegration fine = integrate_all(sampled_intervals(T, 400.0, bias), bias);
  const double ratio_v = (truth.dv - fine.delta().dv).norm() / (truth.dv - pre.delta().dv).norm();
  const double ratio_R = so3_log(truth.dR.transpose() * fine.delta().dR).norm() /
                         so3_log(truth.dR.transpose() * pre.delta().dR).norm();
  EXPECT_NEAR(ratio_v, 0.5, 0.05);
  EXPECT_NEAR(ratio_R, 0.25, 0.03);
}

TEST(Preintegration, BiasJacobiansMatchNumericDifferentiation) {
  const auto ivs = sampled_intervals(0.5, 200.0, common::ImuBias{});
  common::ImuBias b0;
  b0.acc = {0.1, -0.2, 0.05};
  b0.gyro = {0.02, -0.01, 0.03};
  const Preintegration pre = integrate_all(ivs, b0);
  const double eps = 1e-6;
  for (int axis = 0; axis < 6; ++axis) {
    common::ImuBias bp = b0, bm = b0;
    Eigen::Vector3d& vp = axis < 3 ? bp.acc : bp.gyro;
    Eigen::Vector3d& vm = axis < 3 ? bm.acc : bm.gyro;
    vp[axis % 3] += eps;
    vm[axis % 3] -= eps;
    const Preintegration p = integrate_all(ivs, bp), m = integrate_all(ivs, bm);
    const Eigen::Vector3d dR = (so3_log(pre.delta().dR.transpose() * p.delta().dR) -
                                so3_log(pre.delta().dR.transpose() * m.delta().dR)) / (2 * eps);
    const Eigen::Vector3d dv = (p.delta().dv - m.delta().dv) / (2 * eps);
    const Eigen::Vector3d dp = (p.delta().dp - m.delta().dp) / (2 * eps);
    const int c = axis % 3;
    if (axis < 3) {
      EXPECT_LT(dR.norm(), 1e-7);
      EXPECT_LT((dv - pre.dv_dba().col(c)).norm(), 1e-6) << "axis " << axis;
      EXPECT_LT((dp - pre.dp_dba().col(c)).norm(), 1e-6) << "axis " << axis;
    } else {
      EXPECT_LT((dR - pre.dR_dbg().col(c)).norm(), 1e-6) << "axis " << axis;
      EXPECT_LT((dv - pre.dv_dbg().col(c)).norm(), 1e-6) << "axis " << axis;
      EXPECT_LT((dp - pre.dp_dbg().col(c)).norm(), 1e-6) << "axis " << axis;
    }
  }
}

TEST(Preintegration, FirstOrderBiasUpdateApproximatesReintegration) {
  const auto ivs = sampled_intervals(0.5, 200.0, common::ImuBias{});
  const Preintegration pre = integrate_all(ivs, common::ImuBias{});
  double previous_error = 0.0;
  for (double scale : {1e-2, 5e-3}) {
    common::ImuBias b;
    b.acc = Eigen::Vector3d(1.0, -2.0, 0.5) * scale;
    b.gyro = Eigen::Vector3d(0.3, 0.2, -0.4) * scale;
    const Preintegration re = integrate_all(ivs, b);
    const PreintegratedDelta c = pre.corrected(b);
    const double error = (c.dv - re.delta().dv).norm() + (c.dp - re.delta().dp).norm() +
                         so3_log(c.dR.transpose() * re.delta().dR).norm();
    const double uncorrected = (pre.delta().dv - re.delta().dv).norm();
    EXPECT_LT(error, 0.05 * uncorrected);
    if (previous_error > 0.0) {
      EXPECT_LT(error, 0.35 * previous_error);  // second order
    }
    previous_error = error;
  }
}

// Sigma = sum_k J_k Sigma_eta J_k^T with the noise Jacobians J_k taken numerically.
TEST(Preintegration, CovarianceMatchesNumericNoisePropagation) {
  auto ivs = sampled_intervals(0.25, 200.0, common::ImuBias{});
  common::ImuParams noise;
  const Preintegration pre = integrate_all(ivs, common::ImuBias{});
  Matrix9d expected = Matrix9d::Zero();
  const double eps = 1e-6;
  for (std::size_t k = 0; k < ivs.size(); ++k) {
    Eigen::Matrix<double, 9, 6> J;
    for (int axis = 0; axis < 6; ++axis) {
      auto ivp = ivs;
      (axis < 3 ? ivp[k].acc : ivp[k].gyro)[axis % 3] += eps;
      const Preintegration p = integrate_all(ivp, common::ImuBias{});
      J.block<3, 1>(0, axis) = so3_log(pre.delta().dR.transpose() * p.delta().dR) / eps;
      J.block<3, 1>(3, axis) = (p.delta().dv - pre.delta().dv) / eps;
      J.block<3, 1>(6, axis) = (p.delta().dp - pre.delta().dp) / eps;
    }
    const double dt = ivs[k].dt;
    Eigen::Matrix<double, 6, 1> var;
    var.head<3>().setConstant(noise.acc_noise_density * noise.acc_noise_density / dt);
    var.tail<3>().setConstant(noise.gyro_noise_density * noise.gyro_noise_density / dt);
    expected += J * var.asDiagonal() * J.transpose();
  }
  const double scale = expected.norm();
  EXPECT_LT((pre.covariance() - expected).norm(), 1e-4 * scale);
  EXPECT_GT(pre.covariance().diagonal().minCoeff(), 0.0);
}

TEST(Preintegration, PredictAgreesWithPropagationAndZeroResidual) {
  common::ImuBias bias;
  bias.acc = {0.02, 0.01, -0.03};
  bias.gyro = {0.001, -0.002, 0.003};
  const auto ivs = sampled_intervals(0.3, 200.0, bias);
  const Preintegration pre = integrate_all(ivs, bias);
  common::NavState start;
  start.q_world_imu = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  start.p_world_imu = {1.0, -2.0, 0.5};
  start.v_world = {0.5, 1.0, -0.2};
  start.bias = bias;
  const Eigen::Vector3d g(0, 0, -9.80665);
  const common::NavState predicted = pre.predict(start, bias, g);
  const common::NavState propagated = propagate(start, ivs, g);
  EXPECT_LT((predicted.p_world_imu - propagated.p_world_imu).norm(), 1e-9);
  EXPECT_LT((predicted.v_world - propagated.v_world).norm(), 1e-9);
  EXPECT_LT(predicted.q_world_imu.angularDistance(propagated.q_world_imu), 1e-9);
  EXPECT_LT(pre.residual(start, predicted, bias, g).norm(), 1e-9);
  common::NavState moved = predicted;
  moved.p_world_imu.x() += 0.1;
  EXPECT_NEAR(pre.residual(start, moved, bias, g).segment<3>(6).norm(), 0.1, 1e-9);
}

}  // namespace
}  // namespace emvlio::imu
