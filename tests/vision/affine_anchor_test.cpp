// The affine re-alignment against a known warp: a textured image and its affine-warped copy
// (scale 1.25, shear 0.2, as the near ground does in half a second). From a guess 0.4 px off,
// refine_affine must land on the true image of the patch centre; a guess it cannot explain
// (beyond max_shift_px) or a patch that is not in the image must be refused.
#include "estimator/vision/affine_anchor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

namespace emvlio::vision {
namespace {

cv::Mat texture(int w, int h) {
  cv::Mat noise(h / 4, w / 4, CV_8UC1);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> u(0, 255);
  for (int y = 0; y < noise.rows; ++y)
    for (int x = 0; x < noise.cols; ++x) noise.at<unsigned char>(y, x) = static_cast<unsigned char>(u(rng));
  cv::Mat img;
  cv::resize(noise, img, cv::Size(w, h), 0, 0, cv::INTER_CUBIC);  // smooth blobs, like magnified texture
  return img;
}

TEST(AffineAnchor, RecoversTheTrueCentreUnderAKnownAffineWarp) {
  const cv::Mat first = texture(200, 200);
  // second(x) = first(A^-1 (x - t)): a point p of the first image appears at A p + t.
  const cv::Matx22f A(1.25f, 0.2f, 0.0f, 1.15f);
  const cv::Point2f t(-30.f, -20.f);
  const cv::Matx23f forward(A(0, 0), A(0, 1), t.x, A(1, 0), A(1, 1), t.y);
  cv::Mat second;
  cv::warpAffine(first, second, cv::Mat(forward), first.size(), cv::INTER_CUBIC);
  AffineRefineParams p;
  int judged = 0;
  for (float y = 70.f; y <= 110.f; y += 10.f)
    for (float x = 70.f; x <= 110.f; x += 10.f) {
      const cv::Point2f start(x + 0.3f, y - 0.2f);
      const cv::Point2f truth(A(0, 0) * start.x + A(0, 1) * start.y + t.x, A(1, 0) * start.x + A(1, 1) * start.y + t.y);
      AffineAnchor anchor = make_anchor(first, start, p);
      ASSERT_FALSE(anchor.patch.empty());
      anchor.warp = cv::Matx23f(1.2f, 0.15f, 0, 0.0f, 1.1f, 0);  // last frame's shape, roughly
      const auto got = refine_affine(second, truth + cv::Point2f(0.3f, -0.25f), anchor, p);
      ASSERT_TRUE(got.has_value()) << x << "," << y;
      EXPECT_LT(std::hypot(got->x - truth.x, got->y - truth.y), 0.05) << x << "," << y;
      EXPECT_NEAR(anchor.warp(0, 0), A(0, 0), 0.02);
      EXPECT_NEAR(anchor.warp(0, 1), A(0, 1), 0.02);
      ++judged;
    }
  EXPECT_EQ(judged, 25);
}

TEST(AffineAnchor, RefusesWhatItCannotExplain) {
  const cv::Mat first = texture(200, 200);
  AffineRefineParams p;
  EXPECT_TRUE(make_anchor(first, cv::Point2f(3.f, 100.f), p).patch.empty());  // patch leaves the image
  AffineAnchor anchor = make_anchor(first, cv::Point2f(100.f, 100.f), p);
  // The same image, the guess 3 px off: the alignment goes back to (100, 100), beyond max_shift_px.
  EXPECT_FALSE(refine_affine(first, cv::Point2f(103.f, 100.f), anchor, p).has_value());
  EXPECT_FALSE(refine_affine(first, cv::Point2f(199.f, 100.f), anchor, p).has_value());  // window leaves the image
  const auto back = refine_affine(first, cv::Point2f(100.3f, 99.8f), anchor, p);
  ASSERT_TRUE(back.has_value());
  EXPECT_LT(std::hypot(back->x - 100.f, back->y - 100.f), 0.05);
}

}  // namespace
}  // namespace emvlio::vision
