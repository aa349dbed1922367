#pragma once
// The paper's LIO for one scan, as one call that returns what every stage did:
//   IMU prediction -> deskew, range image, noise removal, features -> scan-to-map from the
//   initial guess (NNS condition; ikd-Tree or kd-tree map) -> IMU smoother -> map update.
// It decides nothing about health: the Odometry facade reads the result and says what to do
// (odometry/health_monitor.hpp). Synchronous and deterministic.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "estimator/backend/fixed_lag_smoother.hpp"
#include "estimator/common/pose_table.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/imu/imu_buffer.hpp"
#include "estimator/imu/preintegration.hpp"
#include "estimator/lidar/lidar_frontend.hpp"
#include "estimator/odometry/loop_closure_worker.hpp"
#include "estimator/odometry/estimator_params.hpp"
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

struct ImuPrediction {
  common::NavState state;              // propagated to the scan end
  common::PoseTable poses;             // T_world_imu over the scan (what deskew reads)
  imu::Preintegration preintegration;  // from the previous state to the scan end, at its bias
};

// Propagates `from` through the buffered IMU to scan_end, with a pose per IMU sample from
// min(from.stamp, scan_start) on (a scan starting before `from` holds its pose there).
ImuPrediction predict_imu(const imu::ImuBuffer& imu, const common::NavState& from,
                          common::Timestamp scan_start, common::Timestamp scan_end,
                          const common::ImuParams& imu_params, const Eigen::Vector3d& gravity);

struct MatchVerdict {
  bool trusted = false;
  std::string reason;  // why not, when not trusted
};

// Stage times of one scan [ms]; the ScanReport fields of the same names.
struct LioStageTimes {
  double prehandle_ms = 0.0, prehandle_cpu_ms = 0.0;
  double keyframe_extraction_ms = 0.0;
  double optimization_cpu_ms = 0.0;
  double smoother_ms = 0.0;
  double map_update_ms = 0.0;
  double mapping_cpu_ms = 0.0;  // incl. the maps' rebuild threads since the previous scan
};

struct LioScanResult {
  common::Timestamp stamp = 0;  // scan end
  bool first_scan = false;      // it made the map: no match, no smoother step
  common::NavState predicted;
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  bool guess_from_provider = false;
  lidar::FrontendResult frontend;
  std::optional<registration::ScanMatchResult> match;
  MatchVerdict verdict;
  // The pose the smoother was given: the match when trusted, else the guess.
  Eigen::Isometry3d measured = Eigen::Isometry3d::Identity();
  std::optional<backend::SmootherResult> smoother;
  bool keyframe = false;
  LioStageTimes times;
};

class LioPipeline {
 public:
  LioPipeline(const EstimatorParams& params, const common::RigParams& rig);

  // One scan whose end the IMU covers, from the newest estimate `state`.
  LioScanResult process(const common::LidarScan& scan, common::Timestamp scan_end,
                        const imu::ImuBuffer& imu, const common::NavState& state,
                        InitialGuessProvider* guess_provider);
  // Restarts the smoother at `state` (re-initialization); the map is kept.
  void restart(const common::NavState& state) { smoother_.initialize(state); }

  // The feature clouds of the last scan (IMU frame at its end).
  const lidar::FeatureCloud& features() const { return features_; }
  // The last scan deskewed (LiDAR frame at its end), for the visual depth window.
  const common::LidarScan& deskewed() const { return frontend_.deskewed(); }
  // Every map point (world frame), for map.pcd.
  common::PointVector map_points() const { return map_.all_points(); }
  std::size_t keyframe_count() const { return map_.keyframes().size(); }
  // Points and bytes held by the scan-matching maps (both feature kinds).
  std::size_t map_size() const { return map_.planar_map().size() + map_.edge_map().size(); }
  std::size_t map_bytes() const { return map_.planar_map().memory_bytes() + map_.edge_map().memory_bytes(); }
  // CPU time [ms] of the maps' own threads so far (the ikd-Tree's rebuild worker).
  double map_worker_cpu_ms() const;
  // The keyframes' pose graph and loops once every keyframe went through them (waits for the
  // loop closure's thread); null unless lio.loop_closure.enabled.
  const LoopClosure* loop_closure() const { return loop_closure_ ? &loop_closure_->drained() : nullptr; }
  // CPU time [ms] of the loop closure's thread so far.
  double loop_closure_cpu_ms() const { return loop_closure_ ? loop_closure_->cpu_ms() : 0.0; }
  std::size_t loop_closure_backlog() const { return loop_closure_ ? loop_closure_->backlog() : 0; }
  // The loops accepted so far, without waiting for the loop closure's thread.
  std::vector<LoopEdge> loop_edges() const {
    return loop_closure_ ? loop_closure_->accepted_loops() : std::vector<LoopEdge>{};
  }

 private:
  void close_loops(const LioScanResult& r, const Eigen::Isometry3d& T_world_imu);
  MatchVerdict judge(const registration::ScanMatchResult& match, const Eigen::Isometry3d& guess) const;
  void match_and_smooth(LioScanResult& r, const imu::Preintegration& preintegration);

  EstimatorParams params_;
  common::RigParams rig_;
  Eigen::Vector3d gravity_;
  lidar::LidarFrontend frontend_;
  lidar::FeatureCloud features_;
  registration::ScanMatcher matcher_;
  registration::KeyframeMap map_;
  backend::FixedLagSmoother smoother_;
  std::unique_ptr<LoopClosureWorker> loop_closure_;
  bool map_empty_ = true;
  double map_worker_cpu_ms_seen_ = 0.0;
};

}  // namespace emvlio::odometry
