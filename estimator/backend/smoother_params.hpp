#pragma once
// Tuning of the LIO's fixed-lag IMU smoother (the role of LIO-SAM's imuPreintegration node).
#include "estimator/backend/state_params.hpp"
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
  StatePriorSigmas init;
  // Divergence bounds: beyond these the smoother reports divergence and is re-initialized.
  StateBounds bounds;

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
    init.visit(v);    // init_* keys
    bounds.visit(v);  // max_* keys
  }
};

}  // namespace emvlio::backend
