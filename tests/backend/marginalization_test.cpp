// Marginalization against dense oracles: the Schur complement equals the inverse of the kept
// block of the inverse information; the prior built from nonlinear factors (IMU, pose,
// reprojection with inverse depth) equals the dense Schur complement of Gauss-Newton normal
// equations assembled from central-difference Jacobians through the pose manifold; the
// prior's own Jacobians match numeric differentiation away from its linearization point.
#include <gtest/gtest.h>

#include <ceres/ceres.h>

#include <array>
#include <iostream>
#include <Eigen/Eigenvalues>
#include <memory>
#include <random>
#include <vector>

#include "estimator/backend/factors.hpp"
#include "estimator/backend/marginalization.hpp"
#include "estimator/backend/reprojection_factor.hpp"
#include "estimator/common/lie.hpp"
#include "synthetic_motion.hpp"

namespace emvlio::backend {
namespace {

using testing::SyntheticMotion;

Eigen::MatrixXd random_spd(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd A(n + 3, n);
  for (int r = 0; r < A.rows(); ++r)
    for (int c = 0; c < n; ++c) A(r, c) = g(rng);
  return A.transpose() * A;
}

TEST(Marginalization, SchurComplementIsTheInverseOfTheKeptCovariance) {
  const Eigen::MatrixXd H = random_spd(12, 3);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(12, -1.0, 2.0);
  const LinearSystem out = schur_complement({H, b}, 5);
  const Eigen::MatrixXd cov = H.inverse();
  const Eigen::MatrixXd oracle = cov.bottomRightCorner(7, 7).inverse();
  EXPECT_LT((out.H - oracle).norm(), 1e-9 * oracle.norm());
  // The reduced gradient keeps the minimizer: H' x_k = -b' at the full system's solution.
  const Eigen::VectorXd x = -H.ldlt().solve(b);
  EXPECT_LT((out.H * x.tail(7) + out.b).norm(), 1e-9 * b.norm());
}

TEST(Marginalization, FactoredPriorReproducesHessianAndGradient) {
  const Eigen::MatrixXd H = random_spd(9, 5);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(9, 0.5, -3.0);
  Eigen::MatrixXd S;
  Eigen::VectorXd e;
  factor_prior({H, b}, 1e-12, S, e);
  EXPECT_LT((S.transpose() * S - H).norm(), 1e-9 * H.norm());
  EXPECT_LT((S.transpose() * e - b).norm(), 1e-9 * b.norm());
}

using Pose7 = std::array<double, 7>;

Pose7 pose_of(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return {T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(), q.z(), q.w()};
}

// x boxplus d on each block (pose: (p + d_p, q Exp(d_phi)); vector: x + d).
void plus(const BlockSpec& spec, const double* x, const double* d, double* out) {
  if (spec.kind == BlockKind::kVector) {
    for (int i = 0; i < spec.size; ++i) out[i] = x[i] + d[i];
    return;
  }
  PoseManifoldFunctor().Plus(x, d, out);
}

// The stacked residual of every term, each block perturbed by its slice of `delta`.
Eigen::VectorXd stacked(const std::vector<MarginalizationTerm>& terms, const std::vector<BlockSpec>& order,
                        const Eigen::VectorXd& delta) {
  std::vector<std::vector<double>> values;
  int offset = 0;
  for (const auto& b : order) {
    values.emplace_back(b.size);
    plus(b, b.block, delta.data() + offset, values.back().data());
    offset += b.tangent_size();
  }
  auto value_of = [&](const double* p) {
    for (std::size_t k = 0; k < order.size(); ++k)
      if (order[k].block == p) return values[k].data();
    return static_cast<double*>(nullptr);
  };
  Eigen::VectorXd out(0);
  for (const auto& t : terms) {
    std::vector<const double*> params;
    for (double* p : t.blocks) params.push_back(value_of(p));
    Eigen::VectorXd r(t.cost->num_residuals());
    t.cost->Evaluate(params.data(), r.data(), nullptr);
    Eigen::VectorXd grown(out.size() + r.size());
    grown << out, r;
    out = grown;
  }
  return out;
}

Eigen::Isometry3d camera_extrinsic() {
  return common::make_isometry(common::so3_exp(Eigen::Vector3d(-1.5, 0.1, -1.4)), Eigen::Vector3d(0.08, -0.05, 0.03));
}

struct SmallWindow {
  std::array<Pose7, 3> pose;
  std::array<std::array<double, 9>, 3> sb{};
  std::array<double, 4> lambda{};
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  std::vector<MarginalizationTerm> terms;

