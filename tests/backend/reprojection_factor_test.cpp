// The multi-camera reprojection factor against its definition: zero at the truth, analytic
// Jacobians against central differences through the pose manifold (directly and through
// Ceres' Problem::Evaluate, which checks the lift to ambient coordinates), for cameras whose
// extrinsics are far from identity; the other camera's extrinsic must not explain a feature
// (the public code's multi-camera bug); and a pose solved from two cameras' features.
#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include <random>
#include <vector>

#include "estimator/backend/factors.hpp"
#include "estimator/backend/reprojection_factor.hpp"
#include "estimator/common/lie.hpp"

namespace emvlio::backend {
namespace {

using Pose7 = std::array<double, 7>;

Pose7 to_pose(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return {T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(), q.z(), q.w()};
}

Eigen::Isometry3d to_iso(const Pose7& x) {
  return common::make_isometry(Eigen::Quaterniond(x[6], x[3], x[4], x[5]).normalized(), Eigen::Vector3d(x[0], x[1], x[2]));
}

// x boxplus d on the manifold of factors.hpp: (p + d_p, q Exp(d_phi)).
Pose7 plus(const Pose7& x, const common::Vector6d& d) {
  Eigen::Isometry3d T = to_iso(x);
  Eigen::Isometry3d out = common::make_isometry(Eigen::Matrix3d(T.linear() * common::so3_exp(d.tail<3>())),
                                                Eigen::Vector3d(T.translation() + d.head<3>()));
  return to_pose(out);
}

// Two cameras of a rig, rotated and offset from the IMU like the Newer College Alphasense.
Eigen::Isometry3d camera_extrinsic(int c) {
  const Eigen::Vector3d rpy = c == 0 ? Eigen::Vector3d(-1.55, 0.02, -1.58) : Eigen::Vector3d(-1.6, 0.03, 1.5);
  const Eigen::Matrix3d R = common::so3_exp(Eigen::Vector3d(0, 0, rpy.z())) * common::so3_exp(Eigen::Vector3d(0, rpy.y(), 0)) *
                            common::so3_exp(Eigen::Vector3d(rpy.x(), 0, 0));
  return common::make_isometry(R, c == 0 ? Eigen::Vector3d(0.08, -0.05, 0.03) : Eigen::Vector3d(-0.06, 0.07, 0.02));
}

struct Scene {
  Eigen::Isometry3d T_wi_i, T_wi_j;
  std::vector<Eigen::Vector3d> points;  // world
};

Scene make_scene(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Scene s;
  s.T_wi_i = common::se3_exp((common::Vector6d() << 0.3, -0.2, 1.0, 0.1, -0.2, 0.3).finished());
  s.T_wi_j = s.T_wi_i * common::se3_exp((common::Vector6d() << 0.4, 0.1, -0.05, 0.05, 0.08, -0.1).finished());
  for (int c = 0; c < 2; ++c)
    for (int k = 0; k < 30; ++k) {  // in front of camera c at i, 2-12 m away
      const Eigen::Vector3d in_cam(0.8 * n(rng), 0.6 * n(rng), 2.0 + 10.0 * std::abs(n(rng)) / 3.0);
      s.points.push_back(s.T_wi_i * camera_extrinsic(c) * in_cam);
    }
  return s;
}

Eigen::Vector3d bearing(const Eigen::Isometry3d& T_wi, int c, const Eigen::Vector3d& p_w) {
  return ((T_wi * camera_extrinsic(c)).inverse() * p_w).normalized();
}

double inverse_depth(const Eigen::Isometry3d& T_wi, int c, const Eigen::Vector3d& p_w) {
  return 1.0 / ((T_wi * camera_extrinsic(c)).inverse() * p_w).norm();
}

constexpr double kScale = 460.0;  // px per radian: the residual in pixels

TEST(ReprojectionFactor, ZeroAtTheTruthAndTheOtherCamerasExtrinsicDoesNotExplainIt) {
  const Scene s = make_scene(1);
  const Pose7 xi = to_pose(s.T_wi_i), xj = to_pose(s.T_wi_j);
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    const int c = k < 30 ? 0 : 1;
    const ReprojectionFactor f(bearing(s.T_wi_i, c, s.points[k]), bearing(s.T_wi_j, c, s.points[k]), camera_extrinsic(c), kScale);
    Eigen::Vector2d r;
    ASSERT_TRUE(f.evaluate(xi.data(), xj.data(), inverse_depth(s.T_wi_i, c, s.points[k]), r, nullptr));
    EXPECT_LT(r.norm(), 1e-8) << k;
    // The same observations read with the other camera's extrinsic are off by many pixels.
    const ReprojectionFactor wrong(f.bearing_i(), f.bearing_j(), camera_extrinsic(1 - c), kScale);
    ASSERT_TRUE(wrong.evaluate(xi.data(), xj.data(), inverse_depth(s.T_wi_i, c, s.points[k]), r, nullptr));
    EXPECT_GT(r.norm(), 5.0) << k;
  }
}

// Central differences of the residual in the tangent space of each block.
ReprojectionJacobians numeric(const ReprojectionFactor& f, const Pose7& xi, const Pose7& xj, double lambda) {
  const double h = 1e-6;
  ReprojectionJacobians J;
  Eigen::Vector2d rp, rm;
  for (int d = 0; d < 6; ++d) {
    common::Vector6d e = common::Vector6d::Zero();
    e[d] = h;
    f.evaluate(plus(xi, e).data(), xj.data(), lambda, rp, nullptr);
    f.evaluate(plus(xi, -e).data(), xj.data(), lambda, rm, nullptr);
    J.pose_i.col(d) = (rp - rm) / (2 * h);
    f.evaluate(xi.data(), plus(xj, e).data(), lambda, rp, nullptr);
    f.evaluate(xi.data(), plus(xj, -e).data(), lambda, rm, nullptr);
    J.pose_j.col(d) = (rp - rm) / (2 * h);
  }
  const double hl = 1e-7 * lambda;
  f.evaluate(xi.data(), xj.data(), lambda + hl, rp, nullptr);
  f.evaluate(xi.data(), xj.data(), lambda - hl, rm, nullptr);
  J.inverse_depth = (rp - rm) / (2 * hl);
  return J;
}

// Away from the truth (perturbed poses and depth), so that no term vanishes by accident.
TEST(ReprojectionFactor, JacobiansMatchNumericDifferentiationDirectlyAndThroughCeres) {
  const Scene s = make_scene(2);
  const Pose7 xi = plus(to_pose(s.T_wi_i), (common::Vector6d() << 0.05, -0.03, 0.02, 0.01, 0.02, -0.015).finished());
  const Pose7 xj = plus(to_pose(s.T_wi_j), (common::Vector6d() << -0.04, 0.02, 0.03, -0.02, 0.01, 0.02).finished());
  for (std::size_t k = 0; k < s.points.size(); k += 7) {
    const int c = k < 30 ? 0 : 1;
    const ReprojectionFactor f(bearing(s.T_wi_i, c, s.points[k]), bearing(s.T_wi_j, c, s.points[k]), camera_extrinsic(c), kScale);
    const double lambda = 1.2 * inverse_depth(s.T_wi_i, c, s.points[k]);
    Eigen::Vector2d r;
    ReprojectionJacobians J;
    ASSERT_TRUE(f.evaluate(xi.data(), xj.data(), lambda, r, &J));
    EXPECT_GT(r.norm(), 0.1);  // not at the minimum
    const ReprojectionJacobians N = numeric(f, xi, xj, lambda);
    const double tol = 1e-5 * (1.0 + J.pose_j.norm());
    EXPECT_LT((J.pose_i - N.pose_i).norm(), tol) << k << "\n" << J.pose_i << "\n" << N.pose_i;
    EXPECT_LT((J.pose_j - N.pose_j).norm(), tol) << k << "\n" << J.pose_j << "\n" << N.pose_j;
    EXPECT_LT((J.inverse_depth - N.inverse_depth).norm(), 1e-5 * (1.0 + J.inverse_depth.norm())) << k;

    // Through Ceres: its tangent-space Jacobian is our ambient one times the manifold's.
    Pose7 pi = xi, pj = xj;
    double l = lambda;
    ceres::Problem problem;
    problem.AddParameterBlock(pi.data(), 7, new PoseManifold);
    problem.AddParameterBlock(pj.data(), 7, new PoseManifold);
    problem.AddResidualBlock(new ReprojectionFactor(f.bearing_i(), f.bearing_j(), camera_extrinsic(c), kScale), nullptr,
                             pi.data(), pj.data(), &l);
    ceres::CRSMatrix crs;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &crs);
    ASSERT_EQ(crs.num_cols, 13);
    Eigen::Matrix<double, 2, 13> dense = Eigen::Matrix<double, 2, 13>::Zero();
    for (int row = 0; row < crs.num_rows; ++row)
      for (int p = crs.rows[row]; p < crs.rows[row + 1]; ++p) dense(row, crs.cols[p]) = crs.values[p];
    EXPECT_LT((dense.leftCols<6>() - N.pose_i).norm(), tol) << k;
    EXPECT_LT((dense.middleCols<6>(6) - N.pose_j).norm(), tol) << k;
    EXPECT_LT((dense.col(12) - N.inverse_depth).norm(), 1e-5 * (1.0 + J.inverse_depth.norm())) << k;
  }
}

