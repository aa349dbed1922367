#pragma once
// The Ceres cost functions of the sliding-window VIO's state terms (internal to
// estimator/backend): the IMU factor, the weak prior on a guessed inverse depth, and the
// zero-velocity / zero-motion / bias-continuity terms of its ZUPT (issue #21). Each returns a
// new cost the caller (a ceres::Problem, or the marginalization's term list) owns.
#include <ceres/ceres.h>

#include "estimator/backend/factors.hpp"
#include "estimator/backend/vio_params.hpp"
#include "estimator/common/rig.hpp"

namespace emvlio::backend {

ceres::CostFunction* imu_cost(const ImuFactor& f);
// (lambda - 1 / depth_m) / sigma: without parallax (at rest, a feature just born) a guessed
// depth is unobservable, and a free inverse depth leaves the Schur complement singular.
ceres::CostFunction* guessed_depth_cost(double depth_m, double sigma);
ceres::CostFunction* zero_velocity_cost(double sigma);
// The biases' random walk over dt, alone.
ceres::CostFunction* bias_continuity_cost(const common::ImuParams& imu, double dt);
ceres::CostFunction* zero_motion_cost(const ZuptParams& z);

}  // namespace emvlio::backend
