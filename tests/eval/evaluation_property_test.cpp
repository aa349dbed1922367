// Time association against hand cases and a brute-force argmin; alignment and RPE properties
// against independent formulations (Horn's quaternion method, plain 4x4 matrix algebra).
#include <algorithm>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "estimator/common/lie.hpp"
#include "estimator/eval/evaluation.hpp"
#include "estimator/io/trajectory_io.hpp"

namespace emvlio::eval {
namespace {

using common::StampedPose;
using common::Trajectory;
using common::Timestamp;

constexpr Timestamp kT0 = 1'625'138'320'000'000'000;  // a Newer College-like epoch
constexpr Timestamp kMs = 1'000'000;

Trajectory at_stamps(const std::vector<Timestamp>& stamps) {
  Trajectory t;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    StampedPose p;
    p.stamp = stamps[i];
    p.T_world_imu.translation() = Eigen::Vector3d(double(i), 0.5 * double(i % 3), 0.0);
    t.push_back(p);
  }
  return t;
}

std::vector<Timestamp> gt_stamps(int n) {
  std::vector<Timestamp> s;
  for (int k = 0; k < n; ++k) s.push_back(kT0 + k * 100 * kMs);
  return s;
}

Eigen::Isometry3d random_se3(std::mt19937& rng, double t_scale = 10.0) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  common::Vector6d xi;
  xi << t_scale * u(rng), t_scale * u(rng), t_scale * u(rng), 3 * u(rng), 3 * u(rng), 3 * u(rng);
  return common::se3_exp(xi);
}

Trajectory random_walk(std::mt19937& rng, int n) {
  Trajectory t;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::normal_distribution<double> g(0.0, 0.3);
  for (int i = 0; i < n; ++i) {
    common::Vector6d xi;
    xi << 1.0 + g(rng), g(rng), 0.3 * g(rng), 0.2 * g(rng), 0.2 * g(rng), 0.5 * g(rng);
    T = T * common::se3_exp(xi);
    StampedPose p;
    p.stamp = kT0 + i * 100 * kMs;
    p.T_world_imu = T;
    t.push_back(p);
  }
  return t;
}

Trajectory perturbed(const Trajectory& t, std::mt19937& rng, double sigma) {
  std::normal_distribution<double> g(0.0, sigma);
  Trajectory out = t;
  for (auto& p : out) {
    common::Vector6d xi;
    for (int k = 0; k < 6; ++k) xi[k] = g(rng);
    p.T_world_imu = p.T_world_imu * common::se3_exp(xi);
  }
  return out;
}

std::vector<Timestamp> stamps_of(const Trajectory& t) {
  std::vector<Timestamp> s;
  for (const auto& p : t) s.push_back(p.stamp);
  return s;
}

TEST(EvaluationAssociation, JitterAndGapsByHand) {
  const std::vector<Timestamp> g = gt_stamps(10);
  // est: +3 ms, -4 ms, (gap at 2, 3), +15 ms (too far), +9 ms, +50 ms (too far), -2 ms, +1 ms
  const std::vector<Timestamp> e = {g[0] + 3 * kMs, g[1] - 4 * kMs,  g[4] + 15 * kMs,
                                    g[5] + 9 * kMs, g[6] + 50 * kMs, g[8] - 2 * kMs,
                                    g[9] + 1 * kMs};
  const auto [ga, ea] = associate(at_stamps(g), at_stamps(e), 0.01, 0.0);
  EXPECT_EQ(stamps_of(ga), (std::vector<Timestamp>{g[0], g[1], g[5], g[8], g[9]}));
  EXPECT_EQ(stamps_of(ea), (std::vector<Timestamp>{e[0], e[1], e[3], e[5], e[6]}));
  // The same with the roles swapped: the shorter one (now gt) is searched in the longer one.
  const auto [gb, eb] = associate(at_stamps(e), at_stamps(g), 0.01, 0.0);
  EXPECT_EQ(stamps_of(gb), stamps_of(ea));
  EXPECT_EQ(stamps_of(eb), stamps_of(ga));
  // A wider window takes the +15 ms pose, and the offset shifts the estimate's stamps.
  EXPECT_EQ(associate(at_stamps(g), at_stamps(e), 0.02, 0.0).first.size(), 6u);
  const auto shifted = associate(at_stamps(g), at_stamps(e), 0.01, -0.015);
  // Shifted by -15 ms: +15 ms -> 0 and +9 ms -> -6 ms are within 10 ms, nothing else.
  EXPECT_EQ(stamps_of(shifted.first), (std::vector<Timestamp>{g[4], g[5]}));
}

