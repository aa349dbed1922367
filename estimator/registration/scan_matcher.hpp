#pragma once
// Scan-to-map matching (LOAM / LIO-SAM mapping, with EMV-LIO's NNS condition).
//
// Each iteration: (1) unless the NNS condition holds, search the k nearest map neighbours of
// every transformed edge / planar point and fit a line / plane (feature_fit.hpp); otherwise
// reuse the last correspondences; (2) one damped Gauss-Newton step on SE(3),
//   (H + lambda diag(H)) xi = -g,  H = sum w J^T J,  g = sum w J^T r,  T <- T exp(xi),
// with Huber weights w; (3) at every linearization the eigen-directions of the scaled H
// (information per correspondence, rotation per squared lever arm) below
// degeneracy_relative_eigenvalue are found and the step is projected off them (Zhang, Kaess,
// Singh 2016), so the initial guess is kept where the scan says nothing. Converged when
// |d phi| and |d rho| fall below their thresholds. The verdict (ok | degenerate | failed)
// comes from the correspondence count, the inlier fraction, the residual and convergence.
// The NNS condition (paper Sec. III-C): the search is skipped in iteration i when the step of
// iteration i-1 was below alpha x the convergence thresholds. Iterations that do search take
// each point's neighbours from its cached candidates where that is provably the exact answer
// (neighbor_cache.hpp), and keep its line / plane fit when the neighbours did not change.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "estimator/common/lie.hpp"
#include "estimator/map/nearest_neighbor_map.hpp"
#include "estimator/registration/neighbor_cache.hpp"
#include "estimator/registration/residuals.hpp"
#include "estimator/registration/scan_match_params.hpp"

namespace emvlio::registration {

// What a match can be trusted for: kOk, kDegenerate (aligned in the constrained directions,
// the guess kept in the others) or kFailed (too few correspondences or inliers, a large
// residual, or still moving when the iterations ran out: the pose must not be used).
enum class ScanMatchStatus { kOk, kDegenerate, kFailed };
const char* scan_match_status_name(ScanMatchStatus s);

struct ScanMatchResult {
  Eigen::Isometry3d T_world_imu = Eigen::Isometry3d::Identity();
  ScanMatchStatus status = ScanMatchStatus::kFailed;
  std::string failure;      // why kFailed ("" otherwise)
  bool ok = false;          // enough correspondences at every iteration
  bool converged = false;   // stopped on the increment threshold
  bool degenerate = false;  // some direction was below the relative eigenvalue at the end
  int degenerate_directions = 0;  // at the last linearization
  double inlier_fraction = 0.0;   // feature points within inlier_distance_m at the end
  int iterations = 0;
  int nns_calls = 0;             // iterations that ran the neighbour search
  std::int64_t knn_queries = 0;  // single k-NN searches of a map
  std::int64_t knn_reuses = 0;   // k-NN answers given exactly from a point's cached candidates
  std::size_t edge_correspondences = 0;    // of the last iteration
  std::size_t planar_correspondences = 0;
  double min_relative_eigenvalue = 0.0;  // of the scaled J^T W J at the last linearization
  double rms_residual_m = 0.0;   // weighted, at the last linearization
  // Gauss-Newton information J^T W J at the last linearization, in the tangent of the right
  // perturbation T exp(xi), xi = (rho, phi): which directions the scan constrains.
  common::Matrix6d hessian = common::Matrix6d::Zero();
  // The projection of the last step onto the directions the scan constrains (identity when
  // none is degenerate): the others kept the guess's value (solution remapping).
  common::Matrix6d constrained_projection = common::Matrix6d::Identity();
  double nns_ms = 0.0;           // neighbour search and fits
  double optimization_ms = 0.0;  // the whole match, NNS included
};

class ScanMatcher {
 public:
  explicit ScanMatcher(ScanMatchParams params = {}, NnsSkipParams nns_skip = {})
      : params_(params), nns_skip_(nns_skip) {}

  // Aligns IMU-frame edge and planar points to the maps (either map may be null or empty,
  // either point set may be empty), starting at `initial_guess` (IMU propagation or VIO).
  // guess_is_prior: the guess (a VIO pose) is also a prior of relative weight
  // params().guess_prior_relative whenever the scan is degenerate, instead of projecting the
  // degenerate directions out; the verdict is still the scan's own.
  ScanMatchResult match(const common::PointVector& edges, const common::PointVector& planar,
                        const map::NearestNeighborMap* edge_map,
                        const map::NearestNeighborMap* planar_map,
                        const Eigen::Isometry3d& initial_guess, bool guess_is_prior = false);

  const ScanMatchParams& params() const { return params_; }

 private:
  struct EdgeMatch {
    std::uint32_t index;
    Line line;
  };
  struct PlaneMatch {
    std::uint32_t index;
    Plane plane;
  };
  struct Normal {
    common::Matrix6d H = common::Matrix6d::Zero();
    common::Vector6d g = common::Vector6d::Zero();
    double weighted_sq = 0.0;
    double weight_sum = 0.0;
    double weighted_lever_sq = 0.0;  // sum w |p|^2: the scale of the rotation information
    std::size_t count = 0;
    std::size_t inliers = 0;  // |r| <= inlier_distance_m
  };

  void start_caches(std::size_t edges, std::size_t planar);
  bool neighbours(NeighborCache& cache, std::size_t i, const map::NearestNeighborMap& map,
                  const common::Point& q, ScanMatchResult& result);
  void search(const common::PointVector& edges, const common::PointVector& planar,
              const map::NearestNeighborMap* edge_map, const map::NearestNeighborMap* planar_map,
              const Eigen::Isometry3d& T, ScanMatchResult& result);
  Normal linearize(const common::PointVector& edges, const common::PointVector& planar,
                   const Eigen::Isometry3d& T) const;
  double huber(double r) const;
  struct ScaledInformation {
    common::Vector6d s;  // the scaling S (diagonal)
    Eigen::SelfAdjointEigenSolver<common::Matrix6d> eig;  // of S H S
  };
  static ScaledInformation scaled_information(const Normal& n);
  common::Matrix6d degeneracy_projection(const ScaledInformation& si, ScanMatchResult& result) const;
  void add_guess_prior(const ScaledInformation& si, const Eigen::Isometry3d& guess, const Eigen::Isometry3d& T,
                       common::Matrix6d& A, common::Vector6d& g) const;
  void judge(const Normal& n, double last_step_ratio, std::size_t points, ScanMatchResult& result) const;

  ScanMatchParams params_;
  NnsSkipParams nns_skip_;
  std::vector<EdgeMatch> edge_matches_;
  std::vector<PlaneMatch> plane_matches_;
  std::vector<map::Neighbor> neighbors_;
  NeighborCache edge_cache_, plane_cache_;
  std::vector<std::optional<Line>> edge_fits_;    // per edge point, of its last neighbours
  std::vector<std::optional<Plane>> plane_fits_;  // per planar point
};

}  // namespace emvlio::registration
