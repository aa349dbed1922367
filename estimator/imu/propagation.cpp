#include "estimator/imu/propagation.hpp"

#include <algorithm>

#include "estimator/common/lie.hpp"

namespace emvlio::imu {

void propagate_step(common::NavState& state, const ImuInterval& iv,
                    const Eigen::Vector3d& gravity) {
  const double dt = iv.dt;
  const Eigen::Matrix3d R = state.q_world_imu.toRotationMatrix();
  const Eigen::Vector3d acc_world = R * (iv.acc - state.bias.acc) + gravity;
  state.p_world_imu += state.v_world * dt + 0.5 * acc_world * dt * dt;
  state.v_world += acc_world * dt;
  state.q_world_imu =
      (state.q_world_imu * common::quat_exp((iv.gyro - state.bias.gyro) * dt)).normalized();
  state.stamp = iv.end;
}

common::NavState propagate(const common::NavState& start, const std::vector<ImuInterval>& intervals,
                           const Eigen::Vector3d& gravity, common::PoseTable* table) {
  common::NavState state = start;
  if (table) table->add(state.stamp, state.T_world_imu());
  for (const auto& iv : intervals) {
    propagate_step(state, iv, gravity);
    if (table) table->add(state.stamp, state.T_world_imu());
  }
  return state;
}

}  // namespace emvlio::imu
