// The camera models against themselves (round trips), the Kannala-Brandt definition written out
// here, and numeric differentiation (the Jacobians). OpenCV is the oracle in opencv_oracle_test.
#include "estimator/vision/camera_model.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tests/vision/test_cameras.hpp"

namespace emvlio::vision {
namespace {

std::vector<common::CameraParams> real_cameras() {
  return {testing::euroc_left(), testing::ncd_cam0()};
}

// A point seen at a random pixel of the image (1 px beyond its border), at a random depth.
Eigen::Vector3d random_visible_point(const CameraModel& cam, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, cam.width()), v(-1.0, cam.height()), depth(0.3, 40.0);
  const UnprojectResult r = cam.unproject({u(rng), v(rng)});
  EXPECT_TRUE(r.converged);
  return r.bearing * depth(rng);
}

// Every 2nd pixel of the image and its 1 px frame: unproject, then project, lands where it
// started.
TEST(CameraModel, ProjectUndoesUnprojectOnADensePixelGrid) {
  for (const auto& params : real_cameras()) {
    const CameraModel cam(params);
    double worst = 0.0;
    int failed = 0;
    for (int v = -1; v <= cam.height(); v += 2)
      for (int u = -1; u <= cam.width(); u += 2) {
        const UnprojectResult ray = cam.unproject(Eigen::Vector2d(u, v));
        if (!ray.converged) {
          ++failed;
          continue;
        }
        EXPECT_NEAR(ray.bearing.norm(), 1.0, 1e-14);
        const ProjectResult px = cam.project(ray.bearing);
        ASSERT_TRUE(px.valid);
        worst = std::max(worst, (px.pixel - Eigen::Vector2d(u, v)).norm());
      }
    EXPECT_EQ(failed, 0) << params.id;
    EXPECT_LT(worst, 1e-8) << params.id;
    RecordProperty(params.id + "_worst_px", testing::sci(worst));
  }
}

// The other way round: random points project and unproject to their own direction.
TEST(CameraModel, UnprojectUndoesProjectForRandomPoints) {
  std::mt19937 rng(11);
  for (const auto& params : real_cameras()) {
    const CameraModel cam(params);
    std::uniform_real_distribution<double> n(-1.2, 1.2), z(0.2, 50.0);
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
      const Eigen::Vector3d p = Eigen::Vector3d(n(rng), 0.75 * n(rng), 1.0) * z(rng);
      const ProjectResult px = cam.project(p);
      ASSERT_TRUE(px.valid);
      const UnprojectResult ray = cam.unproject(px.pixel);
      ASSERT_TRUE(ray.converged) << p.transpose();
      worst = std::max(worst, (ray.bearing - p.normalized()).norm());
    }
    EXPECT_LT(worst, 1e-10) << params.id;
  }
}

TEST(CameraModel, UndistortInvertsDistortToTheTolerance) {
  for (const auto& params : real_cameras()) {
    const CameraModel cam(params);
    for (double x = -1.3; x <= 1.3; x += 0.02)
      for (double y = -1.0; y <= 1.0; y += 0.02) {
        const Eigen::Vector2d p(x, y);
        const Eigen::Vector2d d = cam.distort(p);
        const UndistortResult back = cam.undistort(d);
        ASSERT_TRUE(back.converged) << params.id << " " << x << " " << y;
        EXPECT_LE((cam.distort(back.normalized) - d).norm(), kUndistortTolerance);
        EXPECT_NEAR((back.normalized - p).norm(), 0.0, 1e-9) << params.id << " " << x << " " << y;
        EXPECT_LE(back.iterations, 10);
      }
  }
}

TEST(CameraModel, EquidistantIsTheKannalaBrandtDefinition) {
  const common::CameraParams c = testing::ncd_cam0();
  const CameraModel cam(c);
  const Eigen::Vector3d p(0.7, -0.4, 1.3);
  const double r = std::hypot(p.x() / p.z(), p.y() / p.z()), th = std::atan(r);
  const auto& k = c.distortion;
  const double thd = th * (1 + k[0] * std::pow(th, 2) + k[1] * std::pow(th, 4) +
                           k[2] * std::pow(th, 6) + k[3] * std::pow(th, 8));
  const ProjectResult px = cam.project(p);
  ASSERT_TRUE(px.valid);
  EXPECT_NEAR(px.pixel.x(), cam.fx() * thd / r * p.x() / p.z() + cam.cx(), 1e-9);
  EXPECT_NEAR(px.pixel.y(), cam.fy() * thd / r * p.y() / p.z() + cam.cy(), 1e-9);
}

