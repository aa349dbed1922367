#include "estimator/imu/static_initializer.hpp"

#include <cmath>

#include "estimator/common/lie.hpp"

namespace emvlio::imu {

Eigen::Quaterniond gravity_aligned_rotation(const Eigen::Vector3d& mean_acc) {
  // R_world_imu * a_dir = z. FromTwoVectors gives the shortest such rotation, which may carry
  // yaw; remove it so the world x axis follows the IMU's initial heading.
  const Eigen::Quaterniond q =
      Eigen::Quaterniond::FromTwoVectors(mean_acc.normalized(), Eigen::Vector3d::UnitZ());
  return (common::unyaw(q.toRotationMatrix()) * q).normalized();
}

std::optional<StaticInitResult> static_initialize(const ImuBuffer& buffer,
                                                  const StaticInitParams& params,
                                                  double gravity_mps2) {
  const auto& samples = buffer.samples();
  if (samples.size() < 2) return std::nullopt;
  const common::Timestamp newest = buffer.newest();
  const double span = common::to_seconds(newest - buffer.oldest());
  if (span < params.window_s) return std::nullopt;
  const common::Timestamp from = newest - common::from_seconds(params.window_s);
  Eigen::Vector3d sa = Eigen::Vector3d::Zero(), sg = Eigen::Vector3d::Zero();
  Eigen::Vector3d qa = Eigen::Vector3d::Zero(), qg = Eigen::Vector3d::Zero();
  int n = 0;
  for (auto it = samples.rbegin(); it != samples.rend() && it->stamp >= from; ++it, ++n) {
    sa += it->acc;
    sg += it->gyro;
    qa += it->acc.cwiseProduct(it->acc);
    qg += it->gyro.cwiseProduct(it->gyro);
  }
  if (n < 2) return std::nullopt;
  const Eigen::Vector3d ma = sa / n, mg = sg / n;
  StaticInitResult r;
  r.acc_std = std::sqrt((qa / n - ma.cwiseProduct(ma)).cwiseMax(0.0).maxCoeff());
  r.gyro_std = std::sqrt((qg / n - mg.cwiseProduct(mg)).cwiseMax(0.0).maxCoeff());
  r.was_static = r.acc_std <= params.max_acc_std && r.gyro_std <= params.max_gyro_std;
  if (!r.was_static && span < params.max_wait_s) return std::nullopt;
  if (ma.norm() < 1e-6) return std::nullopt;
  r.q_world_imu = gravity_aligned_rotation(ma);
  // Only the bias component along gravity is observable at rest: the magnitude mismatch.
  // Under motion neither mean is a bias estimate: leave both to the smoother.
  if (r.was_static) {
    r.bias.acc = ma.normalized() * (ma.norm() - gravity_mps2);
    r.bias.gyro = mg;
  }
  r.stamp = newest;
  return r;
}

}  // namespace emvlio::imu
