#pragma once
// Drift correction of a KLT track (feature_tracker.cpp only; OpenCV types). Frame-to-frame
// KLT matches translated windows; where the view changes the patch's shape (the ground ahead
// of a walking camera grows and shears by 30 % in half a second) its translation-only optimum
// slides off the point by ~0.1 px a frame, and that adds up. Each track keeps the patch it
// started from; the tracked position is re-aligned to it with an affine warp, so the error no
// longer accumulates. The alignment is inverse-compositional Lucas–Kanade (Baker & Matthews,
// "Lucas-Kanade 20 Years On", 2004): the template's steepest-descent images and Hessian are
// computed once per track, so an iteration costs one bilinear resampling of the patch. Both
// patches are normalized to zero mean and unit variance, so a change of gain or exposure does
// not bias it (the acceptance test is their correlation coefficient, as in ECC).
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

namespace emvlio::vision {

struct AffineAnchor {
  cv::Mat patch;                    // first patch, normalized (CV_32F, patch_px^2); empty: none
  std::vector<float> steepest;      // 6 images of patch_px^2: grad T . dW/dp_i
  cv::Matx66d hessian_inverse;      // of the Gauss-Newton normal equations, fixed (IC)
  // Centred patch coordinates u -> image: x = A u + t, t the image of the patch centre. The
  // linear part A is the last accepted shape (the next frame starts from it).
  cv::Matx23f warp = cv::Matx23f(1, 0, 0, 0, 1, 0);
  int refusals_in_a_row = 0;  // kept by the tracker
};

struct AffineRefineParams {
  int patch_px = 21;             // side of the anchor patch (odd)
  int max_iterations = 5;
  double epsilon = 3e-2;         // px: stop when no patch corner moves more in one step
  double min_correlation = 0.9;  // of the aligned patches, to accept
  double max_shift_px = 2.0;     // from the KLT position
};

// The patch around `at` (sub-pixel) in `grey` (CV_8U), empty when it does not fit or has
// too little texture to be aligned.
AffineAnchor make_anchor(const cv::Mat& grey, cv::Point2f at, const AffineRefineParams& p);

// The position in `grey` (CV_8U) of the anchor's centre, aligned from the KLT position
// `guess`; nullopt when the alignment fails or disagrees (then the KLT position stands).
// Updates the anchor's warp on success.
std::optional<cv::Point2f> refine_affine(const cv::Mat& grey, cv::Point2f guess, AffineAnchor& anchor,
                                         const AffineRefineParams& p);

}  // namespace emvlio::vision
