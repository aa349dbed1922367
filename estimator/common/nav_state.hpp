#pragma once
// The navigation state of the IMU (body) frame in the world frame (z up, gravity along -z).
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/common/time.hpp"

namespace emvlio::common {

struct ImuBias {
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
};

struct NavState {
  Timestamp stamp = 0;
  Eigen::Quaterniond q_world_imu = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_world_imu = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world = Eigen::Vector3d::Zero();
  ImuBias bias;

  Eigen::Isometry3d T_world_imu() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q_world_imu.toRotationMatrix();
    T.translation() = p_world_imu;
    return T;
  }
};

// A timestamped pose, the unit of trajectories (estimated and ground truth).
struct StampedPose {
  Timestamp stamp = 0;
  Eigen::Isometry3d T_world_imu = Eigen::Isometry3d::Identity();
};

using Trajectory = std::vector<StampedPose>;

}  // namespace emvlio::common
