#pragma once
// The multi-camera visual frontend: one FeatureTracker per camera of the list (any length),
// run in parallel on a small pool, a health per camera and frame, and LiDAR depth where the
// window has it. The output of a frame set is what the sliding-window estimator consumes.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "estimator/common/measurements.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/vision/camera_health.hpp"
#include "estimator/vision/depth_association.hpp"
#include "estimator/vision/feature_tracker.hpp"
#include "estimator/vision/frontend_params.hpp"
#include "estimator/vision/task_pool.hpp"

namespace emvlio::vision {

// What one camera saw in one frame set.
struct CameraObservations {
  std::string camera_id;
  std::uint32_t camera_index = 0;
  bool has_image = false;
  common::Timestamp stamp = 0;  // the image's own stamp (camera clock)
  CameraVerdict health;
  std::vector<Feature> features;  // none when blind
  int tracked = 0;                // carried over from the previous image
  int with_depth = 0;
  double track_ms = 0.0;          // this camera's tracking time (wall, its worker)
};

struct FrameSetResult {
  common::Timestamp stamp = 0;  // the set's stamp: its first image's
  std::vector<CameraObservations> cameras;  // in camera order, one per camera
};

// The images of one stamp: one slot per camera, empty where it sent none.
struct FrameSet {
  common::Timestamp stamp = 0;
  std::vector<std::optional<common::CameraImage>> images;
};

// Where the cameras were, for the depth association: T_world_imu at the set's stamp.
struct DepthInput {
  const LidarPointWindow* window = nullptr;
  Eigen::Isometry3d T_world_imu = Eigen::Isometry3d::Identity();
};

class MultiCameraFrontend {
 public:
  // Throws std::invalid_argument for an empty list, repeated ids or a bad camera model.
  MultiCameraFrontend(std::vector<common::CameraParams> cameras, const VisionParams& params);

  const std::vector<common::CameraParams>& cameras() const { return cameras_; }

  // Tracks every camera of the set (in parallel), judges its health, then associates depth
  // when `depth` has a window. Deterministic whatever the thread timing.
  FrameSetResult process(const FrameSet& set, const DepthInput& depth = {});
  // CPU time of the pool's worker threads so far [ms] (the caller's own thread not included).
  double worker_cpu_ms() const { return pool_.worker_cpu_ms(); }

 private:
  CameraObservations process_camera(std::size_t i, const std::optional<common::CameraImage>& image);

  std::vector<common::CameraParams> cameras_;
  VisionParams params_;
  std::vector<FeatureTracker> trackers_;
  std::vector<std::vector<std::uint8_t>> last_pixels_;  // for the frozen test
  TaskPool pool_;
};

// Groups a time-ordered image stream into frame sets: images within the tolerance of the open
// set's stamp join it; a set is released when every camera has delivered, or when an image
// beyond the tolerance (or finish()) closes it.
class FrameSetAssembler {
 public:
  FrameSetAssembler(const std::vector<common::CameraParams>& cameras, double tolerance_fraction);
  // The sets this image completes or closes (0, 1 or 2), in time order. Images of unknown
  // cameras are ignored (counted).
  std::vector<FrameSet> push(const common::CameraImage& image);
  std::optional<FrameSet> finish();
  std::int64_t ignored() const { return ignored_; }

 private:
  std::vector<std::string> ids_;
  common::Timestamp tolerance_ns_;
  std::optional<FrameSet> open_;
  int filled_ = 0;
  std::int64_t ignored_ = 0;
};

}  // namespace emvlio::vision
