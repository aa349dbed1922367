#include "runner/run_loop.hpp"

#include <chrono>
#include <cmath>
#include <variant>

#include "estimator/common/cpu_clock.hpp"

namespace emvlio::runner {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
// The estimator runs on this thread, apart from the maps' rebuild workers (added at the end);
// a source's own threads (the simulator's LiDAR worker) are not counted.
double thread_cpu_s() { return 1e-9 * static_cast<double>(common::thread_cpu_ns()); }

// Feeds one measurement (or the end of input) and accounts its estimator time.
template <class Feed>
std::vector<odometry::ScanReport> timed(RunResult& out, Feed&& feed) {
  const auto t0 = Clock::now();
  const double c0 = thread_cpu_s();
  std::vector<odometry::ScanReport> done = feed();
  out.estimator_cpu_s += thread_cpu_s() - c0;
  out.estimator_wall_s += seconds_since(t0);
  return done;
}
}  // namespace

ScanRow row_of(const odometry::ScanReport& s) {
  ScanRow r;
  r.stamp = s.stamp;
  r.points_before_noise_removal = static_cast<std::int32_t>(s.points_projected);
  r.points_after_noise_removal = static_cast<std::int32_t>(s.points_after_noise_removal);
  r.edge_points = static_cast<std::int32_t>(s.edge_points);
  r.planar_points = static_cast<std::int32_t>(s.planar_points);
  r.iterations = s.iterations;
  r.nns_calls = s.nns_calls;
  r.knn_queries = s.knn_queries;
  r.knn_reuses = s.knn_reuses;
  r.correspondences = static_cast<std::int32_t>(s.correspondences);
  r.degenerate = s.degenerate;
  r.match_status = s.match_status;
  r.inlier_fraction = static_cast<float>(s.inlier_fraction);
  r.min_relative_eigenvalue = static_cast<float>(s.min_relative_eigenvalue);
  r.keyframe = s.keyframe;
  r.guess_from_provider = s.guess_from_provider;
  r.health = s.health;
  r.event = s.event;
  return r;
}

void PerScanStats::add(const ScanRow& s) {
  const double features = s.edge_points + s.planar_points;
  stats_.add("points_before_noise_removal", s.points_before_noise_removal);
  stats_.add("points_after_noise_removal", s.points_after_noise_removal);
  stats_.add("features", features);
  if (s.iterations == 0) return;
  stats_.add("matched.points_before_noise_removal", s.points_before_noise_removal);
  stats_.add("matched.points_after_noise_removal", s.points_after_noise_removal);
  stats_.add("matched.features", features);
  stats_.add("matched.edge_points", s.edge_points);
  stats_.add("matched.planar_points", s.planar_points);
  stats_.add("iterations", s.iterations);
  stats_.add("nns_calls", s.nns_calls);
  stats_.add("knn_queries", static_cast<double>(s.knn_queries));
  stats_.add("knn_reuses", static_cast<double>(s.knn_reuses));
}

odometry::StageTiming PerScanStats::summary(const std::string& name) const {
  odometry::StageTiming s = stats_.summary(name);
  s.median_ms = std::round(s.median_ms);
  s.p95_ms = std::round(s.p95_ms);
  return s;
}

namespace {
// The loop closure's graph as it went in (odometry poses, all loops): `emvlio pose-graph`
// solves it again, with other settings if asked.
io::G2oGraph pose_graph_g2o(const odometry::LoopClosure& lc) {
  io::G2oGraph g;
  for (std::size_t k = 0; k < lc.keyframes(); ++k)
    g.vertices.push_back({static_cast<std::int64_t>(k), io::G2oPose::of(lc.odometry_pose(k))});
  for (const backend::PoseGraphEdge& e : lc.graph().edges())
    g.edges.push_back({e.from, e.to, io::G2oPose::of(e.T_from_to), io::tangent_information_to_g2o(e.information)});
  g.fixed.push_back(0);
  return g;
}

// Every pose of the run through the graph's correction of the newest keyframe before it.
void take_loop_closure(const odometry::LoopClosure& lc, double map_leaf_m, RunResult& out) {
  out.loop_closure = true;
  for (const auto& p : out.trajectory) out.optimized_trajectory.push_back({p.stamp, lc.correct(p.stamp, p.T_world_imu)});
  out.loops = lc.loops();
  out.pose_graph = pose_graph_g2o(lc);
  out.optimized_map_points = lc.corrected_map(static_cast<float>(map_leaf_m));
  out.loop_solve_ms = lc.solve_ms();
  out.loop_search_ms = lc.search_ms();
}
}  // namespace

