#pragma once
// The estimator the host drives: time-ordered measurements in, per-scan reports, snapshots,
// the map and statistics out. A scan waits in the MeasurementSync until the IMU covers its
// end, runs through the LioPipeline (the paper's LIO), and the HealthMonitor decides what
// its outcome means; the RunRecord keeps what snapshots show, bounded in memory.
// Synchronous and deterministic: no threads, no I/O, nothing calls back into the host.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "estimator/common/measurements.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/odometry/estimator_params.hpp"
#include "estimator/odometry/health_monitor.hpp"
#include "estimator/odometry/lio_pipeline.hpp"
#include "estimator/odometry/measurement_sync.hpp"
#include "estimator/odometry/odometry_snapshot.hpp"
#include "estimator/odometry/run_record.hpp"
#include "estimator/odometry/scan_report.hpp"
#include "estimator/odometry/visual_stage.hpp"
#include "estimator/odometry/vio_stage.hpp"

namespace emvlio::odometry {

struct MemoryFootprint {
  std::size_t map_points = 0;         // in the scan-matching maps
  std::size_t map_bytes = 0;          // their own estimate of what they hold
  std::size_t keyframes = 0;
  std::size_t map_sample_points = 0;  // the snapshot's map sample
  std::size_t trajectory_sample_poses = 0;
};

class Odometry {
 public:
  // `cameras` are the rig cameras this run uses (empty: LIO only). With cameras, images go
  // through the visual frontend (VisualStage); the LIO does not read them.
  Odometry(const EstimatorParams& params, const common::RigParams& rig,
           std::vector<common::CameraParams> cameras = {});

  // Each returns the reports of the scans that completed with this measurement (a scan waits
  // until the IMU covers its end), in time order. Measurements must come in time order; an
  // out-of-order IMU sample is counted and ignored.
  std::vector<ScanReport> process(const common::ImuSample& imu);
  std::vector<ScanReport> process(const common::LidarScan& scan);
  std::vector<ScanReport> process(const common::CameraImage& image);
  // Processes scans still waiting for IMU (holding the newest reading); call at end of input.
  std::vector<ScanReport> finish();

  // The VIO's poses (T_world_imu at each solved frame set) since the last call, in time order
  // (empty without the VIO): the run layer writes them as vio_trajectory.tum.
  std::vector<common::StampedPose> take_vio_poses() { return std::exchange(vio_poses_, {}); }
  // The trajectory's poses that come from the VIO, since the last call, in time order: every
  // solved frame set's without a LiDAR; with one, those of a LiDAR outage
  // (lio.health.lidar_outage_s without a scan while the VIO tracks), moved into the LIO's
  // world with the offset of the two at the last scan. Later than any scan report returned
  // by the same call.
  std::vector<common::StampedPose> take_vio_trajectory_poses() { return std::exchange(vio_trajectory_poses_, {}); }
  // The VIO's resets by reason (empty without the VIO).
  std::map<std::string, std::int64_t> vio_resets_by_reason() const {
    return vio_ ? vio_->counters().resets_by_reason : std::map<std::string, std::int64_t>{};
  }

  void set_initial_guess_provider(InitialGuessProvider* provider) { guess_provider_ = provider; }

