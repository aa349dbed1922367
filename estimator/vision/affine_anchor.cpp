#include "estimator/vision/affine_anchor.hpp"

#include <cmath>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace emvlio::vision {

namespace {
cv::Point2f patch_centre(const AffineRefineParams& p) {
  const float c = 0.5f * static_cast<float>(p.patch_px - 1);
  return {c, c};
}

cv::Point2f apply(const cv::Matx23f& w, cv::Point2f x) {
  return {w(0, 0) * x.x + w(0, 1) * x.y + w(0, 2), w(1, 0) * x.x + w(1, 1) * x.y + w(1, 2)};
}

// A plausible change of shape: no flip, no collapse, at most 2x either way.
bool plausible(const cv::Matx23f& w) {
  const double det = static_cast<double>(w(0, 0)) * w(1, 1) - static_cast<double>(w(0, 1)) * w(1, 0);
  return det > 0.25 && det < 4.0 && std::abs(w(0, 1)) < 1.0 && std::abs(w(1, 0)) < 1.0;
}
}  // namespace

AffineAnchor make_anchor(const cv::Mat& grey, cv::Point2f at, const AffineRefineParams& p) {
  AffineAnchor a;
  const float half = 0.5f * static_cast<float>(p.patch_px) + 1.0f;
  if (at.x < half || at.y < half || at.x > static_cast<float>(grey.cols) - half ||
      at.y > static_cast<float>(grey.rows) - half)
    return a;
  cv::Mat patch;
  cv::getRectSubPix(grey, cv::Size(p.patch_px, p.patch_px), at, patch, CV_32F);
  a.patch = patch;
  return a;
}

std::optional<cv::Point2f> refine_affine(const cv::Mat& grey, cv::Point2f guess, AffineAnchor& anchor,
                                         const AffineRefineParams& p) {
  if (anchor.patch.empty()) return std::nullopt;
  // The patch and a margin for its change of shape: ECC differentiates its whole input image.
  const int r = p.patch_px / 2 + p.patch_px / 4 + 2;
  const cv::Rect roi(static_cast<int>(std::lround(guess.x)) - r, static_cast<int>(std::lround(guess.y)) - r,
                     2 * r + 1, 2 * r + 1);
  if ((roi & cv::Rect(0, 0, grey.cols, grey.rows)) != roi) return std::nullopt;
  cv::Mat window;
  grey(roi).convertTo(window, CV_32F);
  cv::Matx23f w = anchor.warp;
  const cv::Point2f c = patch_centre(p);
  const cv::Point2f origin(static_cast<float>(roi.x), static_cast<float>(roi.y));
  // Keep the shape, move the centre to the guess.
  const cv::Point2f moved = guess - origin - apply(cv::Matx23f(w(0, 0), w(0, 1), 0, w(1, 0), w(1, 1), 0), c);
  w(0, 2) = moved.x;
  w(1, 2) = moved.y;
  cv::Mat warp(w);
  double rho = 0.0;
  try {
    rho = cv::findTransformECC(anchor.patch, window, warp, cv::MOTION_AFFINE,
                               cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                                p.max_iterations, p.epsilon),
                               cv::noArray(), 1);
  } catch (const cv::Exception&) {
    return std::nullopt;  // did not converge: the KLT position stands
  }
  const cv::Matx23f aligned(warp);
  if (rho < p.min_correlation || !plausible(aligned)) return std::nullopt;
  const cv::Point2f at = apply(aligned, c) + origin;
  if (std::hypot(at.x - guess.x, at.y - guess.y) > p.max_shift_px) return std::nullopt;
  anchor.warp = aligned;
  return at;
}

}  // namespace emvlio::vision