  // Three states on the synthetic motion (slightly off it, so residuals are not zero), an IMU
  // factor between each pair, a pose measurement on the first, and features anchored at the
  // first state seen from the other two.
  SmallWindow() {
    common::ImuParams imu;
    for (int k = 0; k < 3; ++k) {
      const double t = 0.3 * k;
      pose[k] = pose_of(common::make_isometry(SyntheticMotion::R(t) * common::so3_exp(Eigen::Vector3d(0.01, -0.02, 0.01 * k)),
                                              SyntheticMotion::p(t) + Eigen::Vector3d(0.02, 0.0, -0.01 * k)));
      Eigen::Map<Eigen::Vector3d>(sb[k].data()) = SyntheticMotion::v(t) + Eigen::Vector3d(0.05, 0, 0);
    }
    for (int k = 0; k < 2; ++k) {
      imu::Preintegration pre(imu, {});
      for (int s = 0; s < 60; ++s) {
        const double tm = 0.3 * k + (s + 0.5) * 0.005;
        pre.integrate(SyntheticMotion::acc(tm, imu.gravity_mps2), SyntheticMotion::gyro(tm), 0.005);
      }
      add(new ceres::AutoDiffCostFunction<ImuFactor, 15, 7, 9, 7, 9>(
              new ImuFactor(pre, Eigen::Vector3d(0, 0, -imu.gravity_mps2))),
          {pose[k].data(), sb[k].data(), pose[k + 1].data(), sb[k + 1].data()});
    }
    PoseFactor pf;
    pf.p_meas = SyntheticMotion::p(0.0);
    pf.q_meas = Eigen::Quaterniond(SyntheticMotion::R(0.0));
    pf.sqrt_info = 30.0 * Eigen::Matrix<double, 6, 6>::Identity();
    add(new ceres::AutoDiffCostFunction<PoseFactor, 6, 7>(new PoseFactor(pf)), {pose[0].data()});
    // A weak prior on every state keeps the system regular, so the dense inverse is an oracle.
    std::vector<BlockSpec> all;
    for (int k = 0; k < 3; ++k) {
      all.push_back(pose_spec(k));
      all.push_back(sb_spec(k));
    }
    add(new LinearPriorCost(diagonal_prior(all, Eigen::VectorXd::Constant(45, 1.0))),
        {pose[0].data(), sb[0].data(), pose[1].data(), sb[1].data(), pose[2].data(), sb[2].data()});
    const Eigen::Isometry3d T_ic = camera_extrinsic();
    for (int f = 0; f < 4; ++f) {
      const Eigen::Vector3d b_i = Eigen::Vector3d(0.2 * f - 0.3, 0.1 * f - 0.1, 1.0).normalized();
      lambda[f] = 1.0 / (3.0 + f);
      for (int j = 1; j < 3; ++j) {
        const Eigen::Vector3d b_j = Eigen::Vector3d(0.2 * f - 0.25 + 0.03 * j, 0.1 * f - 0.12, 1.0).normalized();
        add(new ReprojectionFactor(b_i, b_j, T_ic, 300.0), {pose[0].data(), pose[j].data(), &lambda[f]});
      }
    }
  }
  void add(ceres::CostFunction* c, std::vector<double*> blocks) {
    costs.emplace_back(c);
    terms.push_back({c, nullptr, std::move(blocks)});
  }
  BlockSpec pose_spec(int k) { return {pose[k].data(), BlockKind::kPose, 7}; }
  BlockSpec sb_spec(int k) { return {sb[k].data(), BlockKind::kVector, 9}; }
};

TEST(Marginalization, PriorEqualsDenseSchurComplementOfNumericJacobians) {
  SmallWindow w;
  std::vector<BlockSpec> marg = {w.pose_spec(0), w.sb_spec(0)};
  for (double& l : w.lambda) marg.push_back({&l, BlockKind::kVector, 1});
  const std::vector<BlockSpec> kept = {w.pose_spec(1), w.sb_spec(1), w.pose_spec(2), w.sb_spec(2)};
  const LinearPrior prior = marginalize(w.terms, marg, kept);

  std::vector<BlockSpec> order = marg;
  order.insert(order.end(), kept.begin(), kept.end());
  int n = 0;
  for (const auto& b : order) n += b.tangent_size();
  const Eigen::VectorXd r0 = stacked(w.terms, order, Eigen::VectorXd::Zero(n));
  Eigen::MatrixXd J(r0.size(), n);
  const double h = 1e-6;
  for (int c = 0; c < n; ++c) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    d[c] = h;
    J.col(c) = (stacked(w.terms, order, d) - stacked(w.terms, order, -d)) / (2 * h);
  }
  const Eigen::MatrixXd H = J.transpose() * J;
  const Eigen::VectorXd b = J.transpose() * r0;
  const int m = 15 + 4;
  const Eigen::MatrixXd Hinv = H.inverse();
  const Eigen::MatrixXd oracle_H = Hinv.bottomRightCorner(n - m, n - m).inverse();
  const Eigen::VectorXd oracle_b = b.tail(n - m) - H.bottomLeftCorner(n - m, m) * H.topLeftCorner(m, m).inverse() * b.head(m);

