#pragma once
// The odometry's visual part so far: the multi-camera frontend fed frame sets, the window of
// recent deskewed LiDAR scans (world frame) it takes depth from, and per-camera statistics of
// the run. Only built when the run has cameras, so a LiDAR-only run is untouched by it.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "estimator/common/measurements.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/odometry/odometry_snapshot.hpp"
#include "estimator/vision/multi_camera_frontend.hpp"

namespace emvlio::odometry {

// One camera over the run (stats.json's cameras list).
struct CameraRunStats {
  std::string camera_id;
  std::int64_t images = 0;
  std::int64_t features = 0;    // summed over its images
  std::int64_t with_depth = 0;  // summed over its images
  std::int64_t ok_frames = 0, degraded_frames = 0, blind_frames = 0;  // frame sets, by health
  double mean_tracked_features() const { return images ? static_cast<double>(features) / images : 0.0; }
  double depth_fraction() const { return features ? static_cast<double>(with_depth) / features : 0.0; }
};

// T_world_imu at a time (IMU clock), when the estimator has one.
using PoseAt = std::function<std::optional<Eigen::Isometry3d>(common::Timestamp)>;

class VisualStage {
 public:
  VisualStage(const vision::VisionParams& params, std::vector<common::CameraParams> cameras);

  // One image: the frame sets it completes go through the frontend. Returns the tracking time
  // of each image of those sets [ms] (the "frontend" stage, per image).
  std::vector<double> add_image(const common::CameraImage& image, const PoseAt& pose_at);
  // Closes the open frame set at the end of input.
  std::vector<double> finish(const PoseAt& pose_at);
  // A deskewed scan (LiDAR frame at its end) placed in the world by T_world_lidar.
  void add_scan(const common::LidarScan& deskewed, const Eigen::Isometry3d& T_world_lidar);

  const std::vector<CameraRunStats>& stats() const { return stats_; }
  double worker_cpu_ms() const { return frontend_.worker_cpu_ms(); }
  std::vector<CameraHealth> health() const;
  // The newest frame set's observations (empty before the first).
  const vision::FrameSetResult& last() const { return last_; }
  // Keep every processed set for take_completed() (only when a VIO consumes them).
  void keep_completed(bool keep) { keep_completed_ = keep; }
  // The frame sets processed since the last call, in time order (for the VIO).
  std::vector<vision::FrameSetResult> take_completed() { return std::exchange(completed_, {}); }
  // IMU time of a set: its stamp plus the first camera's clock offset (t_imu = t_cam + offset).
  common::Timestamp imu_time(const vision::FrameSetResult& set) const;

 private:
  std::vector<double> run(const vision::FrameSet& set, const PoseAt& pose_at);

  vision::VisionParams params_;
  vision::MultiCameraFrontend frontend_;
  vision::FrameSetAssembler assembler_;
  vision::LidarPointWindow window_;
  std::vector<CameraRunStats> stats_;
  vision::FrameSetResult last_;
  std::vector<vision::FrameSetResult> completed_;
  bool keep_completed_ = false;
};

}  // namespace emvlio::odometry
