#include "estimator/registration/scan_matcher.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "estimator/registration/feature_fit.hpp"

namespace emvlio::registration {
namespace {
using Clock = std::chrono::steady_clock;
double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
// A map that can answer k-NN queries: its points are searched and count for the verdict.
bool searchable(const map::NearestNeighborMap* map, int k) {
  return map && map->size() >= static_cast<std::size_t>(k);
}
}  // namespace

const char* scan_match_status_name(ScanMatchStatus s) {
  switch (s) {
    case ScanMatchStatus::kOk: return "ok";
    case ScanMatchStatus::kDegenerate: return "degenerate";
    case ScanMatchStatus::kFailed: return "failed";
  }
  return "failed";
}

double ScanMatcher::huber(double r) const {
  const double a = std::abs(r);
  return a <= params_.huber_delta_m ? 1.0 : params_.huber_delta_m / a;
}

void ScanMatcher::start_caches(std::size_t edges, std::size_t planar) {
  const NeighborCacheParams cache{params_.neighborhood_extra,
                                  static_cast<float>(params_.neighborhood_margin_m)};
  const auto max_d = static_cast<float>(params_.max_neighbor_distance_m);
  edge_cache_.reset(edges, params_.neighbors, max_d, cache);
  plane_cache_.reset(planar, params_.neighbors, max_d, cache);
  edge_fits_.assign(edges, std::nullopt);
  plane_fits_.assign(planar, std::nullopt);
}

// The k nearest map points of q for point i; true when they are those of its previous query.
bool ScanMatcher::neighbours(NeighborCache& cache, std::size_t i, const map::NearestNeighborMap& map,
                             const common::Point& q, ScanMatchResult& result) {
  if (params_.reuse_neighborhoods) return cache.nearest(i, map, q, neighbors_);
  map.knn(q, params_.neighbors, static_cast<float>(params_.max_neighbor_distance_m), neighbors_);
  ++result.knn_queries;
  return false;
}

void ScanMatcher::search(const common::PointVector& edges, const common::PointVector& planar,
                         const map::NearestNeighborMap* edge_map,
                         const map::NearestNeighborMap* planar_map, const Eigen::Isometry3d& T,
                         ScanMatchResult& result) {
  const auto t0 = Clock::now();
  edge_matches_.clear();
  plane_matches_.clear();
  const Eigen::Isometry3f Tf = T.cast<float>();
  const auto k = static_cast<std::size_t>(params_.neighbors);
  if (searchable(edge_map, params_.neighbors)) {
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const bool same = neighbours(edge_cache_, i, *edge_map, Tf * edges[i], result);
      if (neighbors_.size() < k) continue;
      // The same neighbours in the same order give the same fit, bit for bit.
      if (!same) edge_fits_[i] = fit_line(neighbors_, params_.line_eigen_ratio);
      const auto& line = edge_fits_[i];
      if (!line) continue;
      if (line_residual(*line, T, edges[i].cast<double>()).norm() > params_.max_residual_m) continue;
      edge_matches_.push_back({static_cast<std::uint32_t>(i), *line});
    }
  }
  if (searchable(planar_map, params_.neighbors)) {
    for (std::size_t i = 0; i < planar.size(); ++i) {
      const bool same = neighbours(plane_cache_, i, *planar_map, Tf * planar[i], result);
      if (neighbors_.size() < k) continue;
      if (!same) plane_fits_[i] = fit_plane(neighbors_, params_.plane_fit_threshold_m);
      const auto& plane = plane_fits_[i];
      if (!plane) continue;
      if (std::abs(plane_residual(*plane, T, planar[i].cast<double>())) > params_.max_residual_m)
        continue;
      plane_matches_.push_back({static_cast<std::uint32_t>(i), *plane});
    }
  }
  ++result.nns_calls;
  result.nns_ms += ms_between(t0, Clock::now());
}

