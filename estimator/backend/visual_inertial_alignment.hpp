#pragma once
// Visual-inertial alignment of an up-to-scale visual reconstruction (issue #14, deliver 3;
// VINS-Mono, Qin et al. 2018, Sec. V-B): the gyroscope bias from the rotations, then the
// velocities, gravity and the metric scale from the positions, linear in those unknowns,
// then gravity refined on its sphere of known magnitude. Where the LiDAR gave depths to the
// reconstruction's points, the scale is known and only velocities and gravity are solved.
// Eigen only.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/common/nav_state.hpp"
#include "estimator/imu/preintegration.hpp"

namespace emvlio::backend {

// One frame of the reconstruction, in its reference frame c0 (up to scale).
struct SfmFrame {
  common::Timestamp stamp = 0;
  Eigen::Matrix3d R_c0_imu = Eigen::Matrix3d::Identity();  // the IMU's orientation
  Eigen::Vector3d p_c0_cam = Eigen::Vector3d::Zero();      // the camera centre, unscaled
};

struct AlignmentParams {
  double gravity_mps2 = 9.81;
  double max_gravity_error_mps2 = 0.5;  // the free-norm gravity estimate must be this close
  double min_scale = 1e-3;
  int gravity_refinements = 4;
  // RMS of the final linear system's residuals (positions in m, velocities in m/s): above it,
  // the reconstruction and the IMU disagree (a wrong scale, a bad SfM).
  double max_residual_rms = 0.05;
};

struct Alignment {
  std::vector<common::NavState> states;  // per frame, in a gravity-aligned world (yaw: c0's)
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  double scale = 0.0;                    // metres per reconstruction unit
  Eigen::Vector3d gravity_c0 = Eigen::Vector3d::Zero();
  double residual_rms = 0.0;
  std::string failure;                   // empty on success
  bool ok() const { return failure.empty(); }
};

// frames in time order; pre[k] integrates the IMU from frames[k] to frames[k+1] (so
// pre.size() == frames.size() - 1), each at its own linearization bias (the accelerometer
// bias is taken as that one; the gyroscope bias is estimated). T_imu_cam: the camera whose
// centres `frames` hold. known_scale > 0 fixes the scale (from LiDAR depths).
Alignment align_visual_inertial(const std::vector<SfmFrame>& frames, const std::vector<imu::Preintegration>& pre,
                                const Eigen::Isometry3d& T_imu_cam, double known_scale,
                                const AlignmentParams& params);

}  // namespace emvlio::backend
