#include "tools/lio_runner.hpp"

#include <chrono>
#include <variant>

#include <nlohmann/json.hpp>

#include "estimator/common/cpu_clock.hpp"

namespace emvlio::tools {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
// The estimator runs on this thread, apart from the maps' rebuild workers (added at the end);
// a source's own threads (the simulator's LiDAR worker) are not counted.
double thread_cpu_s() { return 1e-9 * static_cast<double>(common::thread_cpu_ns()); }
}  // namespace

LioRunResult run_lio(io::SequenceSource& source, const odometry::EstimatorParams& params,
                     const std::vector<common::CameraParams>& cameras, const ProgressFn& progress) {
  LioRunResult out;
  odometry::Odometry odo(params, source.rig(), cameras);
  common::Timestamp first = 0, last = 0;
  bool any = false;
  for (;;) {
    auto t0 = Clock::now();
    std::optional<io::Measurement> m = source.next();
    out.source_wall_s += seconds_since(t0);
    if (!m) break;
    const common::Timestamp stamp = io::stamp_of(*m);
    if (!any) first = stamp;
    any = true;
    last = std::max(last, stamp);
    t0 = Clock::now();
    const double c0 = thread_cpu_s();
    const int done = std::visit([&odo](const auto& x) { return odo.process(x); }, *m);
    out.estimator_cpu_s += thread_cpu_s() - c0;
    out.estimator_wall_s += seconds_since(t0);
    if (done > 0 && progress)
      progress(odo.counters().scans_processed, common::to_seconds(stamp - first),
               out.estimator_wall_s, odo.health());
  }
  const auto t0 = Clock::now();
  const double c0 = thread_cpu_s();
  odo.finish();
  out.estimator_cpu_s += thread_cpu_s() - c0;
  out.estimator_wall_s += seconds_since(t0);
  out.estimator_cpu_s += 1e-3 * odo.map_worker_cpu_ms();
  out.trajectory = odo.trajectory();
  out.reports = odo.reports();
  out.stages = odo.stage_stats().summaries();
  out.counters = odo.counters();
  out.source = source.stats();
  out.final_health = odo.health();
  out.data_duration_s = any ? common::to_seconds(last - first) : 0.0;
  out.real_time_factor = out.estimator_wall_s > 0 ? out.data_duration_s / out.estimator_wall_s : 0;
  out.cpu_real_time_factor = out.estimator_cpu_s > 0 ? out.data_duration_s / out.estimator_cpu_s : 0;
  out.map_points = odo.map_points();
  return out;
}

double mean_over_scans(const std::vector<odometry::ScanReport>& reports,
                       double (*field)(const odometry::ScanReport&), bool matched_only) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& r : reports) {
    if (matched_only && r.iterations == 0) continue;
    sum += field(r);
    ++n;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

namespace {
nlohmann::json timing_json(const odometry::StageTiming& t) {
  return {{"count", t.count}, {"mean_ms", t.mean_ms}, {"median_ms", t.median_ms},
          {"p95_ms", t.p95_ms}};
}

nlohmann::json summary_json(std::vector<double> v) {
  const odometry::StageTiming s = odometry::summarize(std::move(v));  // same statistics
  return {{"mean", s.mean_ms}, {"median", s.median_ms}, {"p95", s.p95_ms}};
}
}  // namespace

std::string stats_to_json(const LioRunResult& r) {
  nlohmann::json j;
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [name, t] : r.stages) stages[name] = timing_json(t);
  j["stages"] = stages;
  std::vector<double> before, after, features, iterations, nns_calls, knn;
  std::vector<nlohmann::json> scans;
  for (const auto& s : r.reports) {
    before.push_back(static_cast<double>(s.points_projected));
    after.push_back(static_cast<double>(s.points_after_noise_removal));
    features.push_back(static_cast<double>(s.edge_points + s.planar_points));
    if (s.iterations > 0) {
      iterations.push_back(s.iterations);
      nns_calls.push_back(s.nns_calls);
      knn.push_back(static_cast<double>(s.knn_queries));
    }
    nlohmann::json e = {{"stamp_ns", s.stamp},
                        {"points_before_noise_removal", s.points_projected},
                        {"points_after_noise_removal", s.points_after_noise_removal},
                        {"edge_points", s.edge_points},
                        {"planar_points", s.planar_points},
                        {"iterations", s.iterations},
                        {"nns_calls", s.nns_calls},
                        {"correspondences", s.correspondences},
                        {"degenerate", s.degenerate},
                        {"keyframe", s.keyframe},
                        {"health", odometry::health_name(s.health)}};
    if (!s.event.empty()) e["event"] = s.event;
    scans.push_back(std::move(e));
  }
  j["points_per_scan"] = {{"before_noise_removal", summary_json(before)},
                          {"after_noise_removal", summary_json(after)},
                          {"features", summary_json(features)}};
  j["iterations_per_scan"] = summary_json(iterations);
  j["nns_calls_per_scan"] = summary_json(nns_calls);
  j["knn_queries_per_scan"] = summary_json(knn);
  j["data_duration_s"] = r.data_duration_s;
  j["estimator_wall_s"] = r.estimator_wall_s;
  j["input_wall_s"] = r.source_wall_s;
  j["real_time_factor"] = r.real_time_factor;
  j["estimator_cpu_s"] = r.estimator_cpu_s;
  j["cpu_real_time_factor"] = r.cpu_real_time_factor;
  const auto& c = r.counters;
  j["counters"] = {{"imu_samples", c.imu_samples},
                   {"imu_out_of_order", c.imu_out_of_order},
                   {"scans_received", c.scans_received},
                   {"scans_processed", c.scans_processed},
                   {"scans_skipped_initializing", c.scans_skipped_initializing},
                   {"scans_degraded", c.scans_degraded},
                   {"camera_images", c.camera_images},
                   {"reinitializations", c.reinitializations},
                   {"static_initialization", c.static_initialization}};
  j["source"] = {{"imu_samples", r.source.imu_samples},
                 {"lidar_scans", r.source.lidar_scans},
                 {"camera_images", r.source.camera_images},
                 {"dropped", r.source.dropped}};
  j["final_health"] = odometry::health_name(r.final_health);
  j["map_points"] = r.map_points.size();
  j["scans"] = scans;
  return j.dump(2) + "\n";
}

}  // namespace emvlio::tools
