#pragma once
// The run loop shared by `emvlio run`, `emvlio bench lio`, server jobs and the integration
// tests: measurements from a source into the Odometry, scan reports out to an observer
// (progress, snapshots, cancellation, pacing). Reading the source (decoding, simulation) is
// timed apart from the estimator, so real_time_factor = data duration / estimator wall time.
#include <map>
#include <string>
#include <vector>

#include "estimator/common/nav_state.hpp"
#include "estimator/io/g2o_io.hpp"
#include "estimator/io/sequence_source.hpp"
#include "estimator/odometry/estimator_params.hpp"
#include "estimator/odometry/odometry.hpp"

namespace emvlio::runner {

// What stats.json keeps of one scan (a compact row: an hour at 10 Hz is 36k of them).
struct ScanRow {
  common::Timestamp stamp = 0;
  std::int32_t points_before_noise_removal = 0;
  std::int32_t points_after_noise_removal = 0;
  std::int32_t edge_points = 0;
  std::int32_t planar_points = 0;
  std::int32_t iterations = 0;
  std::int32_t nns_calls = 0;
  std::int64_t knn_queries = 0;
  std::int64_t knn_reuses = 0;
  std::int32_t correspondences = 0;
  bool degenerate = false;
  std::string match_status;
  float inlier_fraction = 0;
  float min_relative_eigenvalue = 0;
  bool keyframe = false;
  bool guess_from_provider = false;
  odometry::Health health = odometry::Health::kOk;
  std::string event;
};

ScanRow row_of(const odometry::ScanReport& report);

struct RunProgress {
  std::int64_t scans = 0;         // processed so far (without a LiDAR: VIO poses so far)
  double sensor_time_s = 0.0;     // since the first measurement
  double fraction = 0.0;          // of the input's span (0 when the span is unknown)
  double estimator_wall_s = 0.0;  // inside the estimator so far
  odometry::Health health = odometry::Health::kInitializing;
};

// Where the per-scan rows go as the run makes them (the run keeps none of them in memory).
class ScanSink {
 public:
  virtual ~ScanSink() = default;
  virtual void add(const ScanRow& row) = 0;
};

// Per-scan quantities summarized in bounded memory (streaming quantiles; count and mean exact):
// over every scan "points_before_noise_removal", "points_after_noise_removal", "features";
// over the scans that ran scan matching the same names prefixed "matched.", and
// "matched.edge_points", "matched.planar_points", "iterations", "nns_calls", "knn_queries", "knn_reuses".
class PerScanStats {
 public:
  void add(const ScanRow& row);
  // Median and p95 rounded to whole numbers: every quantity is a count, and the 0.5 % bins
  // then give small counts exactly.
  odometry::StageTiming summary(const std::string& name) const;
  double mean(const std::string& name) const { return summary(name).mean_ms; }

 private:
  odometry::StageStats stats_;
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // Before each measurement is fed (pacing, cancellation: throw to stop the run).
  virtual void before_measurement(common::Timestamp /*stamp*/) {}
  // After a measurement that completed scans: their reports, in time order. After one that
  // gave the trajectory VIO poses (a run without a LiDAR, or a LiDAR outage), with no reports.
  virtual void on_scans(const std::vector<odometry::ScanReport>& /*reports*/,
                        const odometry::Odometry& /*odometry*/, const RunProgress& /*progress*/) {}
  // After each measurement was fed and its scans reported (the server's camera panels look at
  // the frontend's newest frame set here).
  virtual void after_measurement(const io::Measurement& /*measurement*/, const odometry::Odometry& /*odometry*/) {}
  // After the last measurement and Odometry::finish, before the result is assembled.
  virtual void on_finish(const odometry::Odometry& /*odometry*/) {}
};

struct RunResult {
  common::Trajectory trajectory;  // IMU frame at every scan end
  std::map<std::string, std::int64_t> vio_resets_by_reason;  // why the VIO reset, counted
  common::Trajectory vio_trajectory;  // the VIO's IMU pose at every solved frame set (with cameras)
  // lio.loop_closure: the trajectory through the pose graph's corrections, and the loops.
  bool loop_closure = false;
  common::Trajectory optimized_trajectory;
  std::vector<odometry::LoopRecord> loops;
  io::G2oGraph pose_graph;                  // keyframes at their odometry poses, every edge
  common::PointVector optimized_map_points;  // keyframe features at corrected poses
  std::vector<double> loop_solve_ms;         // wall time of each pose-graph solve
  double loop_search_ms = 0.0;               // wall time finding and verifying candidates
  PerScanStats per_scan;
  std::map<std::string, odometry::StageTiming> stages;
  odometry::OdometryCounters counters;
  std::vector<odometry::CameraRunStats> cameras;  // the visual frontend, per camera
  io::SourceStats source;
  odometry::Health final_health = odometry::Health::kInitializing;
  std::string failure;            // why the estimator gave up, when final_health is failed
  double data_duration_s = 0.0;   // first to last measurement stamp
  double estimator_wall_s = 0.0;  // inside Odometry::process / finish
  double source_wall_s = 0.0;     // inside SequenceSource::next
  double real_time_factor = 0.0;  // data_duration_s / estimator_wall_s
  // CPU time of the estimator: the calling thread inside Odometry::process / finish plus the
  // maps' rebuild workers and the visual frontend's workers (not OpenCV's own pool inside
  // them), not a source's own threads (differs from wall time when the
  // machine is shared: the figure to compare across loads), and data duration / that.
  double estimator_cpu_s = 0.0;
  double cpu_real_time_factor = 0.0;
  common::PointVector map_points;  // world frame, every map point
  std::shared_ptr<const odometry::OdometrySnapshot> final_snapshot;
};

// Runs the estimator over the whole source. `span` is the input's [start, end] for progress
// ({0, 0}: unknown); each scan's row goes to `scans` when given. Exceptions from the source,
// the estimator, the observer or the sink propagate.
RunResult run_estimator(io::SequenceSource& source, const odometry::EstimatorParams& params,
                        const std::vector<common::CameraParams>& cameras,
                        RunObserver* observer = nullptr,
                        std::pair<common::Timestamp, common::Timestamp> span = {0, 0},
                        ScanSink* scans = nullptr);

}  // namespace emvlio::runner
