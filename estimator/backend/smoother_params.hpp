#pragma once
// Tuning of the LIO's fixed-lag IMU smoother (the role of LIO-SAM's imuPreintegration node).
#include "estimator/common/params.hpp"

namespace emvlio::backend {

struct SmootherParams {
  int window_size = 10;         // states kept; the oldest is marginalized into a prior
  int max_iterations = 10;      // Levenberg-Marquardt iterations per scan
  // Scan-matching pose measurement noise (LIO-SAM's correction noise is 0.05 m / 0.05 rad;
  // our scan matcher is tighter). Degenerate scans use the degenerate sigmas.
  double pose_sigma_m = 0.02;
  double pose_sigma_rad = 0.005;
  double degenerate_pose_sigma_m = 1.0;
  double degenerate_pose_sigma_rad = 0.1;
  // Directions of a degenerate scan that kept the VIO's guess (solution remapping), and the
  // whole pose of an untrusted scan whose guess was the VIO's.
  double guided_pose_sigma_m = 0.05;
  double guided_pose_sigma_rad = 0.01;
  // Prior of the first state (after initialization or a reset).
  double init_pose_sigma_m = 1e-3;
  double init_pose_sigma_rad = 1e-3;
  double init_velocity_sigma_mps = 1.0;
  double init_acc_bias_sigma = 0.1;    // m/s^2
  double init_gyro_bias_sigma = 0.01;  // rad/s
  // Divergence bounds: beyond these the smoother reports divergence and is re-initialized.
  double max_velocity_mps = 30.0;
  double max_acc_bias = 1.0;   // m/s^2
  double max_gyro_bias = 0.2;  // rad/s

  template <class V>
  void visit(V& v) {
    v.field("window_size", window_size, common::Limits<int>{2, 100});
    v.field("max_iterations", max_iterations, common::Limits<int>{1, 100});
    v.field("pose_sigma_m", pose_sigma_m, common::Limits<double>{1e-6, 100.0});
    v.field("pose_sigma_rad", pose_sigma_rad, common::Limits<double>{1e-6, 10.0});
    v.field("degenerate_pose_sigma_m", degenerate_pose_sigma_m, common::Limits<double>{1e-6, 100.0});
    v.field("degenerate_pose_sigma_rad", degenerate_pose_sigma_rad, common::Limits<double>{1e-6, 10.0});
    v.field("guided_pose_sigma_m", guided_pose_sigma_m, common::Limits<double>{1e-6, 100.0});
    v.field("guided_pose_sigma_rad", guided_pose_sigma_rad, common::Limits<double>{1e-6, 10.0});
    v.field("init_pose_sigma_m", init_pose_sigma_m, common::Limits<double>{1e-9, 100.0});
    v.field("init_pose_sigma_rad", init_pose_sigma_rad, common::Limits<double>{1e-9, 10.0});
    v.field("init_velocity_sigma_mps", init_velocity_sigma_mps, common::Limits<double>{1e-6, 100.0});
    v.field("init_acc_bias_sigma", init_acc_bias_sigma, common::Limits<double>{1e-6, 10.0});
    v.field("init_gyro_bias_sigma", init_gyro_bias_sigma, common::Limits<double>{1e-6, 10.0});
    v.field("max_velocity_mps", max_velocity_mps, common::Limits<double>{0.1, 1000.0});
    v.field("max_acc_bias", max_acc_bias, common::Limits<double>{1e-3, 100.0});
    v.field("max_gyro_bias", max_gyro_bias, common::Limits<double>{1e-4, 10.0});
  }
};

}  // namespace emvlio::backend
