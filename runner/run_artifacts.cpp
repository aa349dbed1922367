#include "runner/run_artifacts.hpp"

#include <algorithm>
#include <numeric>

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/point_cloud_io.hpp"
#include "estimator/io/trajectory_io.hpp"

namespace emvlio::runner {

namespace {

nlohmann::json timing_json(const odometry::StageTiming& t) {
  return {{"count", t.count}, {"mean_ms", t.mean_ms}, {"median_ms", t.median_ms},
          {"p95_ms", t.p95_ms}};
}

nlohmann::json cameras_json(const std::vector<odometry::CameraRunStats>& cameras) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : cameras)
    out.push_back({{"id", c.camera_id},
                   {"images", c.images},
                   {"mean_tracked_features", c.mean_tracked_features()},
                   {"depth_fraction", c.depth_fraction()},
                   {"health_frames", {{"ok", c.ok_frames}, {"degraded", c.degraded_frames},
                                      {"blind", c.blind_frames}}}});
  return out;
}

nlohmann::json summary_json(const PerScanStats& stats, const std::string& name) {
  const odometry::StageTiming s = stats.summary(name);  // "_ms" is the stages' unit, not these
  return {{"mean", s.mean_ms}, {"median", s.median_ms}, {"p95", s.p95_ms}};
}

nlohmann::json scan_json(const ScanRow& s) {
  nlohmann::json e = {{"stamp_ns", s.stamp},
                      {"points_before_noise_removal", s.points_before_noise_removal},
                      {"points_after_noise_removal", s.points_after_noise_removal},
                      {"edge_points", s.edge_points},
                      {"planar_points", s.planar_points},
                      {"iterations", s.iterations},
                      {"nns_calls", s.nns_calls},
                      {"correspondences", s.correspondences},
                      {"degenerate", s.degenerate},
                      {"keyframe", s.keyframe},
                      {"guess_from_provider", s.guess_from_provider},
                      {"health", odometry::health_name(s.health)}};
  if (!s.match_status.empty()) {
    e["match"] = s.match_status;
    e["inlier_fraction"] = s.inlier_fraction;
    e["min_relative_eigenvalue"] = s.min_relative_eigenvalue;
  }
  if (!s.event.empty()) e["event"] = s.event;
  return e;
}

nlohmann::json counters_json(const odometry::OdometryCounters& c) {
  return {{"imu_samples", c.imu_samples},
          {"imu_out_of_order", c.imu_out_of_order},
          {"scans_received", c.scans_received},
          {"scans_processed", c.scans_processed},
          {"scans_skipped_initializing", c.scans_skipped_initializing},
          {"scans_degraded", c.scans_degraded},
          {"scans_match_ok", c.scans_match_ok},
          {"scans_match_degenerate", c.scans_match_degenerate},
          {"scans_match_failed", c.scans_match_failed},
          {"scans_after_failure", c.scans_after_failure},
          {"camera_images", c.camera_images},
          {"reinitializations", c.reinitializations},
          {"vio_initializations", c.vio_initializations},
          {"vio_sfm_initializations", c.vio_sfm_initializations},
          {"vio_static_initializations", c.vio_static_initializations},
          {"vio_stationary_frame_sets", c.vio_stationary_frame_sets},
          {"vio_resets", c.vio_resets},
          {"scans_vio_guess", c.scans_vio_guess},
          {"vio_guess_fraction", c.scans_processed ? static_cast<double>(c.scans_vio_guess) / c.scans_processed : 0.0},
          {"static_initialization", c.static_initialization},
          {"lio_started_from_vio", c.lio_started_from_vio},
          {"lidar_outages", c.lidar_outages},
          {"outage_frame_sets", c.outage_frame_sets},
          {"lio_handbacks_from_vio", c.lio_handbacks_from_vio}};
}

// Per-scan sizes and search effort, summarized (search effort over the matched scans).
void add_per_scan_summaries(const PerScanStats& stats, nlohmann::json& j) {
  j["points_per_scan"] = {{"before_noise_removal", summary_json(stats, "points_before_noise_removal")},
                          {"after_noise_removal", summary_json(stats, "points_after_noise_removal")},
                          {"features", summary_json(stats, "features")}};
  j["iterations_per_scan"] = summary_json(stats, "iterations");
  j["nns_calls_per_scan"] = summary_json(stats, "nns_calls");
  j["knn_queries_per_scan"] = summary_json(stats, "knn_queries");
  j["knn_reuses_per_scan"] = summary_json(stats, "knn_reuses");
}

void write_map_pcd(const std::string& path, const common::PointVector& points) {
  io::PointCloudData cloud;
  cloud.points.reserve(points.size());
  for (const auto& p : points) {
    common::LidarPoint q;
    q.x = p.x();
    q.y = p.y();
    q.z = p.z();
    cloud.points.push_back(q);
  }
  cloud.width = static_cast<std::uint32_t>(cloud.points.size());
  io::write_pcd(path, cloud);
}

}  // namespace

