#pragma once
// Runs the estimator over a SequenceSource and gathers what `emvlio run`, `emvlio bench lio`
// and the integration tests report. Reading the source (decoding, simulation) is timed apart
// from the estimator, so real_time_factor = data duration / estimator wall time.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "estimator/io/sequence_source.hpp"
#include "estimator/odometry/estimator_params.hpp"
#include "estimator/odometry/odometry.hpp"

namespace emvlio::tools {

struct LioRunResult {
  std::vector<common::StampedPose> trajectory;  // IMU frame at every scan end
  std::vector<odometry::ScanReport> reports;
  std::map<std::string, odometry::StageTiming> stages;
  odometry::OdometryCounters counters;
  io::SourceStats source;
  odometry::Health final_health = odometry::Health::kInitializing;
  double data_duration_s = 0.0;   // first to last measurement stamp
  double estimator_wall_s = 0.0;  // inside Odometry::process / finish
  double source_wall_s = 0.0;     // inside SequenceSource::next
  double real_time_factor = 0.0;  // data_duration_s / estimator_wall_s
  // CPU time of the estimator: the calling thread inside Odometry::process / finish plus the
  // maps' rebuild workers, not a source's own threads (differs from wall time when the
  // machine is shared: the figure to compare across loads), and data duration / that.
  double estimator_cpu_s = 0.0;
  double cpu_real_time_factor = 0.0;
  map::PointVector map_points;    // world frame, every map point
};

// Called after every processed scan: scans done, sensor time since the first measurement [s],
// estimator wall time so far [s], health.
using ProgressFn = std::function<void(std::int64_t scans, double sensor_time_s,
                                      double estimator_wall_s, odometry::Health health)>;

LioRunResult run_lio(io::SequenceSource& source, const odometry::EstimatorParams& params,
                     const std::vector<common::CameraParams>& cameras,
                     const ProgressFn& progress = {});

// stats.json: per stage count/mean/median/p95 ms, points per scan before and after noise
// removal, iterations and NNS calls per scan, real-time factor, counters, health.
std::string stats_to_json(const LioRunResult& result);

// Mean of a per-scan quantity over the scans that ran scan matching (all scans for sizes).
double mean_over_scans(const std::vector<odometry::ScanReport>& reports,
                       double (*field)(const odometry::ScanReport&), bool matched_only);

}  // namespace emvlio::tools