TEST(EvaluationAssociation, ShorterSearchesLongerAndMayReuseAPose) {
  // Two estimate stamps near the same gt stamp both take it (evo keeps duplicates).
  const std::vector<Timestamp> g = {kT0, kT0 + 1000 * kMs, kT0 + 2000 * kMs};
  const std::vector<Timestamp> e = {kT0 + 4 * kMs, kT0 + 6 * kMs};
  const auto [ga, ea] = associate(at_stamps(g), at_stamps(e), 0.01, 0.0);
  EXPECT_EQ(stamps_of(ga), (std::vector<Timestamp>{kT0, kT0}));
  EXPECT_EQ(stamps_of(ea), e);
  // Equal lengths: the estimate is the shorter one, so gt poses may repeat, est ones not.
  const std::vector<Timestamp> e2 = {kT0 + 4 * kMs, kT0 + 6 * kMs, kT0 + 2000 * kMs};
  const auto [gc, ec] = associate(at_stamps(g), at_stamps(e2), 0.01, 0.0);
  EXPECT_EQ(stamps_of(gc), (std::vector<Timestamp>{kT0, kT0, kT0 + 2000 * kMs}));
  EXPECT_EQ(stamps_of(ec), e2);
  EXPECT_THROW(associate(at_stamps(g), at_stamps({kT0 + 500 * kMs}), 0.01, 0.0), EvaluationError);
}

TEST(EvaluationAssociation, TieTakesTheFirstIndex) {
  // 0.005 is exactly halfway between 0 and 0.01 in binary too (0.01 = 2 * 0.005).
  const IndexPairs m = matching_time_indices({0.005}, {0.0, 0.01}, 0.01, 0.0);
  EXPECT_EQ(m, (IndexPairs{{0, 0}}));
}

TEST(EvaluationAssociation, EqualsBruteForceArgmin) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    // Coarse grids make ties and exact-boundary cases frequent.
    std::vector<double> s2, s1;
    double t = 100.0;
    std::uniform_int_distribution<int> step(1, 4), n(1, 30);
    for (int k = n(rng); k > 0; --k) s2.push_back(t += 0.005 * step(rng));
    t = 100.0;
    for (int k = n(rng); k > 0; --k) s1.push_back(t += 0.0025 * step(rng));
    const double offset = (trial % 3 - 1) * 0.0025;
    IndexPairs brute;
    for (std::size_t i = 0; i < s1.size(); ++i) {
      std::size_t best = 0;  // np.argmin: first minimum of |(s2 + offset) - s1[i]|
      for (std::size_t k = 1; k < s2.size(); ++k)
        if (std::abs((s2[k] + offset) - s1[i]) < std::abs((s2[best] + offset) - s1[i])) best = k;
      if (std::abs((s2[best] + offset) - s1[i]) <= 0.01) brute.emplace_back(i, best);
    }
    ASSERT_EQ(matching_time_indices(s1, s2, 0.01, offset), brute) << "trial " << trial;
    // Unsorted stamps (an in-memory trajectory) take the scan and must agree as well.
    std::vector<double> shuffled = s2;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    IndexPairs brute_shuffled;
    for (std::size_t i = 0; i < s1.size(); ++i) {
      std::size_t best = 0;
      for (std::size_t k = 1; k < shuffled.size(); ++k)
        if (std::abs((shuffled[k] + offset) - s1[i]) < std::abs((shuffled[best] + offset) - s1[i]))
          best = k;
      if (std::abs((shuffled[best] + offset) - s1[i]) <= 0.01) brute_shuffled.emplace_back(i, best);
    }
    ASSERT_EQ(matching_time_indices(s1, shuffled, 0.01, offset), brute_shuffled);
  }
}

