#include "estimator/vision/affine_anchor.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <opencv2/imgproc.hpp>

namespace emvlio::vision {

namespace {
// The warp's parameters p (Baker & Matthews' affine form, in patch coordinates scaled by the
// half side h so that all six are in pixels at the patch corner):
//   W(u; p) = u + (1/h) [p0 p1; p2 p3] u + [p4; p5].
using Params6 = cv::Vec6d;

double half_side(int patch_px) { return 0.5 * static_cast<double>(patch_px - 1); }

// Zero mean, unit variance; false when the values are (nearly) constant.
bool normalize(std::vector<float>& v, float& scale) {
  Eigen::Map<Eigen::VectorXf> x(v.data(), static_cast<Eigen::Index>(v.size()));
  const float mean = x.mean();
  x.array() -= mean;  // then the variance: no cancellation
  const double var = static_cast<double>(x.squaredNorm()) / static_cast<double>(v.size());
  if (!(var > 4.0)) return false;  // < 2 grey levels of spread: nothing to align
  scale = static_cast<float>(1.0 / std::sqrt(var));
  x *= scale;
  return true;
}

// The bilinear samples of `grey` at A u + t for every patch pixel u; false when a corner of
// the warped patch leaves the image (then, the warp being affine, no pixel does).
bool sample(const cv::Mat& grey, const cv::Matx23f& w, int patch_px, std::vector<float>& out) {
  const float h = static_cast<float>(half_side(patch_px));
  for (float sy : {-h, h})
    for (float sx : {-h, h}) {
      const float x = w(0, 0) * sx + w(0, 1) * sy + w(0, 2), y = w(1, 0) * sx + w(1, 1) * sy + w(1, 2);
      if (!(x >= 0.f && y >= 0.f && x < static_cast<float>(grey.cols - 1) && y < static_cast<float>(grey.rows - 1)))
        return false;
    }
  out.resize(static_cast<std::size_t>(patch_px) * patch_px);
  const unsigned char* base = grey.ptr<unsigned char>();
  const std::size_t step = grey.step[0];
  float* o = out.data();
  for (int r = 0; r < patch_px; ++r) {
    const float uy = static_cast<float>(r) - h;
    float x = w(0, 1) * uy + w(0, 2) - w(0, 0) * h, y = w(1, 1) * uy + w(1, 2) - w(1, 0) * h;
    for (int c = 0; c < patch_px; ++c, x += w(0, 0), y += w(1, 0)) {
      const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);  // x, y >= 0: truncation is floor
      const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
      const unsigned char* p0 = base + static_cast<std::size_t>(y0) * step + x0;
      const unsigned char* p1 = p0 + step;
      const float top = static_cast<float>(p0[0]) + fx * static_cast<float>(p0[1] - p0[0]);
      const float bottom = static_cast<float>(p1[0]) + fx * static_cast<float>(p1[1] - p1[0]);
      *o++ = top + fy * (bottom - top);
    }
  }
  return true;
}

// W <- W o W(dp)^-1 (the inverse-compositional update).
cv::Matx23f compose_inverse(const cv::Matx23f& w, const Params6& dp, double h) {
  const cv::Matx22d L(1.0 + dp[0] / h, dp[1] / h, dp[2] / h, 1.0 + dp[3] / h);
  const cv::Matx22d Li = L.inv();
  const cv::Matx22d A(w(0, 0), w(0, 1), w(1, 0), w(1, 1));
  const cv::Matx22d AL = A * Li;
  const cv::Vec2d t = cv::Vec2d(w(0, 2), w(1, 2)) - AL * cv::Vec2d(dp[4], dp[5]);
  return cv::Matx23f(static_cast<float>(AL(0, 0)), static_cast<float>(AL(0, 1)), static_cast<float>(t[0]),
                     static_cast<float>(AL(1, 0)), static_cast<float>(AL(1, 1)), static_cast<float>(t[1]));
}

// A plausible change of shape: no flip, no collapse, at most 2x either way.
bool plausible(const cv::Matx23f& w) {
  const double det = static_cast<double>(w(0, 0)) * w(1, 1) - static_cast<double>(w(0, 1)) * w(1, 0);
  return det > 0.25 && det < 4.0 && std::abs(w(0, 1)) < 1.0 && std::abs(w(1, 0)) < 1.0;
}

using FloatVector = Eigen::Map<const Eigen::VectorXf>;
using SteepestImages = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, 6>>;  // one column each

double dot(const float* a, const float* b, std::size_t n) {
  const auto m = static_cast<Eigen::Index>(n);
  return static_cast<double>(FloatVector(a, m).dot(FloatVector(b, m)));  // Eigen vectorizes it
}
}  // namespace

