#pragma once
// The two-camera rig and the box of landmarks the VIO tests observe along SyntheticMotion.
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "estimator/common/lie.hpp"

namespace emvlio::backend::testing {

// Camera z along the IMU's +x (cam0) or -x (cam1), y down; offsets of a few centimetres
// (Alphasense-like: cameras looking out to both sides).
inline Eigen::Isometry3d synthetic_extrinsic(int c) {
  Eigen::Matrix3d R;
  if (c == 0) R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  else R << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  return common::make_isometry(R, c == 0 ? Eigen::Vector3d(0.08, -0.05, 0.03) : Eigen::Vector3d(-0.06, 0.07, 0.02));
}

// 1500 points on the walls of a 16 x 16 x 8 m box around the motion.
inline std::vector<Eigen::Vector3d> box_landmarks(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < 1500; ++k) {
    Eigen::Vector3d p(8 * u(rng), 8 * u(rng), 4 * u(rng));
    p[k % 2] = u(rng) > 0 ? 8.0 : -8.0;
    out.push_back(p);
  }
  return out;
}

}  // namespace emvlio::backend::testing
