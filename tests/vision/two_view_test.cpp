// The five-point relative pose and the PnP pose on synthetic bearings with outliers: the
// recovered motion must match the one that made the bearings, and the outliers be marked.
#include <gtest/gtest.h>

#include <random>

#include "estimator/common/lie.hpp"
#include "estimator/vision/two_view.hpp"

namespace emvlio::vision {
namespace {

struct Scene {
  std::vector<Eigen::Vector3d> points;  // in camera a
  Eigen::Isometry3d T_b_a = Eigen::Isometry3d::Identity();
  Scene() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 200; ++k) points.emplace_back(3 * u(rng), 2 * u(rng), 6 + 3 * u(rng));
    T_b_a.linear() = common::so3_exp(Eigen::Vector3d(0.05, -0.12, 0.03));
    T_b_a.translation() = Eigen::Vector3d(0.4, -0.1, 0.15);
  }
};

TEST(TwoView, FivePointRecoversTheMotionAndMarksOutliers) {
  const Scene s;
  std::vector<Eigen::Vector3d> a, b;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    a.push_back(s.points[k].normalized());
    Eigen::Vector3d pb = s.T_b_a * s.points[k];
    if (k % 5 == 0) pb += Eigen::Vector3d(u(rng), u(rng), 0.0) * pb.z();  // 20 % outliers
    b.push_back(pb.normalized());
  }
  const auto rel = relative_pose_five_point(a, b, TwoViewParams{});
  ASSERT_TRUE(rel.has_value());
  EXPECT_LT(common::rotation_angle(rel->R_b_a.transpose() * s.T_b_a.linear()), 1e-6);
  EXPECT_GT(rel->t_b_a.dot(s.T_b_a.translation().normalized()), 1.0 - 1e-9);
  int wrong = 0;
  for (std::size_t k = 0; k < a.size(); ++k) wrong += rel->inliers[k] == (k % 5 == 0);
  EXPECT_LE(wrong, 2);  // an outlier can fall on its epipolar line by chance
  EXPECT_GE(rel->inlier_count, 155);
}

TEST(TwoView, TooFewOrBackwardBearingsGiveNothing) {
  const Scene s;
  std::vector<Eigen::Vector3d> a, b;
  for (std::size_t k = 0; k < 12; ++k) {
    a.push_back(s.points[k].normalized());
    b.push_back((s.T_b_a * s.points[k]).normalized());
  }
  EXPECT_FALSE(relative_pose_five_point(a, b, TwoViewParams{}).has_value());  // 12 < min_inliers
  for (auto& v : a) v = -v;  // behind the camera: left out
  TwoViewParams few;
  few.min_inliers = 5;
  EXPECT_FALSE(relative_pose_five_point(a, b, few).has_value());
}

TEST(TwoView, PnpRecoversTheCameraPose) {
  const Scene s;
  std::vector<Eigen::Vector3d> bearings;
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    Eigen::Vector3d pb = s.T_b_a * s.points[k];
    if (k % 7 == 0) pb.x() += 0.5 * pb.z();  // outliers
    bearings.push_back(pb.normalized());
  }
  const auto T = pose_from_points(s.points, bearings, TwoViewParams{});
  ASSERT_TRUE(T.has_value());
  EXPECT_LT((T->translation() - s.T_b_a.translation()).norm(), 1e-6);
  EXPECT_LT(common::rotation_angle(T->linear().transpose() * s.T_b_a.linear()), 1e-6);
}

}  // namespace
}  // namespace emvlio::vision