TEST(EvaluationAssociation, SecondsAreTheDoubleNearestTheDecimal) {
  EXPECT_EQ(evo_seconds(kT0 + 123'456'789), 1625138320.123456789);
  EXPECT_EQ(evo_seconds(-1'500'000'000), -1.5);
}

TEST(EvaluationAlignment, RecoversRandomSe3AndSim3) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix3Xd x(3, 40);
    for (int c = 0; c < 40; ++c) x.col(c) = Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Isometry3d T = random_se3(rng);
    const double s = std::exp(std::uniform_real_distribution<double>(-2.0, 2.0)(rng));
    const Eigen::Matrix3Xd y_se3 = (T.linear() * x).colwise() + T.translation();
    const Eigen::Matrix3Xd y_sim3 = (s * T.linear() * x).colwise() + T.translation();
    const AlignmentTransform a = umeyama_alignment(x, y_se3, false);
    EXPECT_LT((a.R - T.linear()).norm(), 1e-9);
    EXPECT_LT((a.t - T.translation()).norm(), 1e-9);
    EXPECT_EQ(a.scale, 1.0);
    const AlignmentTransform b = umeyama_alignment(x, y_sim3, true);
    EXPECT_LT((b.R - T.linear()).norm(), 1e-9);
    EXPECT_LT((b.t - T.translation()).norm(), 1e-9);
    EXPECT_NEAR(b.scale, s, 1e-9 * s);
  }
}

// Horn (1987) closed form: R from the top eigenvector of the 4x4 matrix N built from
// M = sum xc yc^T; the least-squares scale of y ~ s R x + t is sum yc.(R xc) / sum |xc|^2.
AlignmentTransform horn(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& y, bool with_scale) {
  const Eigen::Vector3d mx = x.rowwise().mean(), my = y.rowwise().mean();
  const Eigen::Matrix3Xd xc = x.colwise() - mx, yc = y.colwise() - my;
  const Eigen::Matrix3d M = xc * yc.transpose();
  const double Sxx = M(0, 0), Sxy = M(0, 1), Sxz = M(0, 2), Syx = M(1, 0), Syy = M(1, 1),
               Syz = M(1, 2), Szx = M(2, 0), Szy = M(2, 1), Szz = M(2, 2);
  Eigen::Matrix4d N;
  N << Sxx + Syy + Szz, Syz - Szy, Szx - Sxz, Sxy - Syx,  //
      Syz - Szy, Sxx - Syy - Szz, Sxy + Syx, Szx + Sxz,   //
      Szx - Sxz, Sxy + Syx, -Sxx + Syy - Szz, Syz + Szy,  //
      Sxy - Syx, Szx + Sxz, Syz + Szy, -Sxx - Syy + Szz;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(N);
  const Eigen::Vector4d q = es.eigenvectors().col(3);  // largest eigenvalue last
  AlignmentTransform a;
  a.R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  a.scale = with_scale ? (yc.array() * (a.R * xc).array()).sum() / xc.squaredNorm() : 1.0;
  a.t = my - a.scale * a.R * mx;
  return a;
}

TEST(EvaluationAlignment, NoisyDataAgreesWithHornsMethod) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix3Xd x(3, 30), y(3, 30);
    const Eigen::Isometry3d T = random_se3(rng);
    for (int c = 0; c < 30; ++c) {
      x.col(c) = Eigen::Vector3d(5 * g(rng), 5 * g(rng), 2 * g(rng));
      y.col(c) = 1.7 * (T * x.col(c)) + Eigen::Vector3d(g(rng), g(rng), g(rng));
    }
    for (bool scale : {false, true}) {
      const AlignmentTransform a = umeyama_alignment(x, y, scale), h = horn(x, y, scale);
      EXPECT_LT((a.R - h.R).norm(), 1e-9);
      EXPECT_LT((a.t - h.t).norm(), 1e-9);
      EXPECT_NEAR(a.scale, h.scale, 1e-9);
    }
  }
}

TEST(EvaluationProperty, AlignedApeVanishesForAGloballyMovedEstimate) {
  std::mt19937 rng(3);
  const Trajectory gt = random_walk(rng, 60);
  const Eigen::Isometry3d T = random_se3(rng, 100.0);
  const EvaluationResult r = evaluate(gt, io::change_world_frame(T, gt));
  EXPECT_LT(r.ape.max, 1e-9);
  EXPECT_LT(r.rpe.max, 1e-9);
  EXPECT_LT((r.alignment.R - T.linear().transpose()).norm(), 1e-9);
}

