#pragma once
// What the outside world sees of a running estimator: an immutable, versioned copy. The
// host holds std::shared_ptr<const OdometrySnapshot>; the estimator never calls back.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimator/common/nav_state.hpp"
#include "estimator/common/shared_chunks.hpp"

namespace emvlio::odometry {

enum class Health { kInitializing, kOk, kDegraded, kReinitializing, kFailed };

inline const char* health_name(Health h) {
  switch (h) {
    case Health::kInitializing: return "initializing";
    case Health::kOk: return "ok";
    case Health::kDegraded: return "degraded";
    case Health::kReinitializing: return "reinitializing";
    case Health::kFailed: return "failed";
  }
  return "?";
}

// Timing of one stage over the run so far [ms].
struct StageTiming {
  std::int64_t count = 0;
  double mean_ms = 0.0;
  double median_ms = 0.0;
  double p95_ms = 0.0;
};

struct CameraHealth {
  std::string camera_id;
  Health health = Health::kInitializing;  // the light: blind shows as failed
  int tracked_features = 0;
  std::string status;  // the frontend's own verdict: "ok", "degraded", "blind" ("" before a frame)
  std::string reason;  // why not ok: "no_image", "saturated", "dark", "frozen", "too_few_tracks"
};

// The VIO as the status page shows it (issue #14): "off" without it, "starting" from a
// (re-)initialization (or while its SfM gathers frames) to its first solve, then "tracking".
struct VioStatus {
  std::string state = "off";
  std::int64_t initializations = 0;      // from the LIO or its own SfM
  std::int64_t sfm_initializations = 0;  // of those, from its own SfM
  std::int64_t resets = 0;
  int features = 0;                      // used in the newest solve, over all cameras
  std::string last_failure;              // why the newest reset happened
  std::int64_t static_initializations = 0;  // of the initializations, from a resting IMU (no LiDAR)
};

// An accepted loop as snapshots draw it: the two keyframes' positions on the causal odometry
// trajectory (world frame, m), older first.
struct LoopEdge {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  Eigen::Vector3d to = Eigen::Vector3d::Zero();
};

struct OdometrySnapshot {
  std::uint64_t version = 0;
  common::Timestamp stamp = 0;          // sensor time of the newest processed scan
  std::int64_t scans_processed = 0;
  Health health = Health::kInitializing;
  common::NavState state;               // newest estimate
  // Shared chunks: a snapshot shares what earlier ones hold (common/shared_chunks.hpp).
  common::PoseChunks trajectory;   // IMU-frame poses at scan ends, decimated
  common::PoseChunks keyframes;    // decimated the same way
  common::PointChunks map_points;  // world frame, a voxel sample
  std::map<std::string, StageTiming> stage_timings;
  std::vector<CameraHealth> cameras;
  VioStatus vio;
  // lio.loop_closure: the accepted loops so far. While running, the loop closure's thread may
  // be a keyframe or two behind; a run's final snapshot has them all.
  std::vector<LoopEdge> loops;
};

}  // namespace emvlio::odometry
