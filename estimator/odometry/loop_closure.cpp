#include "estimator/odometry/loop_closure.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "estimator/common/lie.hpp"
#include "estimator/lidar/voxel_filter.hpp"
#include "estimator/map/map_factory.hpp"
#include "estimator/registration/scan_matcher.hpp"

namespace emvlio::odometry {
namespace {

common::Matrix6d information(double sigma_m, double sigma_rad) {
  common::Vector6d d;
  d << Eigen::Vector3d::Constant(1.0 / (sigma_m * sigma_m)), Eigen::Vector3d::Constant(1.0 / (sigma_rad * sigma_rad));
  return d.asDiagonal();
}

// The keyframe's rotation without its yaw: points in its gravity-aligned frame are R_L_imu p.
Eigen::Matrix3d level_rotation(const Eigen::Isometry3d& T_world_imu) {
  return common::unyaw(T_world_imu.linear()).toRotationMatrix() * T_world_imu.linear();
}

// The pose whose levelled frame is `T_world_level`, with the roll and pitch of `like`.
Eigen::Isometry3d with_level(const Eigen::Isometry3d& T_world_level, const Eigen::Isometry3d& like) {
  Eigen::Isometry3d T = T_world_level;
  T.linear() = T_world_level.linear() * level_rotation(like);
  return T;
}

// The gravity-aligned frame of a keyframe pose: its position, its yaw only.
Eigen::Isometry3d level_frame(const Eigen::Isometry3d& T_world_imu) {
  Eigen::Isometry3d L = T_world_imu;
  L.linear() = T_world_imu.linear() * level_rotation(T_world_imu).transpose();
  return L;
}

common::PointVector levelled(const Eigen::Isometry3d& T_world_imu, const common::PointVector& a, const common::PointVector& b) {
  const Eigen::Matrix3f R = level_rotation(T_world_imu).cast<float>();
  common::PointVector out;
  out.reserve(a.size() + b.size());
  for (const auto* v : {&a, &b})
    for (const auto& p : *v) out.push_back(R * p);
  return out;
}

double seconds(common::Timestamp a, common::Timestamp b) { return static_cast<double>(a - b) * 1e-9; }

}  // namespace

LoopClosure::LoopClosure(LoopClosureParams params, registration::ScanMatchParams match, map::MapParams map,
                         double edge_leaf_m)
    : params_(params), match_params_(match), map_params_(map), edge_leaf_m_(edge_leaf_m),
      places_(params.scan_context), graph_(params.graph) {}

Eigen::Isometry3d LoopClosure::corrected(std::size_t k) const { return graph_.pose(static_cast<int>(k)); }

Eigen::Isometry3d LoopClosure::correct(common::Timestamp stamp, const Eigen::Isometry3d& T_odometry) const {
  const auto it = std::upper_bound(keyframes_.begin(), keyframes_.end(), stamp,
                                   [](common::Timestamp t, const Keyframe& k) { return t < k.stamp; });
  if (it == keyframes_.begin()) return T_odometry;
  const auto k = static_cast<std::size_t>(it - keyframes_.begin()) - 1;
  return corrected(k) * keyframes_[k].T_odometry.inverse() * T_odometry;
}

std::vector<LoopRecord> LoopClosure::add_keyframe(common::Timestamp stamp, const Eigen::Isometry3d& T_world_imu,
                                                  const common::PointVector& edges, const common::PointVector& planar) {
  const std::size_t n = keyframes_.size();
  if (n == 0) {
    graph_.add_node(T_world_imu);
  } else {
    const Eigen::Isometry3d delta = keyframes_.back().T_odometry.inverse() * T_world_imu;
    graph_.add_node(corrected(n - 1) * delta);  // the newest correction carried forward
    graph_.add_odometry(static_cast<int>(n - 1), static_cast<int>(n), delta,
                        information(params_.odometry_sigma_m, params_.odometry_sigma_rad));
  }
  const double path = n == 0 ? 0.0
                             : keyframes_.back().path_m + (T_world_imu.translation() - keyframes_.back().T_odometry.translation()).norm();
  if (params_.gravity_sigma_rad > 0.0) graph_.add_gravity_prior(static_cast<int>(n), T_world_imu, params_.gravity_sigma_rad);
  keyframes_.push_back({stamp, T_world_imu, edges, planar, path});
  if (!params_.enabled) return {};
  const registration::ScanContext sc = registration::make_scan_context(levelled(T_world_imu, edges, planar), params_.scan_context);
  std::vector<LoopRecord> found;
  if (!last_search_ || seconds(stamp, *last_search_) >= params_.search_interval_s) {
    last_search_ = stamp;
    if (auto loop = first_verified_loop(n, sc)) found.push_back(*loop);
  }
  places_.add(sc);
  if (!found.empty()) {
    bool disagrees = params_.solve_min_chi2 <= 0.0;
    for (const auto& l : found) {
      const int e = graph_.add_loop(l.from, l.to, l.T_from_to, information(params_.loop_sigma_m, params_.loop_sigma_rad));
      disagrees = disagrees || graph_.edge_chi2(e) > params_.solve_min_chi2;
    }
    loops_.insert(loops_.end(), found.begin(), found.end());
    if (disagrees) solve();
  }
  return found;
}

// The first candidate of keyframe `newest` that verifies: one loop per keyframe is enough to
// correct it.
std::optional<LoopRecord> LoopClosure::first_verified_loop(std::size_t newest, const registration::ScanContext& sc) {
  const auto start = std::chrono::steady_clock::now();
  std::optional<LoopRecord> loop;
  for (const Candidate& c : candidates(keyframes_[newest], sc)) {
    ++candidates_tried_;
    if ((loop = verify(newest, c))) break;
  }
  search_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return loop;
}

// Scan Context's best place, then the nearest older keyframe by corrected position; both
// at least min_time_gap_s older.
std::vector<LoopClosure::Candidate> LoopClosure::candidates(const Keyframe& kf, const registration::ScanContext& sc) const {
  std::vector<Candidate> out;
  const std::size_t newest = keyframes_.size() - 1;
  const Eigen::Isometry3d here = corrected(newest);
  if (const auto hit = places_.query(sc)) {
    if (seconds(kf.stamp, keyframes_[hit->index].stamp) >= params_.min_time_gap_s) {
      // R_entry_query ~ Rz(yaw) between the levelled frames; the translation is unknown (0).
      const Eigen::Isometry3d L_entry = level_frame(corrected(hit->index));
      Eigen::Isometry3d L_query = L_entry;
      L_query.linear() = L_entry.linear() * Eigen::AngleAxisd(hit->match.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      out.push_back({hit->index, with_level(L_query, kf.T_odometry), "scan_context", hit->match.distance});
    }
  }
  double best = params_.radius_search_m;
  std::optional<std::size_t> nearest;
  for (std::size_t i = 0; i < newest; ++i) {
    if (seconds(kf.stamp, keyframes_[i].stamp) < params_.min_time_gap_s) break;  // stamps increase
    const double d = (corrected(i).translation() - here.translation()).norm();
    if (d <= best) best = d, nearest = i;
  }
  if (nearest && (out.empty() || out.front().index != *nearest)) out.push_back({*nearest, here, "radius", 1.0});
  return out;
}

// The newest keyframe's features matched to the candidate's neighbours (world frame, at their
// corrected poses) from the candidate's guess; a loop only with verdict ok within max_rms_m.
std::optional<LoopRecord> LoopClosure::verify(std::size_t newest, const Candidate& c) const {
  const auto s = static_cast<std::size_t>(params_.submap_keyframes);
  const std::size_t first = c.index > s ? c.index - s : 0;
  common::PointVector edge_points, planar_points;
  for (std::size_t i = first; i <= c.index + s && i < newest; ++i) {
    if (seconds(keyframes_[newest].stamp, keyframes_[i].stamp) < params_.min_time_gap_s) break;
    const Eigen::Isometry3f T = corrected(i).cast<float>();
    for (const auto& p : keyframes_[i].edges) edge_points.push_back(T * p);
    for (const auto& p : keyframes_[i].planar) planar_points.push_back(T * p);
  }
  map::MapParams edge_params = map_params_;
  edge_params.voxel_size_m = edge_leaf_m_;
  auto edge_map = map::make_nearest_neighbor_map(map::MapStructure::kKdTree, edge_params);
  auto planar_map = map::make_nearest_neighbor_map(map::MapStructure::kKdTree, map_params_);
  edge_map->rebuild(edge_points);
  planar_map->rebuild(planar_points);
  registration::ScanMatcher matcher(match_params_);
  const Keyframe& kf = keyframes_[newest];
  const registration::ScanMatchResult m = matcher.match(kf.edges, kf.planar, edge_map.get(), planar_map.get(), c.T_world_guess);
  if (m.status != registration::ScanMatchStatus::kOk || m.rms_residual_m > params_.max_rms_m) return std::nullopt;
  // The correction the loop asks of the newest keyframe, against the graph's own pose of it.
  const double correction = (m.T_world_imu.translation() - corrected(newest).translation()).norm();
  const double path = keyframes_[newest].path_m - keyframes_[c.index].path_m;
  if (correction > params_.max_correction_m + params_.max_correction_per_m * path) return std::nullopt;
  LoopRecord r;
  r.from = static_cast<int>(c.index);
  r.to = static_cast<int>(newest);
  r.from_stamp = keyframes_[c.index].stamp;
  r.to_stamp = keyframes_[newest].stamp;
  r.T_from_to = corrected(c.index).inverse() * m.T_world_imu;
  r.source = c.source;
  r.scan_context_distance = c.distance;
  r.rms_m = m.rms_residual_m;
  r.inlier_fraction = m.inlier_fraction;
  r.min_relative_eigenvalue = m.min_relative_eigenvalue;
  return r;
}

common::PointVector LoopClosure::corrected_map(float leaf_m) const {
  common::PointVector all, out;
  for (std::size_t k = 0; k < keyframes_.size(); ++k) {
    const Eigen::Isometry3f T = corrected(k).cast<float>();
    for (const auto& p : keyframes_[k].planar) all.push_back(T * p);
    for (const auto& p : keyframes_[k].edges) all.push_back(T * p);
  }
  lidar::VoxelFilter().apply(all, leaf_m, out);
  return out;
}

bool LoopClosure::solve_pending() {
  if (loops_solved_ == loops_.size()) return false;
  solve();
  return true;
}

// The graph's loop edges are loops_, added in the same order, and its verdicts come sorted
// by edge: the i-th verdict is loops_[i]'s.
void LoopClosure::solve() {
  const backend::PoseGraphResult res = graph_.optimize();
  solve_ms_.push_back(res.solve_ms);
  loops_solved_ = loops_.size();
  for (std::size_t i = 0; i < loops_.size() && i < res.loops.size(); ++i) loops_[i].accepted = res.loops[i].accepted;
}

}  // namespace emvlio::odometry