  // With a LiDAR, the LIO's health. Without one (the VIO alone): initializing until the VIO
  // solves a frame set, ok while it does, reinitializing after it failed until it does again.
  // During a LiDAR outage bridged by the VIO: degraded.
  Health health() const {
    if (!lidar_present_) return vio_only_health();
    return in_outage_ && health_ == Health::kOk ? Health::kDegraded : health_;
  }
  // Why the estimator gave up ("" unless health() is failed).
  const std::string& failure() const { return failure_; }
  const StageStats& stage_stats() const { return record_.stage_stats(); }
  const OdometryCounters& counters() const { return record_.counters(); }
  // CPU time [ms] of the maps' own threads so far (the ikd-Tree's rebuild worker).
  double map_worker_cpu_ms() const { return lio_.map_worker_cpu_ms(); }
  // The keyframes' pose graph and loops, after every keyframe went through them (waits for
  // the loop closure's thread); null unless lio.loop_closure.enabled.
  const LoopClosure* loop_closure() const { return lio_.loop_closure(); }
  // CPU time [ms] of the loop closure's thread so far.
  double loop_closure_cpu_ms() const { return lio_.loop_closure_cpu_ms(); }
  // Keyframes handed to the loop closure's thread and not yet done (0 without it).
  std::size_t loop_closure_backlog() const { return lio_.loop_closure_backlog(); }
  // CPU time [ms] of the visual frontend's worker threads so far (0 without cameras).
  double frontend_worker_cpu_ms() const { return visual_ ? visual_->worker_cpu_ms() : 0.0; }
  // Every map point (world frame), for map.pcd.
  common::PointVector map_points() const { return lio_.map_points(); }
  // What the estimator holds now, for soak measurements.
  MemoryFootprint footprint() const;
  // Per-camera statistics of the visual frontend (empty without cameras).
  std::vector<CameraRunStats> camera_stats() const;
  // The newest frame set's observations, or nullptr without cameras.
  const vision::FrameSetResult* last_frame_set() const { return visual_ ? &visual_->last() : nullptr; }
  // An immutable copy for the host (version increases with every processed scan). Its size,
  // and so its cost, is capped by the snapshot params, however long the run.
  std::shared_ptr<const OdometrySnapshot> snapshot() const;

 private:
  std::vector<ScanReport> drain(bool force);
  bool try_initialize(const common::LidarScan& scan);
  ScanReport process_scan(const TimedScan& scan);
  void count_verdict(registration::ScanMatchStatus status);
  void apply(const HealthDecision& decision, const LioScanResult& r, ScanReport& report);
  common::NavState reinitialized_state(const Eigen::Isometry3d& T_world_imu,
                                       common::Timestamp stamp) const;
  void add_keyframe_to_map_sample(const Eigen::Isometry3d& T_world_imu);
  std::optional<Eigen::Isometry3d> pose_at(common::Timestamp t) const;
  void record_frontend_times(const std::vector<double>& ms);
  void run_vio();
  bool start_from_vio(common::Timestamp stamp);
  void copy_vio_counters();
  std::optional<common::NavState> lio_state_at(common::Timestamp t) const;
  common::NavState propagated_to(common::Timestamp t) const;
  std::optional<Eigen::Isometry3d> vio_guess(common::Timestamp scan_end) const;
  Health vio_only_health() const;
  std::optional<common::StampedPose> bridge_outage(common::Timestamp t);
  void hand_back_from_vio(common::Timestamp scan_start);

  // The VIO as the LIO's initial-guess provider (when the host sets none).
  struct VioGuess : InitialGuessProvider {
    const Odometry* odometry = nullptr;
    std::optional<Eigen::Isometry3d> initial_guess(common::Timestamp scan_end) override {
      return odometry->vio_guess(scan_end);
    }
  };

  EstimatorParams params_;
  double gravity_mps2_;
  bool lidar_present_;
  std::vector<common::CameraParams> cameras_;
  MeasurementSync sync_;
  LioPipeline lio_;
  HealthMonitor health_monitor_;
  RunRecord record_;
  InitialGuessProvider* guess_provider_ = nullptr;
  Eigen::Isometry3d T_imu_lidar_;
  std::unique_ptr<VisualStage> visual_;  // only when the run has cameras
  std::unique_ptr<VioStage> vio_;        // only with cameras and vio.enabled
  VioGuess vio_guess_provider_;
  std::vector<common::StampedPose> vio_poses_;
  std::vector<common::StampedPose> vio_trajectory_poses_;
  bool in_outage_ = false;
  bool handing_back_ = false;  // the next scan is the first after an outage
  Eigen::Isometry3d T_lio_vio_ = Eigen::Isometry3d::Identity();  // LIO world <- VIO world, during an outage

  bool initialized_ = false;
  Health health_ = Health::kInitializing;
  std::string failure_;
  common::NavState state_;
  std::optional<common::StampedPose> last_pose_;  // of the newest report
};

}  // namespace emvlio::odometry
