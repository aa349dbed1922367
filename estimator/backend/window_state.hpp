#pragma once
// One IMU state of a window as the solvers hold it (internal to estimator/backend): the pose
// block (p_world_imu, q_world_imu as x y z w) and the speed-bias block (v_world, b_acc, b_gyro)
// of factors.hpp, the conversions from and to NavState, and the divergence test both the LIO
// smoother and the VIO apply after a solve.
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/backend/marginalization.hpp"
#include "estimator/backend/state_params.hpp"
#include "estimator/common/lie.hpp"
#include "estimator/common/nav_state.hpp"

namespace emvlio::backend {

struct StateBlocks {
  common::Timestamp stamp = 0;
  double pose[7] = {0, 0, 0, 0, 0, 0, 1};
  double sb[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};

  // Both blocks as marginalization sees them.
  std::vector<BlockSpec> blocks() { return {{pose, BlockKind::kPose, 7}, {sb, BlockKind::kVector, 9}}; }
  Eigen::Isometry3d T_world_imu() const {
    return common::make_isometry(Eigen::Map<const Eigen::Quaterniond>(pose + 3).normalized(),
                                 Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(pose)));
  }
};

inline void store(const common::NavState& s, StateBlocks& n) {
  n.stamp = s.stamp;
  Eigen::Map<Eigen::Vector3d>(n.pose) = s.p_world_imu;
  Eigen::Map<Eigen::Quaterniond>(n.pose + 3) = s.q_world_imu.normalized();
  Eigen::Map<Eigen::Vector3d>(n.sb) = s.v_world;
  Eigen::Map<Eigen::Vector3d>(n.sb + 3) = s.bias.acc;
  Eigen::Map<Eigen::Vector3d>(n.sb + 6) = s.bias.gyro;
}

inline common::NavState load(const StateBlocks& n) {
  common::NavState s;
  s.stamp = n.stamp;
  s.p_world_imu = Eigen::Map<const Eigen::Vector3d>(n.pose);
  s.q_world_imu = Eigen::Map<const Eigen::Quaterniond>(n.pose + 3).normalized();
  s.v_world = Eigen::Map<const Eigen::Vector3d>(n.sb);
  s.bias.acc = Eigen::Map<const Eigen::Vector3d>(n.sb + 3);
  s.bias.gyro = Eigen::Map<const Eigen::Vector3d>(n.sb + 6);
  return s;
}

// "" when the state is finite and within the bounds, else why not ("velocity 41.2 m/s > 30").
inline std::string divergence_reason(const common::NavState& s, const StateBounds& b) {
  std::ostringstream why;
  if (!s.p_world_imu.allFinite() || !s.v_world.allFinite() || !s.q_world_imu.coeffs().allFinite() ||
      !s.bias.acc.allFinite() || !s.bias.gyro.allFinite())
    why << "non-finite state";
  else if (s.v_world.norm() > b.max_velocity_mps)
    why << "velocity " << s.v_world.norm() << " m/s > " << b.max_velocity_mps;
  else if (s.bias.acc.norm() > b.max_acc_bias)
    why << "accelerometer bias " << s.bias.acc.norm() << " m/s^2 > " << b.max_acc_bias;
  else if (s.bias.gyro.norm() > b.max_gyro_bias)
    why << "gyro bias " << s.bias.gyro.norm() << " rad/s > " << b.max_gyro_bias;
  return why.str();
}

}  // namespace emvlio::backend
