#pragma once
// Tuning of scan-to-map matching (config sections lio.scan_match and lio.nns_skip) and of
// keyframe selection / local-map extraction (lio.keyframes).
#include "estimator/common/params.hpp"

namespace emvlio::registration {

// The NNS condition (paper Sec. III-C): skip the neighbour search and reuse the last
// correspondences once the increment is below alpha times the convergence threshold.
struct NnsSkipParams {
  bool enabled = true;
  double alpha = 2.0;

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled);
    v.field("alpha", alpha, common::Limits<double>{0.0, 1000.0});
  }
};

// LIO-SAM's scan-to-map defaults where it has one.
struct ScanMatchParams {
  int max_iterations = 30;
  int neighbors = 5;                     // k of the k-NN fits
  double max_neighbor_distance_m = 1.0;  // every neighbour this close (LIO-SAM: sq. dist < 1)
  double plane_fit_threshold_m = 0.2;    // every neighbour this close to the fitted plane
  double line_eigen_ratio = 3.0;         // largest / second eigenvalue of a valid line fit
  double max_residual_m = 1.0;           // correspondences farther at search time are dropped
  double huber_delta_m = 0.1;            // robust weight w = min(1, delta / |r|)
  double lm_lambda = 1e-4;               // damping: (H + lambda diag(H)) dx = -g
  // Converged once the rotation and translation increments are both below these
  // (LIO-SAM: 0.05 deg and 0.05 cm).
  double convergence_rotation_rad = 8.726646259971648e-4;
  double convergence_translation_m = 5e-4;
  // Degeneracy (Zhang, Kaess, Singh 2016), judged relative to the problem: J^T W J is scaled
  // to information per unit weight (translation) and per unit weight and mean squared lever
  // arm (rotation), so its eigenvalues lie in [0, ~1] whatever the number of correspondences
  // or the size of the scene. Eigen-directions below this get no update; judged again at
  // every linearization.
  double degeneracy_relative_eigenvalue = 0.01;
  // A VIO guess as a prior of a degenerate match (issue #14), in the same relative units: on
  // every direction whose scaled eigenvalue is below guess_prior_below, information of
  // guess_prior_relative times the best a scan can give, so the weakly held directions follow
  // the VIO and the strong ones the LiDAR alone. Without a VIO guess (LIO only), or at 0, the
  // degenerate directions are projected out instead; a scan that is not degenerate never gets
  // the prior (estimator/registration/README.md has the measurements behind these values).
  double guess_prior_relative = 1.0;
  double guess_prior_below = 0.1;
  int min_correspondences = 50;  // fewer: the iteration stops, the match failed
  // The verdict (ScanMatchStatus): a match is failed when, at its last linearization, fewer
  // than min_inlier_fraction of the feature points lie within inlier_distance_m of their line
  // or plane, or the weighted RMS residual exceeds max_rms_residual_m, or it stopped without
  // converging while its last step was still unconverged_step_factor x the thresholds (1: any
  // match that did not converge within max_iterations; on the simulator's walks none needs
  // more than 10 iterations, while a match 1 m off can run out of them at a 0.15 m RMS).
  double inlier_distance_m = 0.1;
  double min_inlier_fraction = 0.2;
  double max_rms_residual_m = 0.15;
  double unconverged_step_factor = 1.0;
  // Reused neighbourhoods (neighbor_cache.hpp): each point keeps neighbourhood_extra more
  // candidates than `neighbors`, within max_neighbor_distance_m + neighbourhood_margin_m, and
  // later iterations answer from them when that is provably exact. Same correspondences, far
  // fewer map searches.
  bool reuse_neighborhoods = true;
  int neighborhood_extra = 3;
  double neighborhood_margin_m = 0.1;

  template <class V>
  void visit(V& v) {
    v.field("max_iterations", max_iterations, common::Limits<int>{1, 1000});
    v.field("neighbors", neighbors, common::Limits<int>{3, 50});
    v.field("max_neighbor_distance_m", max_neighbor_distance_m, common::Limits<double>{0.01, 100.0});
    v.field("plane_fit_threshold_m", plane_fit_threshold_m, common::Limits<double>{0.0, 10.0});
    v.field("line_eigen_ratio", line_eigen_ratio, common::Limits<double>{1.0, 1000.0});
    v.field("max_residual_m", max_residual_m, common::Limits<double>{0.0, 100.0});
    v.field("huber_delta_m", huber_delta_m, common::Limits<double>{1e-6, 100.0});
    v.field("lm_lambda", lm_lambda, common::Limits<double>{0.0, 1e6});
    v.degrees("convergence_rotation_deg", convergence_rotation_rad, common::Limits<double>{0.0, 10.0});
    v.field("convergence_translation_m", convergence_translation_m, common::Limits<double>{0.0, 1.0});
    v.field("degeneracy_relative_eigenvalue", degeneracy_relative_eigenvalue, common::Limits<double>{0.0, 1.0});
    v.field("guess_prior_relative", guess_prior_relative, common::Limits<double>{0.0, 100.0});
    v.field("guess_prior_below", guess_prior_below, common::Limits<double>{0.0, 1.0});
    v.field("min_correspondences", min_correspondences, common::Limits<int>{6, 1000000});
    v.field("inlier_distance_m", inlier_distance_m, common::Limits<double>{1e-6, 100.0});
    v.field("min_inlier_fraction", min_inlier_fraction, common::Limits<double>{0.0, 1.0});
    v.field("max_rms_residual_m", max_rms_residual_m, common::Limits<double>{1e-6, 100.0});
    v.field("unconverged_step_factor", unconverged_step_factor, common::Limits<double>{1.0, 1e9});
    v.field("reuse_neighborhoods", reuse_neighborhoods);
    v.field("neighborhood_extra", neighborhood_extra, common::Limits<int>{0, 50});
    v.field("neighborhood_margin_m", neighborhood_margin_m, common::Limits<double>{0.0, 10.0});
  }
};

// Keyframes (LIO-SAM: surroundingkeyframeAdding{Dist,Angle}Threshold and the local map of
// keyframes within surroundingKeyframeSearchRadius).
struct KeyframeParams {
  double distance_m = 1.0;
  double angle_rad = 0.2;
  double surrounding_radius_m = 50.0;  // kd_tree: keyframes this close to the scan form the map
  int max_keyframes = 1000;            // stored keyframe clouds; the oldest go first
  // Voxel of the edge map (LIO-SAM's mappingCornerLeafSize); the planar map uses
  // map.voxel_size_m (mappingSurfLeafSize 0.4).
  double edge_leaf_m = 0.2;

  template <class V>
  void visit(V& v) {
    v.field("distance_m", distance_m, common::Limits<double>{0.0, 1000.0});
    v.degrees("angle_deg", angle_rad, common::Limits<double>{0.0, 180.0});
    v.field("surrounding_radius_m", surrounding_radius_m, common::Limits<double>{1.0, 10000.0});
    v.field("max_keyframes", max_keyframes, common::Limits<int>{1, 1000000});
    v.field("edge_leaf_m", edge_leaf_m, common::Limits<double>{0.0, 10.0});
  }
};

}  // namespace emvlio::registration
