// The pose graph (issue #17): its residual against numeric differentiation, exact correction
// of a known drift, spread drift reduced by a loop, and a false loop rejected.
#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include <cmath>
#include <random>
#include <string>

#include "estimator/backend/pose_graph.hpp"
#include "estimator/backend/pose_graph_factor.hpp"

namespace emvlio::backend {
namespace {

using common::Matrix6d;
using common::Vector6d;

Eigen::Isometry3d pose(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

Matrix6d information(double sigma_m, double sigma_rad) {
  Vector6d d;
  d << Eigen::Vector3d::Constant(1.0 / (sigma_m * sigma_m)), Eigen::Vector3d::Constant(1.0 / (sigma_rad * sigma_rad));
  return d.asDiagonal();
}

// A square walk, 4 sides of `per_side` steps of 1 m, turning 90 degrees at each corner, with
// a gentle height and tilt change so every direction is exercised; node 4 * per_side closes it.
std::vector<Eigen::Isometry3d> square(int per_side) {
  std::vector<Eigen::Isometry3d> truth;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < per_side; ++k) {
      truth.push_back(T);
      const double turn = k == per_side - 1 ? M_PI / 2 : 0.0;
      const double bump = 0.02 * std::sin(0.7 * static_cast<double>(truth.size()));
      T = T * pose(1.0, 0.0, bump, 0.5 * bump, -0.5 * bump, turn);
    }
  truth.push_back(T);
  return truth;
}

double max_error(const PoseGraph& g, const std::vector<Eigen::Isometry3d>& truth) {
  double e = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    e = std::max(e, (g.pose(static_cast<int>(i)).translation() - truth[i].translation()).norm());
  return e;
}

// Dead reckoning over the measured odometry, as the graph's initial poses.
PoseGraph chain(const std::vector<Eigen::Isometry3d>& odometry, const std::vector<Matrix6d>& info) {
  PoseGraph g;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  g.add_node(T);
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    T = T * odometry[i];
    g.add_node(T);
    g.add_odometry(static_cast<int>(i), static_cast<int>(i) + 1, odometry[i], info[i]);
  }
  return g;
}

// The Jacobian (rows x 7, row-major, as Ceres gives it) on the pose manifold against central
// differences of residual(pose, r) along the manifold's six directions at x.
template <int Rows, class Residual>
void expect_numeric_jacobian(const Residual& residual, const PoseBlock& x,
                             const Eigen::Matrix<double, Rows, 7, Eigen::RowMajor>& J, const std::string& what) {
  PoseManifold manifold;
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> P;
  manifold.PlusJacobian(x.data(), P.data());
  const Eigen::Matrix<double, Rows, 6> analytic = J * P;
  for (int k = 0; k < 6; ++k) {
    const double eps = 1e-6;
    double delta[6] = {0, 0, 0, 0, 0, 0};
    PoseBlock plus, minus;
    delta[k] = eps;
    manifold.Plus(x.data(), delta, plus.data());
    delta[k] = -eps;
    manifold.Plus(x.data(), delta, minus.data());
    Eigen::Matrix<double, Rows, 1> rp, rm;
    residual(plus.data(), rp.data());
    residual(minus.data(), rm.data());
    const Eigen::Matrix<double, Rows, 1> numeric = (rp - rm) / (2 * eps);
    EXPECT_LT((numeric - analytic.col(k)).norm(), 1e-5 * std::max(1.0, numeric.norm())) << what << " " << k;
  }
}

TEST(RelativePoseFactor, IsZeroAtTheMeasurementAndMatchesNumericJacobians) {
  const Eigen::Isometry3d Ta = pose(1.0, -2.0, 0.5, 0.3, -0.2, 1.1), Tb = pose(-0.5, 3.0, 1.5, -0.4, 0.25, -2.3);
  const Eigen::Isometry3d meas = Ta.inverse() * Tb * pose(0.05, -0.03, 0.02, 0.02, -0.01, 0.03);
  Matrix6d info = information(0.1, 0.02);
  info(0, 4) = info(4, 0) = 3.0;  // correlated, still positive definite
  const Eigen::LLT<Matrix6d> llt(info);
  RelativePoseFactor f{meas.translation(), Eigen::Quaterniond(meas.linear()), llt.matrixU()};
  PoseBlock a = to_pose_block(Ta), b = to_pose_block(Tb);

  RelativePoseFactor exact{(Ta.inverse() * Tb).translation(), Eigen::Quaterniond((Ta.inverse() * Tb).linear()),
                           Matrix6d::Identity()};
  Vector6d r0;
  exact(a.data(), b.data(), r0.data());
  EXPECT_LT(r0.norm(), 1e-12);

  ceres::AutoDiffCostFunction<RelativePoseFactor, 6, 7, 7> cost(new RelativePoseFactor(f));
  const double* params[2] = {a.data(), b.data()};
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> Ja, Jb;
  double* jacs[2] = {Ja.data(), Jb.data()};
  Vector6d r;
  ASSERT_TRUE(cost.Evaluate(params, r.data(), jacs));
  expect_numeric_jacobian<6>([&](const double* x, double* out) { f(x, b.data(), out); }, a, Ja, "pose a");
  expect_numeric_jacobian<6>([&](const double* x, double* out) { f(a.data(), x, out); }, b, Jb, "pose b");
}

// The gravity prior: zero at the odometry's roll and pitch whatever the yaw and position,
// |r| = 2 sin(theta / 2) / sigma for a tilt theta, autodiff Jacobian = numeric.
TEST(GravityPriorFactor, SeesTiltOnlyAndMatchesNumericJacobians) {
  const Eigen::Isometry3d T = pose(1.0, -2.0, 0.5, 0.3, -0.2, 1.1);
  const double sigma = 0.01;
  const GravityPriorFactor f{T.linear().transpose() * Eigen::Vector3d::UnitZ(), 1.0 / sigma};
  Eigen::Vector3d r;
  const PoseBlock moved = to_pose_block(pose(7.0, 3.0, -2.0, 0, 0, 0.8) * T);  // world yaw and shift
  f(moved.data(), r.data());
  EXPECT_LT(r.norm(), 1e-12);
  const double theta = 0.003;
  const PoseBlock tilted = to_pose_block(pose(0, 0, 0, theta, 0, 0) * T);  // about the world's x
  f(tilted.data(), r.data());
  EXPECT_NEAR(r.norm(), 2 * std::sin(theta / 2) / sigma, 1e-9);

  PoseBlock x = to_pose_block(pose(0.2, 0.1, 0.0, 0.35, -0.15, 1.0));
  ceres::AutoDiffCostFunction<GravityPriorFactor, 3, 7> cost(new GravityPriorFactor(f));
  const double* params[1] = {x.data()};
  Eigen::Matrix<double, 3, 7, Eigen::RowMajor> J;
  double* jacs[1] = {J.data()};
  ASSERT_TRUE(cost.Evaluate(params, r.data(), jacs));
  expect_numeric_jacobian<3>(f, x, J, "gravity");
}

// A LIO's drift that is a climb, not a tilt: every edge rises 1 cm with its rotation right.
// The loop alone may buy the closure with a tilt; with the roll and pitch held (gravity
// priors) the answer keeps every node's tilt and is closer to the truth.
TEST(PoseGraph, GravityPriorsKeepTiltsWhileTheLoopTakesOutAClimb) {
  const auto truth = square(12);
  std::vector<Eigen::Isometry3d> odo;
  std::vector<Matrix6d> info;
  for (std::size_t i = 0; i + 1 < truth.size(); ++i) {
    odo.push_back(pose(0, 0, 0.01, 0, 0, 0) * (truth[i].inverse() * truth[i + 1]));
    info.push_back(information(0.02, 0.002));
  }
  const int last = static_cast<int>(truth.size()) - 1;
  auto solve = [&](bool priors) {
    PoseGraph g = chain(odo, info);
    if (priors)
      for (int i = 0; i <= last; ++i) g.add_gravity_prior(i, g.pose(i), 0.1 * M_PI / 180.0);
    g.add_loop(0, last, truth.front().inverse() * truth.back(), information(0.02, 0.002));
    EXPECT_TRUE(g.optimize().loops.at(0).accepted);
    double tilt = 0.0, error = 0.0;
    for (int i = 0; i <= last; ++i) {
      const Eigen::Vector3d up = g.pose(i).linear().transpose() * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d up_true = truth[static_cast<std::size_t>(i)].linear().transpose() * Eigen::Vector3d::UnitZ();
      tilt = std::max(tilt, std::acos(std::min(1.0, up.dot(up_true))));
      error += (g.pose(i).translation() - truth[static_cast<std::size_t>(i)].translation()).norm() / (last + 1);
    }
    std::printf("%s: max tilt error %.4f deg, mean position error %.4f m\n", priors ? "priors" : "no priors",
                tilt * 180 / M_PI, error);
    return std::make_pair(tilt, error);
  };
  const auto [tilt_free, error_free] = solve(false);
  const auto [tilt_held, error_held] = solve(true);
  EXPECT_LT(tilt_held, 0.5 * tilt_free);
  EXPECT_LT(tilt_held, 0.05 * M_PI / 180.0);
  EXPECT_LT(error_held, error_free);
}

// One odometry edge is wrong by a known amount and says so (its information is weak); the
// loop closure must move the whole error onto it: every pose back on the truth.
TEST(PoseGraph, KnownDriftOnOneWeakEdgeIsCorrectedExactly) {
  const auto truth = square(10);
  std::vector<Eigen::Isometry3d> odo;
  std::vector<Matrix6d> info;
  for (std::size_t i = 0; i + 1 < truth.size(); ++i) {
    odo.push_back(truth[i].inverse() * truth[i + 1]);
    info.push_back(information(0.01, 0.001));
  }
  odo[17] = odo[17] * pose(0.4, -0.3, 0.1, 0.02, -0.03, 0.15);  // a bad scan match ...
  info[17] = information(10.0, 1.0);                             // ... that knows it
  PoseGraph g = chain(odo, info);
  const int last = static_cast<int>(truth.size()) - 1;
  const double before = max_error(g, truth);
  g.add_loop(0, last, truth[0].inverse() * truth[static_cast<std::size_t>(last)], information(0.01, 0.001));
  const PoseGraphResult res = g.optimize();
  EXPECT_TRUE(res.converged) << res.message;
  ASSERT_EQ(res.loops.size(), 1u);
  EXPECT_TRUE(res.loops[0].accepted);
  EXPECT_GT(before, 1.0);
  EXPECT_LT(max_error(g, truth), 1e-4) << "before " << before;
  for (std::size_t i = 0; i < truth.size(); ++i)
    EXPECT_LT(common::rotation_angle(g.pose(static_cast<int>(i)).linear().transpose() * truth[i].linear()), 1e-5) << i;
}

// Every edge drifts a little (a yaw bias and a scale error, as a LIO does); one loop brings the
// end back and more than halves the mean position error.
TEST(PoseGraph, SpreadDriftIsReducedByOneLoop) {
  const auto truth = square(12);
  std::vector<Eigen::Isometry3d> odo;
  std::vector<Matrix6d> info;
  for (std::size_t i = 0; i + 1 < truth.size(); ++i) {
    Eigen::Isometry3d m = truth[i].inverse() * truth[i + 1];
    m.translation() *= 1.01;
    odo.push_back(m * pose(0, 0, 0, 0, 0, 0.004));
    info.push_back(information(0.02, 0.004));
  }
  PoseGraph g = chain(odo, info);
  const int last = static_cast<int>(truth.size()) - 1;
  auto mean_error = [&] {
    double s = 0.0;
    for (std::size_t i = 0; i < truth.size(); ++i) s += (g.pose(static_cast<int>(i)).translation() - truth[i].translation()).norm();
    return s / static_cast<double>(truth.size());
  };
  const double before = mean_error();
  const double end_before = (g.pose(last).translation() - truth.back().translation()).norm();
  g.add_loop(0, last, truth.front().inverse() * truth.back(), information(0.01, 0.002));
  const PoseGraphResult res = g.optimize();
  EXPECT_TRUE(res.converged) << res.message;
  EXPECT_TRUE(res.loops.at(0).accepted);
  const double after = mean_error();
  const double end_after = (g.pose(last).translation() - truth.back().translation()).norm();
  std::printf("mean error %.3f -> %.3f m, end %.3f -> %.3f m\n", before, after, end_before, end_after);
  EXPECT_LT(after, 0.5 * before);
  EXPECT_LT(end_after, 0.05 * end_before);

  // Why loops carry no robust loss by default: 160 sigmas off before the solve, a Cauchy loss
  // leaves the true loop almost no weight; it never pulls the graph and is then rejected.
  PoseGraphParams robust;
  robust.loop_cauchy_scale = 1.0;
  PoseGraph r(robust);
  for (int i = 0; i <= last; ++i) r.add_node(chain(odo, info).pose(i));
  for (std::size_t i = 0; i < odo.size(); ++i) r.add_odometry(static_cast<int>(i), static_cast<int>(i) + 1, odo[i], info[i]);
  r.add_loop(0, last, truth.front().inverse() * truth.back(), information(0.01, 0.002));
  EXPECT_FALSE(r.optimize().loops.at(0).accepted);
}

// A false loop (two places 10 m apart claimed to coincide) next to a true one: it is rejected
// and the answer is the one the true loop alone gives.
TEST(PoseGraph, AFalseLoopIsRejectedAndDoesNotBendTheGraph) {
  const auto truth = square(10);
  std::vector<Eigen::Isometry3d> odo;
  std::vector<Matrix6d> info;
  for (std::size_t i = 0; i + 1 < truth.size(); ++i) {
    odo.push_back(truth[i].inverse() * truth[i + 1] * pose(0.005, 0.0, 0.0, 0.0, 0.0, 0.003));
    info.push_back(information(0.02, 0.004));
  }
  const int last = static_cast<int>(truth.size()) - 1;
  PoseGraph reference = chain(odo, info);
  reference.add_loop(0, last, truth.front().inverse() * truth.back(), information(0.01, 0.002));
  reference.optimize();

  PoseGraph g = chain(odo, info);
  const int true_loop = g.add_loop(0, last, truth.front().inverse() * truth.back(), information(0.01, 0.002));
  const int false_loop = g.add_loop(5, 25, Eigen::Isometry3d::Identity(), information(0.01, 0.002));
  const PoseGraphResult res = g.optimize();
  ASSERT_EQ(res.loops.size(), 2u);
  EXPECT_EQ(res.loops[0].edge, true_loop);
  EXPECT_TRUE(res.loops[0].accepted);
  EXPECT_EQ(res.loops[1].edge, false_loop);
  EXPECT_FALSE(res.loops[1].accepted);
  EXPECT_GT(res.loops[1].chi2, g.params().loop_rejection_chi2);
  EXPECT_EQ(res.solves, 2);
  for (std::size_t i = 0; i < truth.size(); ++i)
    EXPECT_LT((g.pose(static_cast<int>(i)).translation() - reference.pose(static_cast<int>(i)).translation()).norm(), 1e-6) << i;
}

TEST(PoseGraph, RefusesEdgesItCannotUse) {
  PoseGraph g;
  g.add_node(Eigen::Isometry3d::Identity());
  g.add_node(pose(1, 0, 0, 0, 0, 0));
  const Matrix6d I = Matrix6d::Identity();
  EXPECT_THROW(g.add_odometry(0, 2, Eigen::Isometry3d::Identity(), I), std::invalid_argument);
  EXPECT_THROW(g.add_odometry(1, 1, Eigen::Isometry3d::Identity(), I), std::invalid_argument);
  Matrix6d bad = I;
  bad(0, 0) = -1.0;
  EXPECT_THROW(g.add_loop(0, 1, Eigen::Isometry3d::Identity(), bad), std::invalid_argument);
  bad = I;
  bad(0, 1) = 0.5;  // not symmetric
  EXPECT_THROW(g.add_loop(0, 1, Eigen::Isometry3d::Identity(), bad), std::invalid_argument);
  Eigen::Isometry3d nan = Eigen::Isometry3d::Identity();
  nan.translation().x() = std::nan("");
  EXPECT_THROW(g.add_odometry(0, 1, nan, I), std::invalid_argument);
  EXPECT_THROW(g.add_node(nan), std::invalid_argument);
  EXPECT_TRUE(g.edges().empty());
}

// The same graph solved twice gives the same bytes (one thread, fixed order).
TEST(PoseGraph, IsDeterministic) {
  const auto truth = square(8);
  std::vector<Eigen::Isometry3d> odo;
  std::vector<Matrix6d> info;
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 0.01);
  for (std::size_t i = 0; i + 1 < truth.size(); ++i) {
    odo.push_back(truth[i].inverse() * truth[i + 1] * pose(n(rng), n(rng), n(rng), n(rng), n(rng), n(rng)));
    info.push_back(information(0.01, 0.01));
  }
  auto run = [&] {
    PoseGraph g = chain(odo, info);
    g.add_loop(0, static_cast<int>(truth.size()) - 1, truth.front().inverse() * truth.back(), information(0.01, 0.01));
    g.optimize();
    return g.poses();
  };
  const auto a = run(), b = run();
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].matrix() == b[i].matrix()) << i;
}

}  // namespace
}  // namespace emvlio::backend