AffineAnchor make_anchor(const cv::Mat& grey, cv::Point2f at, const AffineRefineParams& p) {
  AffineAnchor a;
  const int n = p.patch_px;
  const float half = 0.5f * static_cast<float>(n) + 2.0f;
  if (n < 3 || at.x < half || at.y < half || at.x > static_cast<float>(grey.cols) - half ||
      at.y > static_cast<float>(grey.rows) - half)
    return a;
  cv::Mat ring;  // one pixel wider on every side, for central differences
  cv::getRectSubPix(grey, cv::Size(n + 2, n + 2), at, ring, CV_32F);
  std::vector<float> t(static_cast<std::size_t>(n) * n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) t[static_cast<std::size_t>(r) * n + c] = ring.at<float>(r + 1, c + 1);
  float scale = 1.f;
  if (!normalize(t, scale)) return a;
  const double h = half_side(n);
  const std::size_t m = t.size();
  a.steepest.resize(m * 6);
  float* sd = a.steepest.data();  // grad T . dW/dp_i = [gx ux, gx uy, gy ux, gy uy, gx, gy]
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const std::size_t k = static_cast<std::size_t>(r) * n + c;
      const float gx = 0.5f * scale * (ring.at<float>(r + 1, c + 2) - ring.at<float>(r + 1, c));
      const float gy = 0.5f * scale * (ring.at<float>(r + 2, c + 1) - ring.at<float>(r, c + 1));
      const float ux = static_cast<float>((c - h) / h), uy = static_cast<float>((r - h) / h);
      sd[k] = gx * ux, sd[m + k] = gx * uy, sd[2 * m + k] = gy * ux, sd[3 * m + k] = gy * uy;
      sd[4 * m + k] = gx, sd[5 * m + k] = gy;
    }
  cv::Matx66d H;
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = 0; j <= i; ++j) H(i, j) = H(j, i) = dot(sd + i * m, sd + j * m, m);
  // An edge or a blob too smooth to pin all six parameters would let the warp slide.
  cv::Matx<double, 6, 1> eigenvalues;
  cv::eigen(H, eigenvalues);
  if (!(eigenvalues(5) > 1e-3 * eigenvalues(0))) return a;
  a.hessian_inverse = H.inv(cv::DECOMP_CHOLESKY);
  a.patch = cv::Mat(n, n, CV_32F);
  std::copy(t.begin(), t.end(), a.patch.ptr<float>());
  return a;
}

std::optional<cv::Point2f> refine_affine(const cv::Mat& grey, cv::Point2f guess, AffineAnchor& anchor,
                                         const AffineRefineParams& p) {
  if (anchor.patch.empty() || anchor.patch.rows != p.patch_px) return std::nullopt;
  const double h = half_side(p.patch_px);
  cv::Matx23f w = anchor.warp;  // keep the shape, move the centre to the guess
  w(0, 2) = guess.x;
  w(1, 2) = guess.y;
  const float* t = anchor.patch.ptr<float>();
  std::vector<float> warped;
  float unused = 1.f;
  double rho = -1.0;  // the correlation coefficient at the last sampled warp
  for (int it = 0; it < p.max_iterations; ++it) {
    if (!sample(grey, w, p.patch_px, warped) || !normalize(warped, unused)) return std::nullopt;
    for (std::size_t k = 0; k < warped.size(); ++k) warped[k] -= t[k];  // the error image
    // Both unit variance and zero mean: |e|^2 = 2 N (1 - rho).
    rho = 1.0 - dot(warped.data(), warped.data(), warped.size()) / (2.0 * static_cast<double>(warped.size()));
    const auto m = static_cast<Eigen::Index>(warped.size());
    const Eigen::Matrix<float, 6, 1> sd_e = SteepestImages(anchor.steepest.data(), m, 6).transpose() * FloatVector(warped.data(), m);
    const Params6 b(sd_e[0], sd_e[1], sd_e[2], sd_e[3], sd_e[4], sd_e[5]);
    const Params6 dp = anchor.hessian_inverse * b;
    w = compose_inverse(w, dp, h);
    if (!plausible(w)) return std::nullopt;
    const double corner_step = std::hypot(dp[4], dp[5]) + std::max(std::abs(dp[0]) + std::abs(dp[1]),
                                                                    std::abs(dp[2]) + std::abs(dp[3]));
    if (corner_step < p.epsilon) break;
  }
  // rho is that of the warp before the last step, which moved no corner by epsilon or more.
  if (rho < p.min_correlation) return std::nullopt;
  const cv::Point2f at(w(0, 2), w(1, 2));
  if (std::hypot(at.x - guess.x, at.y - guess.y) > p.max_shift_px) return std::nullopt;
  anchor.warp = w;
  return at;
}

}  // namespace emvlio::vision
