#pragma once
// Drift correction of a KLT track (feature_tracker.cpp only; OpenCV types). Frame-to-frame
// KLT matches translated windows; where the view changes the patch's shape (the ground ahead
// of a walking camera grows and shears by 30 % in half a second) its translation-only optimum
// slides off the point by ~0.1 px a frame, and that adds up. Each track keeps the patch it
// started from; the tracked position is re-aligned to it with an affine warp (OpenCV's ECC,
// Evangelidis & Psarakis 2008), so the error no longer accumulates.
#include <optional>

#include <opencv2/core.hpp>

namespace emvlio::vision {

struct AffineAnchor {
  cv::Mat patch;  // the first image around the first position (CV_32F), empty: none
  cv::Matx23f warp = cv::Matx23f(1, 0, 0, 0, 1, 0);  // patch -> image; last linear part
};

struct AffineRefineParams {
  int patch_px = 21;             // side of the anchor patch
  int max_iterations = 10;
  double epsilon = 1e-2;         // ECC's convergence on the warp increment
  double min_correlation = 0.9;  // ECC's correlation coefficient to accept
  double max_shift_px = 2.0;     // from the KLT position
};

// The patch around `at` (sub-pixel) in `grey` (CV_8U), empty when it does not fit.
AffineAnchor make_anchor(const cv::Mat& grey, cv::Point2f at, const AffineRefineParams& p);

// The position in `grey` of the anchor's centre, aligned from the KLT position `guess`;
// nullopt when the alignment fails or disagrees (then the KLT position stands). Updates the
// anchor's warp on success (the next frame starts from it).
std::optional<cv::Point2f> refine_affine(const cv::Mat& grey, cv::Point2f guess, AffineAnchor& anchor,
                                         const AffineRefineParams& p);

}  // namespace emvlio::vision