  ASSERT_EQ(prior.tangent_dim(), 30);
  const Eigen::MatrixXd prior_H = prior.S.transpose() * prior.S;
  const Eigen::VectorXd prior_b = prior.S.transpose() * prior.e;
  // Equal up to rounding and the eigenvalue floor (1e-8 of the largest, on each direction).
  const double floor = 1e-8 * Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(oracle_H).eigenvalues().maxCoeff();
  EXPECT_LT((prior_H - oracle_H).norm(), 1e-6 * oracle_H.norm() + std::sqrt(30.0) * floor);
  EXPECT_LT((prior_b - oracle_b).norm(), 1e-5 * oracle_b.norm() + 1e-9);
  // A loosened oracle (keeping the marginalized states' correlations out) is far off.
  EXPECT_GT((H.bottomRightCorner(n - m, n - m) - oracle_H).norm(), 1e-3 * oracle_H.norm());
}

TEST(Marginalization, PriorCostJacobiansMatchNumericDifferentiationAwayFromLinearization) {
  SmallWindow w;
  const std::vector<BlockSpec> kept = {w.pose_spec(1), w.sb_spec(1), w.pose_spec(2), w.sb_spec(2)};
  std::vector<BlockSpec> marg = {w.pose_spec(0), w.sb_spec(0)};
  for (double& l : w.lambda) marg.push_back({&l, BlockKind::kVector, 1});
  const LinearPriorCost cost(marginalize(w.terms, marg, kept));
  // Move the kept states away from the linearization point.
  common::Vector6d d1, d2;
  d1 << 0.1, -0.05, 0.02, 0.2, -0.1, 0.3;
  d2 << -0.03, 0.08, 0.1, -0.25, 0.15, 0.05;
  Pose7 p1, p2;
  plus(kept[0], w.pose[1].data(), d1.data(), p1.data());
  plus(kept[2], w.pose[2].data(), d2.data(), p2.data());
  const double* params[4] = {p1.data(), w.sb[1].data(), p2.data(), w.sb[2].data()};
  const int rows = cost.num_residuals();
  std::vector<std::vector<double>> jac(4);
  double* jac_ptr[4];
  for (int k = 0; k < 4; ++k) {
    jac[k].resize(rows * kept[k].size);
    jac_ptr[k] = jac[k].data();
  }
  Eigen::VectorXd r(rows);
  ASSERT_TRUE(cost.Evaluate(params, r.data(), jac_ptr));
  // Tangent Jacobian = ambient Jacobian * PlusJacobian; compare with central differences.
  for (int k = 0; k < 4; ++k) {
    const BlockSpec& spec = kept[k];
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J_amb(jac[k].data(), rows, spec.size);
    for (int c = 0; c < spec.tangent_size(); ++c) {
      std::vector<double> xp(spec.size), xm(spec.size);
      Eigen::VectorXd d = Eigen::VectorXd::Zero(spec.tangent_size());
      d[c] = 1e-6;
      plus(spec, params[k], d.data(), xp.data());
      d[c] = -1e-6;
      plus(spec, params[k], d.data(), xm.data());
      const double* pp[4] = {params[0], params[1], params[2], params[3]};
      Eigen::VectorXd rp(rows), rm(rows);
      pp[k] = xp.data();
      cost.Evaluate(pp, rp.data(), nullptr);
      pp[k] = xm.data();
      cost.Evaluate(pp, rm.data(), nullptr);
      const Eigen::VectorXd numeric = (rp - rm) / 2e-6;
      Eigen::VectorXd analytic;
      if (spec.kind == BlockKind::kVector) {
        analytic = J_amb.col(c);
      } else {
        // The ambient derivative along the Plus direction of tangent coordinate c.
        Eigen::VectorXd step(7);
        for (int i = 0; i < 7; ++i) step[i] = (xp[i] - xm[i]) / 2e-6;
        analytic = J_amb * step;
      }
      EXPECT_LT((analytic - numeric).norm(), 1e-5 * std::max(1.0, numeric.norm())) << "block " << k << " col " << c;
    }
  }
}

TEST(Marginalization, RejectsABlockInNeitherList) {
  SmallWindow w;
  EXPECT_THROW(marginalize(w.terms, {w.pose_spec(0), w.sb_spec(0)}, {w.pose_spec(1)}), std::invalid_argument);
}

}  // namespace
}  // namespace emvlio::backend