// A fisheye pixel whose ray is 100 deg off the axis: unproject gives that ray (behind the
// image plane); it has no normalized coordinates, so undistort reports failure.
TEST(CameraModel, EquidistantUnprojectsBeyondNinetyDegrees) {
  const common::CameraParams c = testing::ncd_cam0();
  const CameraModel cam(c);
  const double th = 100.0 * M_PI / 180.0, phi = 0.6;
  const auto& k = c.distortion;
  const double thd = th * (1 + k[0] * std::pow(th, 2) + k[1] * std::pow(th, 4) +
                           k[2] * std::pow(th, 6) + k[3] * std::pow(th, 8));
  const Eigen::Vector2d d(thd * std::cos(phi), thd * std::sin(phi));
  const UnprojectResult ray = cam.unproject(cam.to_pixel(d));
  ASSERT_TRUE(ray.converged);
  const Eigen::Vector3d expected(std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi), std::cos(th));
  EXPECT_NEAR((ray.bearing - expected).norm(), 0.0, 1e-12);
  EXPECT_FALSE(cam.undistort(d).converged);
}

TEST(CameraModel, PointsBehindTheCameraAreInvalid) {
  for (const auto& params : real_cameras()) {
    const CameraModel cam(params);
    EXPECT_FALSE(cam.project({0.1, 0.2, -1.0}).valid);
    EXPECT_FALSE(cam.project({0.1, 0.2, 0.0}).valid);
    EXPECT_FALSE(cam.project({NAN, 0.2, 1.0}).valid);
    EXPECT_TRUE(cam.project({0.1, 0.2, 1e-3}).valid);
  }
}

// r_d = r (1 - 0.8 r^2) has its maximum 0.43 at r = 0.645: beyond it no undistorted point
// exists, and the iteration must say so instead of returning a point.
TEST(CameraModel, RadtanWithoutAnInverseDoesNotConverge) {
  common::CameraParams c = testing::euroc_left();
  c.distortion << -0.8, 0.0, 0.0, 0.0;
  const CameraModel cam(c);
  EXPECT_FALSE(cam.undistort({0.6, 0.0}).converged);
  EXPECT_FALSE(cam.unproject(cam.to_pixel({0.45, 0.1})).converged);
  EXPECT_TRUE(cam.undistort({0.3, 0.0}).converged);
}

TEST(CameraModel, RejectsBadIntrinsics) {
  common::CameraParams c = testing::ncd_cam0();
  c.intrinsics[0] = 0.0;
  EXPECT_THROW(CameraModel{c}, std::invalid_argument);
  c = testing::ncd_cam0();
  c.distortion[2] = NAN;
  EXPECT_THROW(CameraModel{c}, std::invalid_argument);
}

// Central differences with a step scaled to the point; the truncation error is O(h^2).
Eigen::Matrix<double, 2, 3> numeric_project_jacobian(const CameraModel& cam, const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 2, 3> J;
  const double h = 1e-5 * p.norm();
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d dp = Eigen::Vector3d::Unit(i) * h;
    J.col(i) = (cam.project(p + dp).pixel - cam.project(p - dp).pixel) / (2.0 * h);
  }
  return J;
}

TEST(CameraModel, ProjectJacobianMatchesCentralDifferences) {
  std::mt19937 rng(5);
  for (const auto& params : real_cameras()) {
    const CameraModel cam(params);
    double worst = 0.0;
    for (int i = 0; i < 5000; ++i) {
      const Eigen::Vector3d p = random_visible_point(cam, rng);
      const Eigen::Matrix<double, 2, 3> analytic = cam.project_jacobian(p);
      const Eigen::Matrix<double, 2, 3> numeric = numeric_project_jacobian(cam, p);
      worst = std::max(worst, (analytic - numeric).norm() / numeric.norm());
    }
    EXPECT_LT(worst, 1e-7) << params.id;
    RecordProperty(params.id + "_worst_relative_error", testing::sci(worst));
  }
}

// On and next to the optical axis, where the equidistant scale theta_d / r is 0 / 0.
TEST(CameraModel, JacobiansHoldOnTheOpticalAxis) {
  for (const auto& params : real_cameras()) {
    const CameraModel cam(params);
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(1e-9, -2e-9, 2),
                                     Eigen::Vector3d(1e-4, 3e-4, 2)}) {
      const Eigen::Matrix<double, 2, 3> numeric = numeric_project_jacobian(cam, p);
      EXPECT_LT((cam.project_jacobian(p) - numeric).norm() / numeric.norm(), 1e-7)
          << params.id << " " << p.transpose();
    }
  }
}

TEST(CameraModel, DistortJacobianMatchesCentralDifferences) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> n(-1.2, 1.2);
  for (const auto& params : real_cameras()) {
    const CameraModel cam(params);
    double worst = 0.0;
    for (int i = 0; i < 5000; ++i) {
      const Eigen::Vector2d p(n(rng), n(rng));
      Eigen::Matrix2d numeric;
      const double h = 1e-6;
      for (int j = 0; j < 2; ++j) {
        const Eigen::Vector2d dp = Eigen::Vector2d::Unit(j) * h;
        numeric.col(j) = (cam.distort(p + dp) - cam.distort(p - dp)) / (2.0 * h);
      }
      worst = std::max(worst, (cam.distort_jacobian(p) - numeric).norm());
    }
    EXPECT_LT(worst, 1e-8) << params.id;
  }
}

}  // namespace
}  // namespace emvlio::vision
