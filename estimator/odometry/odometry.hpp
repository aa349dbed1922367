#pragma once
// The estimator: time-ordered measurements in, poses, map and statistics out. One LiDAR scan
// runs the paper's LIO pipeline (Odometry::process_scan reads like it):
//   IMU propagation -> deskew -> range image -> noise removal -> features
//   -> scan-to-map (NNS condition; ikd-Tree or kd-tree map) -> IMU smoother -> map update.
// Synchronous and deterministic: no threads, no I/O, nothing calls back into the host.
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimator/backend/fixed_lag_smoother.hpp"
#include "estimator/common/measurements.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/imu/imu_buffer.hpp"
#include "estimator/imu/propagation.hpp"
#include "estimator/lidar/lidar_frontend.hpp"
#include "estimator/odometry/estimator_params.hpp"
#include "estimator/odometry/odometry_snapshot.hpp"
#include "estimator/odometry/scan_report.hpp"
#include "estimator/odometry/stage_stats.hpp"
#include "estimator/registration/keyframe_map.hpp"
#include "estimator/registration/scan_matcher.hpp"

namespace emvlio::odometry {

// The VIO seam: an initial guess for scan matching at a scan end (T_world_imu), or nothing
// to use the IMU prediction. Called synchronously from process(); must be deterministic.
class InitialGuessProvider {
 public:
  virtual ~InitialGuessProvider() = default;
  virtual std::optional<Eigen::Isometry3d> initial_guess(common::Timestamp scan_end) = 0;
};

class Odometry {
 public:
  // `cameras` are the rig cameras this run uses (empty: LIO only). They are kept as a list for
  // the VIO; the LIO ignores images.
  Odometry(const EstimatorParams& params, const common::RigParams& rig,
           std::vector<common::CameraParams> cameras = {});
  ~Odometry();
  Odometry(const Odometry&) = delete;
  Odometry& operator=(const Odometry&) = delete;

  // Each returns the number of scans that completed (a scan waits until the IMU covers its
  // end). Measurements must come in time order; an out-of-order IMU sample is counted and
  // ignored.
  int process(const common::ImuSample& imu);
  int process(const common::LidarScan& scan);
  int process(const common::CameraImage& image);
  // Processes scans still waiting for IMU (holding the newest reading); call at end of input.
  int finish();

  void set_initial_guess_provider(InitialGuessProvider* provider) { guess_provider_ = provider; }

  Health health() const { return health_; }
  const common::NavState& state() const { return state_; }
  const std::vector<common::StampedPose>& trajectory() const { return trajectory_; }
  const std::vector<ScanReport>& reports() const { return reports_; }
  const StageStats& stage_stats() const { return stage_stats_; }
  const OdometryCounters& counters() const { return counters_; }
  // CPU time [ms] of the maps' own threads so far (the ikd-Tree's rebuild worker).
  double map_worker_cpu_ms() const;
  // Every map point (world frame), for map.pcd.
  map::PointVector map_points() const;
  // An immutable copy for the host (version increases with every processed scan).
  std::shared_ptr<const OdometrySnapshot> snapshot() const;

 private:
  bool try_initialize(const common::LidarScan& scan);
  void process_scan(const common::LidarScan& scan);
  void predict(common::Timestamp scan_start, common::Timestamp scan_end);
  Eigen::Isometry3d initial_guess(common::Timestamp scan_end) const;
  bool accept_match(const registration::ScanMatchResult& match, const Eigen::Isometry3d& guess,
                    ScanReport& report) const;
  void fuse(const Eigen::Isometry3d& T_world_imu, bool trusted, ScanReport& report);
  void reinitialize(const Eigen::Isometry3d& T_world_imu, const std::string& why,
                    ScanReport& report);
  void record(ScanReport report);
  int drain(bool force);

  EstimatorParams params_;
  common::RigParams rig_;
  std::vector<common::CameraParams> cameras_;
  Eigen::Vector3d gravity_;
  InitialGuessProvider* guess_provider_ = nullptr;

  imu::ImuBuffer imu_;
  std::deque<common::LidarScan> pending_;
  lidar::LidarFrontend frontend_;
  lidar::FeatureCloud features_;
  registration::ScanMatcher matcher_;
  registration::KeyframeMap map_;
  backend::FixedLagSmoother smoother_;

  // Scratch of the current scan, reused.
  std::vector<imu::ImuInterval> intervals_;
  common::PoseTable poses_;
  imu::Preintegration preintegration_;
  common::NavState predicted_;

  bool initialized_ = false;
  bool map_empty_ = true;
  Health health_ = Health::kInitializing;
  int consecutive_bad_ = 0;
  common::NavState state_;
  std::vector<common::StampedPose> trajectory_;
  std::vector<ScanReport> reports_;
  StageStats stage_stats_;
  OdometryCounters counters_;
  std::uint64_t version_ = 0;
  double map_worker_cpu_ms_seen_ = 0.0;  // of the ikd-Tree rebuild threads, already reported
};

}  // namespace emvlio::odometry