ScanMatcher::Normal ScanMatcher::linearize(const common::PointVector& edges,
                                           const common::PointVector& planar,
                                           const Eigen::Isometry3d& T) const {
  Normal n;
  Jacobian3x6 J3;
  Jacobian1x6 J1;
  for (const auto& m : edge_matches_) {
    const Eigen::Vector3d r = line_residual(m.line, T, edges[m.index].cast<double>(), &J3);
    const double w = huber(r.norm());
    n.H.noalias() += w * J3.transpose() * J3;
    n.g.noalias() += w * J3.transpose() * r;
    n.weighted_sq += w * r.squaredNorm();
    n.weight_sum += w;
    n.weighted_lever_sq += w * edges[m.index].cast<double>().squaredNorm();
    n.inliers += r.norm() <= params_.inlier_distance_m;
  }
  for (const auto& m : plane_matches_) {
    const double r = plane_residual(m.plane, T, planar[m.index].cast<double>(), &J1);
    const double w = huber(r);
    n.H.noalias() += w * J1.transpose() * J1;
    n.g.noalias() += (w * r) * J1.transpose();
    n.weighted_sq += w * r * r;
    n.weight_sum += w;
    n.weighted_lever_sq += w * planar[m.index].cast<double>().squaredNorm();
    n.inliers += std::abs(r) <= params_.inlier_distance_m;
  }
  n.count = edge_matches_.size() + plane_matches_.size();
  return n;
}

// H scaled by S = diag(1/sqrt(W) I3, 1/sqrt(W l2) I3), W the weight sum and l2 the weighted
// mean squared lever arm: a unit normal gives translation information <= 1 per correspondence
// and rotation information <= |p|^2, so the scaled eigenvalues are fractions of the best
// possible (a direction every correspondence constrains fully is 1). Computed once per
// linearization for the degeneracy projection and the guess prior.
ScanMatcher::ScaledInformation ScanMatcher::scaled_information(const Normal& n) {
  const double W = std::max(n.weight_sum, 1e-12);
  const double lever_sq = std::max(n.weighted_lever_sq / W, 1e-12);
  ScaledInformation si;
  si.s << Eigen::Vector3d::Constant(1.0 / std::sqrt(W)), Eigen::Vector3d::Constant(1.0 / std::sqrt(W * lever_sq));
  si.eig.compute(si.s.asDiagonal() * n.H * si.s.asDiagonal());
  return si;
}

// The projection of a step off the directions the correspondences do not constrain: those
// with a scaled eigenvalue below degeneracy_relative_eigenvalue get no update. The projection
// acts in the scaled coordinates: xi = S P_s S^-1 xi.
common::Matrix6d ScanMatcher::degeneracy_projection(const ScaledInformation& si, ScanMatchResult& result) const {
  result.min_relative_eigenvalue = si.eig.eigenvalues()(0);
  result.degenerate_directions = 0;
  common::Matrix6d Ps = common::Matrix6d::Zero();
  for (int j = 0; j < 6; ++j) {
    if (si.eig.eigenvalues()(j) < params_.degeneracy_relative_eigenvalue) {
      ++result.degenerate_directions;
      continue;
    }
    Ps += si.eig.eigenvectors().col(j) * si.eig.eigenvectors().col(j).transpose();
  }
  result.degenerate = result.degenerate_directions > 0;
  if (!result.degenerate) return common::Matrix6d::Identity();
  return si.s.asDiagonal() * Ps * si.s.cwiseInverse().asDiagonal();
}

// The guess as a prior on the weak directions: 1/2 e^T L e with e = log(guess^-1 T) (the right
// perturbation's tangent, de/dxi ~ I near the guess). In the scaled coordinates,
// L_s = w sum v_j v_j^T over the eigenvectors with lambda_j < guess_prior_below: the weight of
// the best information a scan gives, times w, on exactly the directions the scan holds weakly;
// in xi, L = S^-1 L_s S^-1.
void ScanMatcher::add_guess_prior(const ScaledInformation& si, const Eigen::Isometry3d& guess,
                                  const Eigen::Isometry3d& T, common::Matrix6d& A, common::Vector6d& g) const {
  common::Matrix6d Ls = common::Matrix6d::Zero();
  for (int j = 0; j < 6; ++j)
    if (si.eig.eigenvalues()(j) < params_.guess_prior_below)
      Ls += si.eig.eigenvectors().col(j) * si.eig.eigenvectors().col(j).transpose();
  const common::Vector6d s_inv = si.s.cwiseInverse();
  const common::Matrix6d L = params_.guess_prior_relative * (s_inv.asDiagonal() * Ls * s_inv.asDiagonal());
  A += L;
  g += L * common::se3_log(guess.inverse() * T);
}