TEST(EvaluationProperty, RpeIsInvariantToAGlobalTransform) {
  std::mt19937 rng(9);
  const Trajectory gt = random_walk(rng, 80);
  const Trajectory est = perturbed(gt, rng, 0.05);
  for (DeltaUnit unit : {DeltaUnit::kFrames, DeltaUnit::kMeters}) {
    EvaluationParams p;
    p.alignment = Alignment::kNone;
    p.rpe_delta = unit == DeltaUnit::kFrames ? 3.0 : 4.0;
    p.rpe_delta_unit = unit;
    const EvaluationResult a = evaluate(gt, est, p);
    const EvaluationResult b = evaluate(io::change_world_frame(random_se3(rng), gt),
                                        io::change_world_frame(random_se3(rng), est), p);
    ASSERT_EQ(a.rpe_pairs, b.rpe_pairs);
    ASSERT_GT(a.rpe.n, 5u);
    for (std::size_t i = 0; i < a.rpe_errors.size(); ++i)
      EXPECT_NEAR(a.rpe_errors[i], b.rpe_errors[i], 1e-9);
    EXPECT_GT(a.rpe.rmse, 1e-3);  // the perturbation is visible
  }
}

TEST(EvaluationProperty, RpeEqualsPlainMatrixAlgebra) {
  std::mt19937 rng(13);
  const Trajectory gt = random_walk(rng, 40);
  const Trajectory est = perturbed(gt, rng, 0.1);
  const IndexPairs pairs = pairs_by_frames(gt.size(), 2);
  const std::vector<double> e = rpe_translation_errors(gt, est, pairs);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto [i, j] = pairs[k];
    const Eigen::Matrix4d Q = gt[i].T_world_imu.matrix().inverse() * gt[j].T_world_imu.matrix();
    const Eigen::Matrix4d P = est[i].T_world_imu.matrix().inverse() * est[j].T_world_imu.matrix();
    const Eigen::Matrix4d E = Q.inverse() * P;
    const double expected = E.topRightCorner<3, 1>().norm();
    EXPECT_NEAR(e[k], expected, 1e-9);
  }
}

TEST(EvaluationProperty, Sim3AlignmentMakesScaledEstimateExact) {
  std::mt19937 rng(17);
  const Trajectory gt = random_walk(rng, 50);
  Trajectory est = io::change_world_frame(random_se3(rng), gt);
  for (auto& p : est) p.T_world_imu.translation() *= 0.3;
  EvaluationParams p;
  p.alignment = Alignment::kSim3;
  p.rpe_delta = 5.0;
  p.rpe_delta_unit = DeltaUnit::kMeters;
  const EvaluationResult r = evaluate(gt, est, p);
  EXPECT_NEAR(r.alignment.scale, 1.0 / 0.3, 1e-9);
  EXPECT_LT(r.ape.max, 1e-9);
  EXPECT_LT(r.rpe.max, 1e-9);
}

// The whole pipeline written the naive way (brute-force argmin association, Horn alignment,
// 4x4 matrix RPE, path pairs by their definition, long-double statistics) must agree with
// evaluate() on a jittery, gappy, noisy trajectory pair.
struct NaiveStats {
  double rmse, mean, median, std, min, max, sse;
};

NaiveStats naive_stats(std::vector<double> e) {
  long double s = 0, s2 = 0;
  for (double v : e) {
    s += v;
    s2 += static_cast<long double>(v) * v;
  }
  const long double n = e.size();
  const long double mean = s / n;
  long double dev = 0;
  for (double v : e) dev += (v - mean) * (v - mean);
  std::sort(e.begin(), e.end());
  const std::size_t m = e.size() / 2;
  return {double(std::sqrt(s2 / n)),
          double(mean),
          e.size() % 2 ? e[m] : 0.5 * (e[m - 1] + e[m]),
          double(std::sqrt(dev / n)),
          e.front(),
          e.back(),
          double(s2)};
}

void expect_stats(const ErrorStatistics& a, const NaiveStats& b, double tol) {
  EXPECT_NEAR(a.rmse, b.rmse, tol);
  EXPECT_NEAR(a.mean, b.mean, tol);
  EXPECT_NEAR(a.median, b.median, tol);
  EXPECT_NEAR(a.std, b.std, tol);
  EXPECT_NEAR(a.min, b.min, tol);
  EXPECT_NEAR(a.max, b.max, tol);
  EXPECT_NEAR(a.sse, b.sse, tol * std::max(1.0, b.sse));
}

