#pragma once
// What the LIO smoother and the VIO both tune about an IMU state: the prior of a window's first
// state and the bounds beyond which a solved state counts as diverged. Each visits its keys
// flat into its owner's section (lio.smoother.init_pose_sigma_m, vio.max_velocity_mps, ...),
// the owner giving its own defaults.
#include <Eigen/Core>

#include "estimator/common/params.hpp"

namespace emvlio::backend {

struct StatePriorSigmas {
  double pose_m = 1e-3;
  double pose_rad = 1e-3;
  double velocity_mps = 1.0;
  double acc_bias = 0.1;    // m/s^2
  double gyro_bias = 0.01;  // rad/s

  // Per tangent dimension of (pose (dp, dphi), v, b_acc, b_gyro).
  Eigen::Matrix<double, 15, 1> inverse_sigmas() const {
    Eigen::Matrix<double, 15, 1> s;
    s << Eigen::Vector3d::Constant(1 / pose_m), Eigen::Vector3d::Constant(1 / pose_rad),
        Eigen::Vector3d::Constant(1 / velocity_mps), Eigen::Vector3d::Constant(1 / acc_bias),
        Eigen::Vector3d::Constant(1 / gyro_bias);
    return s;
  }

  template <class V>
  void visit(V& v) {
    v.field("init_pose_sigma_m", pose_m, common::Limits<double>{1e-9, 100.0});
    v.field("init_pose_sigma_rad", pose_rad, common::Limits<double>{1e-9, 10.0});
    v.field("init_velocity_sigma_mps", velocity_mps, common::Limits<double>{1e-6, 100.0});
    v.field("init_acc_bias_sigma", acc_bias, common::Limits<double>{1e-6, 10.0});
    v.field("init_gyro_bias_sigma", gyro_bias, common::Limits<double>{1e-6, 10.0});
  }
};

struct StateBounds {
  double max_velocity_mps = 30.0;
  double max_acc_bias = 1.0;   // m/s^2
  double max_gyro_bias = 0.2;  // rad/s

  template <class V>
  void visit(V& v) {
    v.field("max_velocity_mps", max_velocity_mps, common::Limits<double>{0.1, 1000.0});
    v.field("max_acc_bias", max_acc_bias, common::Limits<double>{1e-3, 100.0});
    v.field("max_gyro_bias", max_gyro_bias, common::Limits<double>{1e-4, 10.0});
  }
};

}  // namespace emvlio::backend
