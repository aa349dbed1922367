#include "estimator/backend/vio_costs.hpp"

#include <algorithm>
#include <cmath>

namespace emvlio::backend {

ceres::CostFunction* imu_cost(const ImuFactor& f) {
  return new ceres::AutoDiffCostFunction<ImuFactor, 15, 7, 9, 7, 9>(new ImuFactor(f));
}

namespace {

struct GuessedInverseDepth {
  double lambda0, inverse_sigma;
  template <class T>
  bool operator()(const T* lambda, T* r) const {
    r[0] = (lambda[0] - T(lambda0)) * T(inverse_sigma);
    return true;
  }
};

}  // namespace

ceres::CostFunction* guessed_depth_cost(double depth_m, double sigma) {
  return new ceres::AutoDiffCostFunction<GuessedInverseDepth, 1, 1>(new GuessedInverseDepth{1.0 / depth_m, 1.0 / sigma});
}

ceres::CostFunction* zero_velocity_cost(double sigma) {
  return new ceres::AutoDiffCostFunction<ZeroVelocityFactor, 3, 9>(new ZeroVelocityFactor{1.0 / sigma});
}

ceres::CostFunction* bias_continuity_cost(const common::ImuParams& imu, double dt) {
  const double root = std::sqrt(std::max(dt, 1e-3));
  return new ceres::AutoDiffCostFunction<BiasContinuityFactor, 6, 9, 9>(new BiasContinuityFactor{
      1.0 / std::max(imu.acc_random_walk * root, 1e-9), 1.0 / std::max(imu.gyro_random_walk * root, 1e-9)});
}

ceres::CostFunction* zero_motion_cost(const ZuptParams& z) {
  return new ceres::AutoDiffCostFunction<ZeroMotionFactor, 6, 7, 7>(
      new ZeroMotionFactor{1.0 / z.position_sigma_m, 1.0 / z.rotation_sigma_rad});
}

}  // namespace emvlio::backend