// The verdict from the last linearization; `last_step_ratio` is the last step over the
// convergence thresholds (the larger of rotation and translation).
void ScanMatcher::judge(const Normal& n, double last_step_ratio, std::size_t points,
                        ScanMatchResult& result) const {
  std::ostringstream why;
  result.inlier_fraction = points ? static_cast<double>(n.inliers) / static_cast<double>(points) : 0.0;
  if (!result.ok)
    why << "too few correspondences (" << n.count << " < " << params_.min_correspondences << ")";
  else if (result.inlier_fraction < params_.min_inlier_fraction)
    why << "inlier fraction " << result.inlier_fraction << " < " << params_.min_inlier_fraction;
  else if (result.rms_residual_m > params_.max_rms_residual_m)
    why << "RMS residual " << result.rms_residual_m << " m > " << params_.max_rms_residual_m << " m";
  else if (!result.converged && last_step_ratio > params_.unconverged_step_factor)
    why << "not converged in " << result.iterations << " iterations (last step " << last_step_ratio
        << " x the threshold)";
  result.failure = why.str();
  if (!result.failure.empty())
    result.status = ScanMatchStatus::kFailed;
  else
    result.status = result.degenerate ? ScanMatchStatus::kDegenerate : ScanMatchStatus::kOk;
}

ScanMatchResult ScanMatcher::match(const common::PointVector& edges, const common::PointVector& planar,
                                   const map::NearestNeighborMap* edge_map,
                                   const map::NearestNeighborMap* planar_map,
                                   const Eigen::Isometry3d& initial_guess, bool guess_is_prior) {
  const auto start = Clock::now();
  ScanMatchResult result;
  Eigen::Isometry3d T = initial_guess;
  bool reuse = false;
  double last_step_ratio = 0.0;
  Normal n;
  start_caches(edges.size(), planar.size());
  for (int it = 0; it < params_.max_iterations; ++it) {
    if (!reuse) search(edges, planar, edge_map, planar_map, T, result);
    result.iterations = it + 1;
    n = linearize(edges, planar, T);
    if (n.count < static_cast<std::size_t>(params_.min_correspondences)) {
      result.ok = false;
      break;
    }
    result.ok = true;
    const ScaledInformation si = scaled_information(n);
    const common::Matrix6d P = degeneracy_projection(si, result);
    result.constrained_projection = P;
    common::Matrix6d A = n.H;
    A.diagonal() += params_.lm_lambda * n.H.diagonal() + common::Vector6d::Constant(1e-9);
    // The VIO takes over where the scan is degenerate: then the guess is a prior on every
    // direction (the LiDAR still leads where it is strong); a well-constrained scan is the
    // LiDAR's alone, as without the VIO.
    const bool prior = guess_is_prior && result.degenerate && params_.guess_prior_relative > 0.0;
    common::Vector6d g = n.g;
    if (prior) add_guess_prior(si, initial_guess, T, A, g);
    const common::Vector6d xi = prior ? common::Vector6d(A.ldlt().solve(-g)) : common::Vector6d(P * A.ldlt().solve(-g));
    T = T * common::se3_exp(xi);
    T.linear() = common::orthonormalize(T.linear());
    const double d_rho = xi.head<3>().norm(), d_phi = xi.tail<3>().norm();
    last_step_ratio = std::max(d_rho / std::max(params_.convergence_translation_m, 1e-12),
                               d_phi / std::max(params_.convergence_rotation_rad, 1e-12));
    if (d_rho < params_.convergence_translation_m && d_phi < params_.convergence_rotation_rad) {
      result.converged = true;
      break;
    }
    // The NNS condition: the next iteration reuses these correspondences.
    reuse = nns_skip_.enabled && d_rho < nns_skip_.alpha * params_.convergence_translation_m &&
            d_phi < nns_skip_.alpha * params_.convergence_rotation_rad;
  }
  result.T_world_imu = T;
  if (params_.reuse_neighborhoods) {
    result.knn_queries = edge_cache_.map_searches() + plane_cache_.map_searches();
    result.knn_reuses = edge_cache_.reuses() + plane_cache_.reuses();
  }
  result.edge_correspondences = edge_matches_.size();
  result.planar_correspondences = plane_matches_.size();
  if (result.ok) {
    result.hessian = n.H;
    result.rms_residual_m = std::sqrt(n.weighted_sq / std::max(1e-12, n.weight_sum));
  }
  const std::size_t points = (searchable(edge_map, params_.neighbors) ? edges.size() : 0) +
                             (searchable(planar_map, params_.neighbors) ? planar.size() : 0);
  judge(n, last_step_ratio, points, result);
  result.optimization_ms = ms_between(start, Clock::now());
  return result;
}

}  // namespace emvlio::registration