RunResult run_estimator(io::SequenceSource& source, const odometry::EstimatorParams& params,
                        const std::vector<common::CameraParams>& cameras, RunObserver* observer,
                        std::pair<common::Timestamp, common::Timestamp> span, ScanSink* scans) {
  RunResult out;
  odometry::Odometry odo(params, source.rig(), cameras);
  const bool span_known = span.second > span.first;
  common::Timestamp first = 0, last = 0;  // of the measurements
  bool any = false;
  const bool lidar = source.rig().lidar.present;
  // After one measurement: its scans' poses, then the trajectory's VIO poses (all of them
  // without a LiDAR, a LiDAR outage's with one: issue #21), then the observer.
  auto consume = [&](const std::vector<odometry::ScanReport>& done) {
    for (const auto& r : done) {
      out.trajectory.push_back({r.stamp, r.T_world_imu});
      const ScanRow row = row_of(r);
      out.per_scan.add(row);
      if (scans) scans->add(row);
    }
    const auto poses = odo.take_vio_poses();
    out.vio_trajectory.insert(out.vio_trajectory.end(), poses.begin(), poses.end());
    const auto from_vio = odo.take_vio_trajectory_poses();
    out.trajectory.insert(out.trajectory.end(), from_vio.begin(), from_vio.end());
    if ((done.empty() && from_vio.empty()) || !observer) return;
    RunProgress p;
    p.scans = lidar ? odo.counters().scans_processed : static_cast<std::int64_t>(out.vio_trajectory.size());
    p.sensor_time_s = common::to_seconds(last - first);
    p.fraction = span_known ? static_cast<double>(last - span.first) / static_cast<double>(span.second - span.first) : 0.0;
    p.estimator_wall_s = out.estimator_wall_s;
    p.health = odo.health();
    observer->on_scans(done, odo, p);
  };
  for (;;) {
    const auto t0 = Clock::now();
    std::optional<io::Measurement> m = source.next();
    out.source_wall_s += seconds_since(t0);
    if (!m) break;
    const common::Timestamp stamp = io::stamp_of(*m);
    if (!any) first = last = stamp;
    any = true;
    last = std::max(last, stamp);
    if (observer) observer->before_measurement(stamp);
    consume(timed(out, [&] { return std::visit([&odo](const auto& x) { return odo.process(x); }, *m); }));
    if (observer) observer->after_measurement(*m, odo);
  }
  consume(timed(out, [&] { return odo.finish(); }));
  if (observer) observer->on_finish(odo);
  const odometry::LoopClosure* loop_closure = odo.loop_closure();  // waits for its thread
  out.estimator_cpu_s += 1e-3 * (odo.map_worker_cpu_ms() + odo.frontend_worker_cpu_ms() + odo.loop_closure_cpu_ms());
  out.stages = odo.stage_stats().summaries();
  out.counters = odo.counters();
  out.cameras = odo.camera_stats();
  out.vio_resets_by_reason = odo.vio_resets_by_reason();
  out.source = source.stats();
  out.final_health = odo.health();
  out.failure = odo.failure();
  out.data_duration_s = any ? common::to_seconds(last - first) : 0.0;
  out.real_time_factor = out.estimator_wall_s > 0 ? out.data_duration_s / out.estimator_wall_s : 0;
  out.cpu_real_time_factor = out.estimator_cpu_s > 0 ? out.data_duration_s / out.estimator_cpu_s : 0;
  out.map_points = odo.map_points();
  out.final_snapshot = odo.snapshot();
  if (loop_closure) take_loop_closure(*loop_closure, params.map.voxel_size_m, out);
  return out;
}

}  // namespace emvlio::runner
