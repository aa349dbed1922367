// OpenCV as the oracle of the camera models: cv::projectPoints (radtan, 4 coefficients
// k1 k2 p1 p2) and cv::fisheye::projectPoints (Kannala-Brandt k1..k4) on random points over
// each camera's field of view, and random camera parameters around the real ones.
#include <random>

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "estimator/vision/camera_model.hpp"
#include "tests/vision/test_cameras.hpp"

namespace emvlio::vision {
namespace {

// Random directions up to max_angle off the optical axis, at random depths.
std::vector<cv::Point3d> random_points(std::mt19937& rng, double max_angle_rad, int n) {
  std::uniform_real_distribution<double> cos_th(std::cos(max_angle_rad), 1.0), phi(-M_PI, M_PI),
      depth(0.2, 60.0);
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < n; ++i) {
    const double c = cos_th(rng), s = std::sqrt(1.0 - c * c), a = phi(rng), d = depth(rng);
    pts.emplace_back(d * s * std::cos(a), d * s * std::sin(a), d * c);
  }
  return pts;
}

double worst_disagreement(const CameraModel& cam, const std::vector<cv::Point3d>& pts,
                          const std::vector<cv::Point2d>& ref) {
  double worst = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const ProjectResult px = cam.project({pts[i].x, pts[i].y, pts[i].z});
    EXPECT_TRUE(px.valid);
    worst = std::max(worst, (px.pixel - Eigen::Vector2d(ref[i].x, ref[i].y)).norm());
  }
  return worst;
}

cv::Matx33d camera_matrix(const common::CameraParams& c) {
  const Eigen::Vector4d& k = c.intrinsics;
  return {k[0], 0, k[2], 0, k[1], k[3], 0, 0, 1};
}

cv::Vec4d coefficients(const common::CameraParams& c) {
  return {c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3]};
}

double radtan_disagreement(const common::CameraParams& c, std::mt19937& rng, double max_angle) {
  const std::vector<cv::Point3d> pts = random_points(rng, max_angle, 20000);
  std::vector<cv::Point2d> ref;
  const cv::Vec3d zero(0, 0, 0);
  cv::projectPoints(pts, zero, zero, camera_matrix(c), coefficients(c), ref);
  return worst_disagreement(CameraModel(c), pts, ref);
}

double fisheye_disagreement(const common::CameraParams& c, std::mt19937& rng, double max_angle) {
  const std::vector<cv::Point3d> pts = random_points(rng, max_angle, 20000);
  std::vector<cv::Point2d> ref;
  const cv::Vec3d zero(0, 0, 0);
  cv::fisheye::projectPoints(pts, ref, zero, zero, camera_matrix(c), coefficients(c));
  return worst_disagreement(CameraModel(c), pts, ref);
}

// EuRoC's left camera sees up to ~55 deg off axis in its corners.
TEST(OpenCvOracle, RadtanMatchesProjectPointsForEurocLeft) {
  std::mt19937 rng(1);
  const double worst = radtan_disagreement(testing::euroc_left(), rng, 55.0 * M_PI / 180.0);
  EXPECT_LT(worst, 1e-6);
  RecordProperty("worst_px", testing::sci(worst));
}

// The Alphasense fisheye: up to 85 deg off axis (its image reaches ~70 deg).
TEST(OpenCvOracle, EquidistantMatchesFisheyeProjectPointsForNewerCollegeCam0) {
  std::mt19937 rng(2);
  const double worst = fisheye_disagreement(testing::ncd_cam0(), rng, 85.0 * M_PI / 180.0);
  EXPECT_LT(worst, 1e-6);
  RecordProperty("worst_px", testing::sci(worst));
}

// Other lenses: every coefficient perturbed, so a swapped or mis-signed term shows even where
// the real lens has a near-zero coefficient (EuRoC's p2 is 2e-5).
TEST(OpenCvOracle, BothModelsMatchOpenCvForPerturbedCoefficients) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> scale(0.5, 2.0), tangential(-2e-3, 2e-3);
  for (int trial = 0; trial < 20; ++trial) {
    common::CameraParams radtan = testing::euroc_left();
    radtan.distortion[0] *= scale(rng);
    radtan.distortion[1] *= scale(rng);
    radtan.distortion[2] = tangential(rng);
    radtan.distortion[3] = tangential(rng);
    EXPECT_LT(radtan_disagreement(radtan, rng, 45.0 * M_PI / 180.0), 1e-6) << trial;
    common::CameraParams fisheye = testing::ncd_cam0();
    for (int i = 0; i < 4; ++i) fisheye.distortion[i] *= scale(rng);
    EXPECT_LT(fisheye_disagreement(fisheye, rng, 80.0 * M_PI / 180.0), 1e-6) << trial;
  }
}

}  // namespace
}  // namespace emvlio::vision
