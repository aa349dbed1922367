#pragma once
// The relative-pose residual of the pose graph (internal to estimator/backend: includes Ceres).
// Blocks pose_a[7], pose_b[7] as factors.hpp lays them out (p, q x y z w). With the measured
// T_ab_m = (R_m, t_m):
//   r = sqrt_info ( R_m^T (R_a^T (p_b - p_a) - t_m),  Log(q_m^-1 q_a^-1 q_b) ),
// the measured transform's right-perturbation tangent to first order (T_a^-1 T_b ~= T_ab_m
// exp(r)), the tangent the edge's information is given in. Zero when T_a^-1 T_b = T_ab_m.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/backend/factors.hpp"

namespace emvlio::backend {

struct RelativePoseFactor {
  Eigen::Vector3d t_meas;
  Eigen::Quaterniond q_meas;
  Eigen::Matrix<double, 6, 6> sqrt_info;

  template <class T>
  bool operator()(const T* pose_a, const T* pose_b, T* residual) const {
    Eigen::Map<const Eigen::Matrix<T, 3, 1>> pa(pose_a), pb(pose_b);
    Eigen::Map<const Eigen::Quaternion<T>> qa(pose_a + 3), qb(pose_b + 3);
    const Eigen::Quaternion<T> qm = q_meas.cast<T>();
    const Eigen::Matrix<T, 3, 1> t_ab = qa.conjugate() * (pb - pa);
    Eigen::Matrix<T, 6, 1> r;
    r.template head<3>() = qm.conjugate() * (t_ab - t_meas.cast<T>());
    r.template tail<3>() = quat_log_t(Eigen::Quaternion<T>(qm.conjugate() * qa.conjugate() * qb));
    Eigen::Map<Eigen::Matrix<T, 6, 1>> out(residual);
    out = sqrt_info.cast<T>() * r;
    return true;
  }
};

// A node's roll and pitch held to the odometry's: r = (R^T e_z - up_meas) / sigma, the world's
// up in the node frame against the odometry's (gravity makes roll and pitch observable to a
// LIO or VIO, so a loop must not buy its translation with a tilt: the reason VINS-Mono's pose
// graph has four degrees of freedom). Yaw and position leave it unchanged; for a small tilt
// theta its norm is theta / sigma.
struct GravityPriorFactor {
  Eigen::Vector3d up_meas;  // unit
  double inverse_sigma = 1.0;

  template <class T>
  bool operator()(const T* pose, T* residual) const {
    Eigen::Map<const Eigen::Quaternion<T>> q(pose + 3);
    const Eigen::Matrix<T, 3, 1> up = q.conjugate() * Eigen::Matrix<T, 3, 1>(T(0), T(0), T(1));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> out(residual);
    out = (up - up_meas.cast<T>()) * T(inverse_sigma);
    return true;
  }
};

}  // namespace emvlio::backend
