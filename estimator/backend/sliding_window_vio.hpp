#pragma once
// The multi-camera sliding-window VIO (EMV-LIO's visual-inertial subsystem, issue #14): a
// window of keyframe IMU states (pose, velocity, biases) plus the newest frame set, IMU
// preintegration factors between consecutive states, and a reprojection factor for every
// tracked feature of every camera: inverse depth anchored at the feature's first observation
// in the window, the residual through *that* camera's own T_imu_cam (ReprojectionFactor),
// Huber loss, LiDAR depth as a prior on the inverse depth. When a keyframe joins a full
// window the oldest keyframe is marginalized into a linear prior (marginalization.hpp, the
// LIO smoother's code); a frame set that is not a keyframe is replaced by the next one (its
// visual measurements dropped, as VINS-Mono's "marginalize second newest" does). The keyframe
// decision looks at all cameras together (keyframe_policy.hpp). Ceres stays behind the pimpl.
// Deterministic: one solver thread, no wall-clock budget unless max_solver_time_s asks for it.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/backend/vio_params.hpp"
#include "estimator/common/nav_state.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/imu/preintegration.hpp"

namespace emvlio::backend {

// One camera as the VIO needs it.
struct VioCamera {
  Eigen::Isometry3d T_imu_cam = Eigen::Isometry3d::Identity();
  double focal_px = 0.0;  // scales the bearing error to pixels
};

// One feature of one camera in one frame set, as plain data (vision's Feature, unpacked).
struct VisualObservation {
  std::uint64_t feature_id = 0;  // unique over all cameras
  std::uint32_t camera = 0;      // index into the VIO's camera list
  Eigen::Vector3d bearing = Eigen::Vector3d::UnitZ();  // unit ray in that camera
  double depth_m = 0.0;          // LiDAR distance along the bearing; 0 = none
};

struct VioFrame {
  common::Timestamp stamp = 0;  // IMU clock
  std::vector<VisualObservation> observations;
  // The platform rests (the caller's ZUPT decision): the state's velocity is held at zero
  // with params.zupt.velocity_sigma_mps.
  bool stationary = false;
};

struct VioResult {
  common::NavState state;      // the newest state after the solve
  bool keyframe = false;
  std::string keyframe_reason;
  bool failed = false;         // the caller resets and re-initializes
  std::string reason;          // why it failed
  int features_used = 0;       // in the solve, all cameras
  std::vector<int> features_used_per_camera;
  int outliers_removed = 0;
  int iterations = 0;
  bool marginalized = false;
};

class SlidingWindowVio {
 public:
  // Throws std::invalid_argument for a camera with a non-positive focal length.
  SlidingWindowVio(const VioParams& params, const common::ImuParams& imu, std::vector<VioCamera> cameras);
  ~SlidingWindowVio();
  SlidingWindowVio(const SlidingWindowVio&) = delete;
  SlidingWindowVio& operator=(const SlidingWindowVio&) = delete;

  // Starts (or restarts) the window with `frame` as its first keyframe at `state` (e.g. the
  // LIO's state at the frame's stamp), held by a prior of the init_* sigmas.
  void initialize(const common::NavState& state, const VioFrame& frame);
  // Starts the window with several keyframes at once: states[k] at frames[k], pre[k] the IMU
  // from frames[k] to frames[k + 1] (the visual SfM's window), then solves them with every
  // camera's features. The first state is held by the init_* prior. Throws
  // std::invalid_argument unless the sizes agree (pre.size() + 1 == states.size() ==
  // frames.size() >= 1) and the window holds them (states.size() <= window_size + 1).
  VioResult initialize_window(const std::vector<common::NavState>& states, const std::vector<VioFrame>& frames,
                              const std::vector<imu::Preintegration>& pre);
  bool initialized() const;
  void reset();

  // Adds the frame set linked to the newest keyframe by `pre`: the IMU integrated from
  // last_keyframe_stamp() to frame.stamp at last_keyframe_bias(). Solves, decides whether it
  // is a keyframe, marginalizes the oldest keyframe when the window is full. A failed result
  // leaves the window as it was solved; the caller resets.
  VioResult add_frame(const VioFrame& frame, const imu::Preintegration& pre);

  common::Timestamp last_keyframe_stamp() const;
  common::ImuBias last_keyframe_bias() const;
  const common::NavState& newest() const;
  int size() const;  // states in the window

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace emvlio::backend
