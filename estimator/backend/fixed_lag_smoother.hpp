#pragma once
// A fixed-lag smoother over the newest scans' IMU states: IMU preintegration factors between
// consecutive states, a scan-matching pose factor on each, and the marginalization prior of
// the states that left the window. It estimates velocity and biases so that IMU prediction
// (initial guess, deskew) stays good under fast motion. Ceres stays behind the pimpl.
#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/backend/smoother_params.hpp"
#include "estimator/common/lie.hpp"
#include "estimator/common/nav_state.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/imu/preintegration.hpp"

namespace emvlio::backend {

struct PoseMeasurement {
  common::Timestamp stamp = 0;
  Eigen::Isometry3d T_world_imu = Eigen::Isometry3d::Identity();
  bool degenerate = false;  // use the degenerate sigmas (in every direction, or see below)
  // The scan's constrained directions (the matcher's projection P, tangent (rho, phi) of the
  // right perturbation): when degenerate, the pose sigmas hold on P's range and the
  // degenerate (or guided) sigmas on the rest. Identity: all directions alike.
  Eigen::Matrix<double, 6, 6> constrained_projection = Eigen::Matrix<double, 6, 6>::Identity();
  // The guess came from the VIO: the directions the scan does not constrain carry the VIO's
  // value, weighted with the guided sigmas instead of the degenerate ones.
  bool guided = false;
};

struct SmootherResult {
  common::NavState state;     // the newest state after the solve
  bool diverged = false;
  std::string reason;         // why it diverged ("velocity 41.2 m/s > 30", ...)
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
};

class FixedLagSmoother {
 public:
  FixedLagSmoother(const SmootherParams& params, const common::ImuParams& imu);
  ~FixedLagSmoother();
  FixedLagSmoother(const FixedLagSmoother&) = delete;
  FixedLagSmoother& operator=(const FixedLagSmoother&) = delete;

  // Starts (or restarts) the window with one state and its prior (SmootherParams init_*).
  void initialize(const common::NavState& state);
  bool initialized() const;
  void reset();

  // Adds the state at pose.stamp, linked to the newest state by `pre` (integrated from the
  // newest state's stamp to pose.stamp at the newest state's bias), solves, and marginalizes
  // the oldest state when the window is full. On divergence the window is left unchanged
  // apart from the new state; the caller re-initializes.
  SmootherResult add(const imu::Preintegration& pre, const PoseMeasurement& pose);

  const common::NavState& newest() const;
  int size() const;
  Eigen::Vector3d gravity() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace emvlio::backend
