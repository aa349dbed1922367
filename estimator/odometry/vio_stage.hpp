#pragma once
// The multi-camera VIO inside the odometry (issue #14): each frame set of the visual frontend
// becomes a VioFrame for backend::SlidingWindowVio, which starts from the LIO's state (LVI-SAM:
// the LIO initializes the VIO) and restarts from it after a failure, or, while the LIO is not
// tracking, from a visual structure from motion aligned with the IMU (VisualSfmInitializer); between two scans the
// VIO's pose increment is the LIO's initial guess (at an explicit barrier: the newest VIO state
// at or before each scan end, propagated by the IMU). Deterministic: everything happens in
// the order the measurements arrive.
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "estimator/backend/sliding_window_vio.hpp"
#include "estimator/common/nav_state.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/imu/imu_buffer.hpp"
#include "estimator/imu/static_initializer.hpp"
#include "estimator/odometry/odometry_snapshot.hpp"
#include "estimator/odometry/vio_lio_check.hpp"
#include "estimator/odometry/visual_sfm_init.hpp"
#include "estimator/vision/multi_camera_frontend.hpp"

namespace emvlio::odometry {

struct VioStageCounters {
  std::int64_t frame_sets = 0;       // solved by the VIO
  std::int64_t initializations = 0;  // from the LIO or from the visual SfM
  std::int64_t sfm_initializations = 0;  // of those, from the visual SfM
  std::int64_t static_initializations = 0;  // of those, from a resting IMU (no LiDAR in the rig)
  std::int64_t stationary_frame_sets = 0;   // solved with a zero-velocity update
  std::int64_t resets = 0;           // failures (each followed by a re-initialization)
  std::string last_failure;
  // Resets by the reason's first word ("features", "correction", "velocity", ...).
  std::map<std::string, std::int64_t> resets_by_reason;
};

class VioStage {
 public:
  // `static_init` judges a resting IMU for the static start of a run without a LiDAR.
  VioStage(const backend::VioParams& params, const common::ImuParams& imu,
           const std::vector<common::CameraParams>& cameras, const imu::StaticInitParams& static_init);

  // One frame set at IMU time t. `lio_state` is the LIO's state at t when it is tracking (for
  // initialization); the IMU buffer must cover the newest keyframe's stamp to t.
  // `without_lidar` (a rig without a LiDAR): with no LIO state, a resting IMU starts the window
  // (attitude from gravity, gyro bias, zero velocity; the world is the IMU there with zero
  // yaw); moving, the visual SfM does; and zero-velocity updates apply (vio.zupt.when
  // without_lidar, the default). Returns whether the VIO solved it (false: not initialized,
  // just initialized, or failed).
  bool add(const vision::FrameSetResult& set, common::Timestamp t, const imu::ImuBuffer& imu,
           const std::optional<common::NavState>& lio_state, bool without_lidar = false);

  // The VIO's pose at t: its newest state at or before t, propagated through the IMU; none when
  // it has none since its last (re-)initialization.
  std::optional<Eigen::Isometry3d> pose_at(common::Timestamp t, const imu::ImuBuffer& imu) const;
  // The same state in full (velocity, biases), for the LIO's start in motion.
  std::optional<common::NavState> state_at(common::Timestamp t, const imu::ImuBuffer& imu) const;
  // The first pose of the current track (since the last (re-)initialization) is at or before t.
  bool tracking_since(common::Timestamp t) const;

  bool healthy() const { return vio_.initialized() && solved_since_init_; }
  const VioStageCounters& counters() const { return counters_; }
  VioStatus status() const;
  // One LIO scan end: over well-constrained scans the VIO's motion must follow the LIO's
  // (VioLioCheck); when it does not, the VIO is reset (reason "disagreement").
  void check_against_lio(common::Timestamp t, const Eigen::Isometry3d& T_world_imu, bool well_constrained,
                         const imu::ImuBuffer& imu);
  const backend::SlidingWindowVio& estimator() const { return vio_; }

 private:
  backend::VioFrame frame_of(const vision::FrameSetResult& set, common::Timestamp t) const;
  bool try_initialize(backend::VioFrame& frame, const imu::ImuBuffer& imu,
                      const std::optional<common::NavState>& lio_state, bool without_lidar);
  bool zupt_applies(bool without_lidar) const;
  bool stationary(const vision::FrameSetResult& set, common::Timestamp t, const imu::ImuBuffer& imu) const;
  std::optional<common::NavState> resting_state(common::Timestamp t, const imu::ImuBuffer& imu) const;
  void start(const common::NavState& state, const backend::VioFrame& frame);
  void begin_track();
  bool accept(const backend::VioResult& r);
  void fail(const std::string& reason);


  backend::VioParams params_;
  common::ImuParams imu_;
  imu::StaticInitParams static_init_;
  Eigen::Vector3d gravity_;
  backend::SlidingWindowVio vio_;
  VisualSfmInitializer sfm_;
  VioLioCheck check_;
  std::deque<common::NavState> history_;  // solved states since the last (re-)initialization
  bool solved_since_init_ = false;
  int last_features_ = 0;
  VioStageCounters counters_;
};

}  // namespace emvlio::odometry