TEST(EvaluationProperty, EndToEndEqualsNaiveFormulation) {
  std::mt19937 rng(21);
  const Trajectory truth = random_walk(rng, 300);
  // gt at 10 Hz; the estimate: every pose but some gaps, stamps jittered by up to +-12 ms
  // (some beyond the 10 ms window), noisy poses, in another world frame at 0.8 scale.
  std::uniform_int_distribution<int> jitter(-12, 12), keep(0, 9);
  Trajectory est;
  const Trajectory noisy = perturbed(truth, rng, 0.02);
  const Eigen::Isometry3d W = random_se3(rng, 50.0);
  for (std::size_t i = 0; i < noisy.size(); ++i) {
    if (keep(rng) == 0) continue;
    StampedPose p = noisy[i];
    p.stamp += jitter(rng) * kMs;
    p.T_world_imu = W * p.T_world_imu;
    p.T_world_imu.translation() *= 0.8;
    est.push_back(p);
  }
  for (Alignment align : {Alignment::kSe3, Alignment::kSim3}) {
    for (DeltaUnit unit : {DeltaUnit::kFrames, DeltaUnit::kMeters}) {
      EvaluationParams p;
      p.alignment = align;
      p.rpe_delta = unit == DeltaUnit::kFrames ? 5.0 : 7.5;
      p.rpe_delta_unit = unit;
      const EvaluationResult r = evaluate(truth, est, p);

      // Association: est is shorter, so each est stamp looks for its nearest gt stamp.
      Trajectory g, e;
      std::vector<double> t_gt;
      for (const auto& q : truth) t_gt.push_back(evo_seconds(q.stamp));
      for (const auto& q : est) {
        const double t = evo_seconds(q.stamp);
        std::size_t best = 0;
        for (std::size_t k = 1; k < truth.size(); ++k)
          if (std::abs(t_gt[k] - t) < std::abs(t_gt[best] - t)) best = k;
        if (std::abs(t_gt[best] - t) <= 0.01) {
          g.push_back(truth[best]);
          e.push_back(q);
        }
      }
      ASSERT_EQ(r.matched, g.size());
      Eigen::Matrix3Xd x(3, e.size()), y(3, g.size());
      for (std::size_t i = 0; i < e.size(); ++i) {
        x.col(i) = e[i].T_world_imu.translation();
        y.col(i) = g[i].T_world_imu.translation();
      }
      const AlignmentTransform h = horn(x, y, align == Alignment::kSim3);
      std::vector<Eigen::Matrix4d> P(e.size()), Q(g.size());
      std::vector<double> ape;
      for (std::size_t i = 0; i < e.size(); ++i) {
        Q[i] = g[i].T_world_imu.matrix();
        P[i] = Eigen::Matrix4d::Identity();
        P[i].topLeftCorner<3, 3>() = h.R * e[i].T_world_imu.linear();
        P[i].topRightCorner<3, 1>() = h.scale * h.R * x.col(i) + h.t;
        ape.push_back((P[i].topRightCorner<3, 1>() - Q[i].topRightCorner<3, 1>()).norm());
      }
      expect_stats(r.ape, naive_stats(ape), 1e-9);
      // Pairs: frames -> (kN, (k+1)N); metres -> next id where the path since the last id
      // first reaches delta (the first id: where the path from pose 0 does).
      std::vector<std::size_t> ids;
      if (unit == DeltaUnit::kFrames) {
        for (std::size_t i = 0; i < P.size(); i += 5) ids.push_back(i);
      } else {
        double path = 0;
        for (std::size_t i = 1; i < P.size(); ++i) {
          path += (P[i].topRightCorner<3, 1>() - P[i - 1].topRightCorner<3, 1>()).norm();
          if (path >= 7.5) {
            ids.push_back(i);
            path = 0;
          }
        }
      }
      std::vector<double> rpe;
      IndexPairs pairs;
      for (std::size_t k = 0; k + 1 < ids.size(); ++k) {
        const std::size_t i = ids[k], j = ids[k + 1];
        pairs.emplace_back(i, j);
        const Eigen::Matrix4d E = (Q[i].inverse() * Q[j]).inverse() * (P[i].inverse() * P[j]);
        rpe.push_back(E.topRightCorner<3, 1>().norm());
      }
      ASSERT_EQ(r.rpe_pairs, pairs);
      expect_stats(r.rpe, naive_stats(rpe), 1e-9);
    }
  }
}

}  // namespace
}  // namespace emvlio::eval