std::string stats_to_json(const RunResult& r) {
  nlohmann::json j;
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [name, t] : r.stages) stages[name] = timing_json(t);
  j["stages"] = stages;
  add_per_scan_summaries(r.per_scan, j);
  j["data_duration_s"] = r.data_duration_s;
  j["estimator_wall_s"] = r.estimator_wall_s;
  j["input_wall_s"] = r.source_wall_s;
  j["real_time_factor"] = r.real_time_factor;
  j["estimator_cpu_s"] = r.estimator_cpu_s;
  j["cpu_real_time_factor"] = r.cpu_real_time_factor;
  j["counters"] = counters_json(r.counters);
  j["cameras"] = cameras_json(r.cameras);
  j["vio_resets_by_reason"] = r.vio_resets_by_reason;
  j["source"] = {{"imu_samples", r.source.imu_samples},
                 {"lidar_scans", r.source.lidar_scans},
                 {"camera_images", r.source.camera_images},
                 {"dropped", r.source.dropped}};
  j["final_health"] = odometry::health_name(r.final_health);
  j["failure"] = r.failure;
  j["map_points"] = r.map_points.size();
  if (r.loop_closure) {
    const auto accepted = std::count_if(r.loops.begin(), r.loops.end(), [](const auto& l) { return l.accepted; });
    std::vector<double> ms = r.loop_solve_ms;
    std::sort(ms.begin(), ms.end());
    j["loop_closure"] = {{"loops", r.loops.size()}, {"accepted", accepted}, {"solves", ms.size()},
                         {"solve_ms_median", ms.empty() ? 0.0 : ms[ms.size() / 2]},
                         {"solve_ms_max", ms.empty() ? 0.0 : ms.back()},
                         {"solve_ms_total", std::accumulate(ms.begin(), ms.end(), 0.0)},
                         {"search_ms_total", r.loop_search_ms}};
  }
  // Error handler "replace": an event that quotes foreign bytes never makes invalid JSON.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

ScanRowsFile::ScanRowsFile(const std::string& dir) : path_(dir + "/scans.jsonl"), out_(path_) {
  if (!out_) throw std::runtime_error(path_ + ": cannot write");
}

void ScanRowsFile::add(const ScanRow& row) {
  // Error handler "replace": an event that quotes foreign bytes never makes invalid JSON.
  out_ << scan_json(row).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

void ScanRowsFile::close() {
  out_.close();
  if (out_.fail()) throw std::runtime_error(path_ + ": write failed");
}

namespace {
nlohmann::json loops_json(const RunResult& r) {
  nlohmann::json loops = nlohmann::json::array();
  for (const odometry::LoopRecord& l : r.loops) {
    nlohmann::json T = nlohmann::json::array();
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) T.push_back(l.T_from_to.matrix()(a, b));
    loops.push_back({{"from_keyframe", l.from}, {"to_keyframe", l.to},
                     {"from_stamp_ns", l.from_stamp}, {"to_stamp_ns", l.to_stamp},
                     {"T_from_to", T}, {"source", l.source}, {"scan_context_distance", l.scan_context_distance},
                     {"rms_m", l.rms_m}, {"inlier_fraction", l.inlier_fraction},
                     {"min_relative_eigenvalue", l.min_relative_eigenvalue}, {"accepted", l.accepted}});
  }
  return {{"format", "emvlio-loops"}, {"version", 1}, {"loops", loops}};
}

// trajectory_optimized.tum, loops.json and, with ground truth, evaluation_optimized.json.
void write_loop_closure(const std::string& dir, const RunResult& r, const common::Trajectory& ground_truth) {
  io::write_tum(dir + "/trajectory_optimized.tum", r.optimized_trajectory);
  io::write_file_atomically(dir + "/loops.json", loops_json(r).dump(2) + "\n");
  io::write_g2o(dir + "/pose_graph.g2o", r.pose_graph);
  write_map_pcd(dir + "/map_optimized.pcd", r.optimized_map_points);
}

// Writes evaluation_optimized.json and gives evaluation.json's text with the same beside the
// causal one under "optimized" (the "evaluation.json reports both"); the causal text
// alone when the optimized trajectory cannot be aligned.
std::string with_optimized_evaluation(const std::string& dir, const RunResult& r, const common::Trajectory& ground_truth,
                                      const std::string& causal_json) {
  if (r.optimized_trajectory.size() < 3) return causal_json;
  try {
    const std::string optimized = eval::to_json(eval::evaluate(ground_truth, r.optimized_trajectory), false);
    io::write_file_atomically(dir + "/evaluation_optimized.json", optimized);
    nlohmann::json both = nlohmann::json::parse(causal_json);
    both["optimized"] = nlohmann::json::parse(optimized);
    return both.dump(2) + "\n";
  } catch (const eval::EvaluationError&) {
    return causal_json;  // as for the causal trajectory: too few matched poses is said by the missing file
  }
}
}  // namespace

RunArtifacts write_run_artifacts(const std::string& dir, const RunResult& r,
                                 const common::Trajectory& ground_truth) {
  io::write_tum(dir + "/trajectory.tum", r.trajectory);
  io::write_kitti(dir + "/trajectory.kitti", r.trajectory);
  if (!r.vio_trajectory.empty()) io::write_tum(dir + "/vio_trajectory.tum", r.vio_trajectory);
  write_map_pcd(dir + "/map.pcd", r.map_points);
  io::write_file_atomically(dir + "/stats.json", stats_to_json(r));
  if (r.loop_closure) write_loop_closure(dir, r, ground_truth);
  RunArtifacts out;
  if (ground_truth.empty()) return out;
  io::write_tum(dir + "/groundtruth.tum", ground_truth);
  if (r.trajectory.size() < 3) {
    out.no_evaluation = std::to_string(r.trajectory.size()) + " poses estimated, 3 needed to align";
    return out;
  }
  try {
    out.evaluation = eval::evaluate(ground_truth, r.trajectory);
    const std::string causal = eval::to_json(*out.evaluation, false);
    io::write_file_atomically(dir + "/evaluation.json",
                              r.loop_closure ? with_optimized_evaluation(dir, r, ground_truth, causal) : causal);
  } catch (const eval::EvaluationError& e) {
    out.no_evaluation = e.what();  // too few matched poses to align: said, not a failed run
  }
  return out;
}

}  // namespace emvlio::runner
