#pragma once
// Tuning of the per-camera tracker (vision::FeatureTracker), the keys under vision.tracker.
#include "estimator/common/params.hpp"

namespace emvlio::vision {

struct FeatureTrackerParams {
  int max_features = 150;         // per camera (VINS-Mono's default)
  double min_distance_px = 25.0;  // between features, old and new
  double quality_level = 0.01;    // Shi-Tomasi: fraction of the strongest corner's eigenvalue
  int corner_block_size = 3;      // [px] window of the structure tensor
  // Grid equalization: new corners are detected cell by cell, each cell up to its share.
  int grid_cols = 4;
  int grid_rows = 3;
  int border_px = 3;  // features closer to the image edge are dropped
  // Pyramidal KLT (Bouguet).
  int klt_window_px = 21;
  int klt_pyramid_levels = 3;
  int klt_max_iterations = 30;
  double klt_epsilon = 0.01;
  // Smallest eigenvalue of the window's gradient matrix (per pixel, OpenCV's normalisation):
  // weaker windows are lost rather than left to drift.
  double klt_min_eigenvalue = 1e-4;
  // Forward-backward check: tracking back must land within this of the start [px].
  double max_forward_backward_px = 0.5;
  // RANSAC on the fundamental matrix of undistorted points at the camera's focal length.
  bool ransac = true;
  double ransac_threshold_px = 1.0;
  double ransac_confidence = 0.99;
  // Affine re-alignment of each tracked position to the track's first patch (inverse-
  // compositional Lucas-Kanade), which stops KLT's drift where the view deforms the patch
  // (affine_anchor.hpp): on the simulator's near ground 72-87 % -> 98-100 % of tracks within
  // 1 px after ten frames, for ~1.5x KLT's time (docs/BENCHMARKS.md: frontend/track_one_camera
  // against frontend/track_one_camera_klt_only).
  bool affine_refinement = true;
  // Each track is re-aligned every this many frames (staggered by id; 1 = every frame). Every
  // 2nd frame is as accurate on the simulator (KLT drifts ~0.1 px a frame) for less time.
  int affine_every_frames = 2;
  int affine_patch_px = 21;
  double affine_min_correlation = 0.9;
  double affine_max_shift_px = 0.5;
  // A track whose first patch is not found again this many refinements in a row is dropped.
  int affine_max_refusals = 2;
  // Contrast-limited histogram equalization before everything else.
  bool clahe = false;
  double clahe_clip_limit = 3.0;
  int clahe_tiles = 8;

  template <class V>
  void visit(V& v) {
    v.field("max_features", max_features, common::Limits<int>{1, 5000});
    v.field("affine_refinement", affine_refinement);
    v.field("affine_every_frames", affine_every_frames, common::Limits<int>{1, 1000});
    v.field("affine_patch_px", affine_patch_px, common::Limits<int>{5, 101});
    v.field("affine_min_correlation", affine_min_correlation, common::Limits<double>{0.0, 1.0});
    v.field("affine_max_shift_px", affine_max_shift_px, common::Limits<double>{0.0, 50.0});
    v.field("affine_max_refusals", affine_max_refusals, common::Limits<int>{1, 1000});
    v.field("min_distance_px", min_distance_px, common::Limits<double>{0.0, 500.0});
    v.field("quality_level", quality_level, common::Limits<double>{1e-6, 1.0});
    v.field("corner_block_size", corner_block_size, common::Limits<int>{3, 31});
    v.field("grid_cols", grid_cols, common::Limits<int>{1, 64});
    v.field("grid_rows", grid_rows, common::Limits<int>{1, 64});
    v.field("border_px", border_px, common::Limits<int>{0, 100});
    v.field("klt_window_px", klt_window_px, common::Limits<int>{5, 101});
    v.field("klt_pyramid_levels", klt_pyramid_levels, common::Limits<int>{0, 8});
    v.field("klt_max_iterations", klt_max_iterations, common::Limits<int>{1, 1000});
    v.field("klt_epsilon", klt_epsilon, common::Limits<double>{1e-6, 10.0});
    v.field("klt_min_eigenvalue", klt_min_eigenvalue, common::Limits<double>{0.0, 1.0});
    v.field("max_forward_backward_px", max_forward_backward_px, common::Limits<double>{0.01, 50.0});
    v.field("ransac", ransac);
    v.field("ransac_threshold_px", ransac_threshold_px, common::Limits<double>{0.01, 50.0});
    v.field("ransac_confidence", ransac_confidence, common::Limits<double>{0.5, 0.999999});
    v.field("clahe", clahe);
    v.field("clahe_clip_limit", clahe_clip_limit, common::Limits<double>{0.1, 100.0});
    v.field("clahe_tiles", clahe_tiles, common::Limits<int>{1, 64});
  }
};

}  // namespace emvlio::vision