// Noiseless features of two cameras, their depths known: the pose at j, started 0.3 m and
// ~9 degrees off, converges to the truth.
TEST(ReprojectionFactor, TwoCamerasFeaturesRecoverThePose) {
  const Scene s = make_scene(3);
  Pose7 xi = to_pose(s.T_wi_i);
  Pose7 xj = plus(to_pose(s.T_wi_j), (common::Vector6d() << 0.2, -0.2, 0.1, 0.1, -0.08, 0.1).finished());
  std::vector<double> lambdas;
  for (std::size_t k = 0; k < s.points.size(); ++k) lambdas.push_back(inverse_depth(s.T_wi_i, k < 30 ? 0 : 1, s.points[k]));
  ceres::Problem problem;
  problem.AddParameterBlock(xi.data(), 7, new PoseManifold);
  problem.AddParameterBlock(xj.data(), 7, new PoseManifold);
  problem.SetParameterBlockConstant(xi.data());
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    const int c = k < 30 ? 0 : 1;
    problem.AddResidualBlock(new ReprojectionFactor(bearing(s.T_wi_i, c, s.points[k]), bearing(s.T_wi_j, c, s.points[k]),
                                                    camera_extrinsic(c), kScale),
                             new ceres::HuberLoss(1.0), xi.data(), xj.data(), &lambdas[k]);
    problem.AddResidualBlock(new InverseDepthPrior(1.0 / lambdas[k], 0.01), nullptr, &lambdas[k]);
  }
  ceres::Solver::Options options;
  options.max_num_iterations = 50;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  const Eigen::Isometry3d err = s.T_wi_j.inverse() * to_iso(xj);
  EXPECT_LT(err.translation().norm(), 1e-6) << summary.BriefReport();
  EXPECT_LT(common::rotation_angle(err.linear()), 1e-6) << summary.BriefReport();
}

TEST(ReprojectionFactor, RejectsBadInput) {
  const Eigen::Isometry3d T = camera_extrinsic(0);
  EXPECT_THROW(ReprojectionFactor(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), T, kScale), std::invalid_argument);
  EXPECT_THROW(ReprojectionFactor(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(NAN, 0, 1), T, kScale), std::invalid_argument);
  EXPECT_THROW(ReprojectionFactor(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), T, 0.0), std::invalid_argument);
  EXPECT_THROW(InverseDepthPrior(-1.0, 0.1), std::invalid_argument);
  const ReprojectionFactor f(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), T, kScale);
  const Pose7 x = to_pose(Eigen::Isometry3d::Identity());
  Eigen::Vector2d r;
  EXPECT_FALSE(f.evaluate(x.data(), x.data(), 0.0, r, nullptr));   // no depth
  EXPECT_FALSE(f.evaluate(x.data(), x.data(), -0.5, r, nullptr));  // behind
}

}  // namespace
}  // namespace emvlio::backend
