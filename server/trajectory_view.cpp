#include "server/trajectory_view.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "estimator/io/trajectory_io.hpp"

namespace emvlio::server {

namespace {

// Indices 0, stride, 2 stride, ... and always the last: at most max_points of n.
std::vector<std::size_t> decimated_indices(std::size_t n, std::size_t max_points) {
  std::vector<std::size_t> out;
  const std::size_t stride = n > max_points ? (n + max_points - 1) / max_points : 1;
  for (std::size_t i = 0; i < n; i += stride) out.push_back(i + stride >= n ? n - 1 : i);
  return out;
}

void append_number(std::string& out, double v) {
  char buf[32];
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  std::snprintf(buf, sizeof buf, "%.4f", v);
  out += buf;
}

std::string xy_json(const common::Trajectory& poses, std::size_t max_points) {
  std::string out = "[";
  for (std::size_t i : decimated_indices(poses.size(), max_points)) {
    const auto t = poses[i].T_world_imu.translation();
    out += out.size() > 1 ? ",[" : "[";
    append_number(out, t.x());
    out += ",";
    append_number(out, t.y());
    out += "]";
  }
  return out + "]";
}

std::vector<double> seconds_of(const common::Trajectory& poses) {
  std::vector<double> out;
  out.reserve(poses.size());
  for (const auto& p : poses) out.push_back(eval::evo_seconds(p.stamp));
  return out;
}

struct AlignedEstimate {
  std::string kind = "none";
  common::Trajectory poses;
  std::vector<double> ape;  // per pose, NaN where no ground truth matched
};

// The estimate moved onto the ground truth, with each matched pose's APE (evo's APE translation
// part: |p'_est - p_gt|).
AlignedEstimate align_estimate(const common::Trajectory& est, const common::Trajectory& gt,
                               const EvaluationSummary* final_eval) {
  AlignedEstimate out;
  out.poses = est;
  out.ape.assign(est.size(), std::nan(""));
  const eval::IndexPairs pairs =
      eval::matching_time_indices(seconds_of(est), seconds_of(gt), eval::EvaluationParams{}.max_diff_s, 0.0);
  if (pairs.size() < 3) return out;
  eval::AlignmentTransform a;
  if (final_eval) {
    a = final_eval->alignment;
    out.kind = final_eval->alignment_kind;
  } else {
    Eigen::Matrix3Xd x(3, pairs.size()), y(3, pairs.size());
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      x.col(k) = est[pairs[k].first].T_world_imu.translation();
      y.col(k) = gt[pairs[k].second].T_world_imu.translation();
    }
    try {
      a = eval::umeyama_alignment(x, y, false);
    } catch (const eval::EvaluationError&) {
      return out;  // degenerate (all poses in one spot): drawn unaligned
    }
    out.kind = "se3";
  }
  out.poses = eval::apply_alignment(est, a);
  for (const auto& [i, j] : pairs)
    out.ape[i] = (out.poses[i].T_world_imu.translation() - gt[j].T_world_imu.translation()).norm();
  return out;
}

// [[s since the first pose, APE], ...] of the matched poses.
std::vector<std::pair<double, double>> ape_series(const AlignedEstimate& a, const common::Trajectory& est) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = 0; i < est.size(); ++i)
    if (std::isfinite(a.ape[i])) out.emplace_back(common::to_seconds(est[i].stamp - est[0].stamp), a.ape[i]);
  return out;
}

}  // namespace

EvaluationSummary parse_evaluation_summary(const std::string& text, const std::string& source) {
  try {
    const auto j = nlohmann::json::parse(text);
    EvaluationSummary s;
    const auto& a = j.at("alignment");
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) s.alignment.R(r, c) = a.at("rotation").at(r).at(c).get<double>();
    for (int r = 0; r < 3; ++r) s.alignment.t(r) = a.at("translation").at(r).get<double>();
    s.alignment.scale = a.at("scale").get<double>();
    s.alignment_kind = j.at("params").at("alignment").get<std::string>();
    s.ape_rmse = j.at("ape").at("stats").at("rmse").get<double>();
    s.ape_max = j.at("ape").at("stats").at("max").get<double>();
    s.rpe_rmse = j.at("rpe").at("stats").at("rmse").get<double>();
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(source + ": not an evaluation: " + e.what());
  }
}

std::string trajectory_view_json(std::uint64_t version, const common::Trajectory& estimate,
                                 const common::Trajectory& ground_truth, const EvaluationSummary* final_eval,
                                 std::size_t max_points) {
  const AlignedEstimate a = align_estimate(estimate, ground_truth, final_eval);
  std::string out = "{\"version\":" + std::to_string(version) + ",\"aligned\":\"" + a.kind + "\"";
  out += ",\"estimate\":" + xy_json(a.poses, max_points) + ",\"ape\":[";
  const auto keep = decimated_indices(estimate.size(), max_points);
  for (std::size_t k = 0; k < keep.size(); ++k) {
    if (k) out += ",";
    append_number(out, a.ape[keep[k]]);
  }
  out += "],\"ground_truth\":" + xy_json(ground_truth, max_points) + ",\"ape_over_time\":[";
  const auto series = ape_series(a, estimate);
  double sse = 0.0, worst = 0.0;
  for (const auto& [t, e] : series) sse += e * e, worst = std::max(worst, e);
  double rmse = series.empty() ? std::nan("") : std::sqrt(sse / static_cast<double>(series.size()));
  if (final_eval && a.kind != "none") rmse = final_eval->ape_rmse, worst = final_eval->ape_max;
  const auto shown = decimated_indices(series.size(), max_points);
  for (std::size_t k = 0; k < shown.size(); ++k) {
    out += k ? ",[" : "[";
    append_number(out, series[shown[k]].first);
    out += ",";
    append_number(out, series[shown[k]].second);
    out += "]";
  }
  out += "],\"ape_rmse\":";
  append_number(out, rmse);
  out += ",\"ape_max\":";
  append_number(out, std::isfinite(rmse) ? worst : std::nan(""));
  return out + "}";
}

std::shared_ptr<const common::Trajectory> GroundTruthCache::get(const std::string& job_dir) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = cache_.find(job_dir); it != cache_.end()) return it->second;
  }
  const std::string path = job_dir + "/groundtruth.tum";
  if (!std::filesystem::is_regular_file(path)) return nullptr;
  std::shared_ptr<const common::Trajectory> gt;
  try {
    gt = std::make_shared<const common::Trajectory>(io::read_tum(path));
  } catch (const std::exception&) {
    return nullptr;  // foreign or damaged: no overlay rather than a failed plot
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (cache_.size() >= capacity_) cache_.erase(cache_.begin());
  cache_.emplace(job_dir, gt);
  return gt;
}

}  // namespace emvlio::server
