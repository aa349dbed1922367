#pragma once
// Strapdown propagation of a NavState through IMU intervals at IMU rate (the same discrete
// model as the preintegration, Forster 2017 eq. (30) with piecewise-constant readings), and the
// table of poses it produces, which deskew interpolates at each point's own time.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/common/nav_state.hpp"
#include "estimator/common/pose_table.hpp"
#include "estimator/imu/imu_buffer.hpp"

namespace emvlio::imu {

// One propagation step of `state` over an interval (readings corrected by state.bias).
void propagate_step(common::NavState& state, const ImuInterval& interval,
                    const Eigen::Vector3d& gravity);

// Propagates `start` through all intervals; when `table` is given, it receives the start pose
// and the pose at every interval end.
common::NavState propagate(const common::NavState& start, const std::vector<ImuInterval>& intervals,
                           const Eigen::Vector3d& gravity, common::PoseTable* table = nullptr);

}  // namespace emvlio::imu
