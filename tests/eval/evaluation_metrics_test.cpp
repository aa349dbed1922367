// Hand-computed cases for evo's APE/RPE/statistics and the metre-delta pair selection.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "estimator/common/lie.hpp"
#include "estimator/io/config.hpp"
#include "estimator/eval/evaluation.hpp"

namespace emvlio::eval {
namespace {

using common::StampedPose;
using common::Trajectory;

constexpr common::Timestamp kStep = 100'000'000;  // 10 Hz
const double kSqrt2 = std::sqrt(2.0);

StampedPose pose_at(int i, const Eigen::Vector3d& p,
                    const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  StampedPose s;
  s.stamp = 1'000'000'000'000 + i * kStep;
  s.T_world_imu = common::make_isometry(R, p);
  return s;
}

// Poses at the given positions, identity orientation, 10 Hz stamps.
Trajectory path(const std::vector<Eigen::Vector3d>& positions) {
  Trajectory t;
  for (std::size_t i = 0; i < positions.size(); ++i)
    t.push_back(pose_at(static_cast<int>(i), positions[i]));
  return t;
}

// A square-ish non-collinear path (Umeyama needs rank >= 2).
Trajectory l_path() {
  return path({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {2, 2, 0.5}, {1, 2, 1}});
}

EvaluationParams params(Alignment a, double delta = 1.0, DeltaUnit unit = DeltaUnit::kFrames) {
  EvaluationParams p;
  p.alignment = a;
  p.rpe_delta = delta;
  p.rpe_delta_unit = unit;
  return p;
}

TEST(EvaluationStatistics, MatchNumpyDefinitionsByHand) {
  // errors 1, 2, 3, 4: mean 2.5, median (2+3)/2, population std sqrt(1.25), sse 30.
  const ErrorStatistics s = compute_statistics({4.0, 1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_DOUBLE_EQ(s.sse, 30.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(7.5));
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_EQ(s.n, 4u);
  const ErrorStatistics odd = compute_statistics({5.0, 1.0, 2.0});
  EXPECT_DOUBLE_EQ(odd.median, 2.0);
  EXPECT_THROW(compute_statistics({}), EvaluationError);
}

TEST(EvaluationStatistics, PairwiseSumAgreesWithLongDoubleOnLongArrays) {
  // 1000 values: the pairwise path (> 128 elements) must still be a correct sum.
  std::vector<double> e;
  long double ref = 0.0L;
  for (int i = 0; i < 1000; ++i) {
    e.push_back(0.001 * i + 1e-7 * (i % 7));
    ref += static_cast<long double>(e.back());
  }
  EXPECT_NEAR(compute_statistics(e).mean, static_cast<double>(ref / 1000.0L), 1e-15);
}

TEST(EvaluationHand, PureGlobalRotationNotAligned) {
  // gt along x at 0..4 m; estimate rotated 90 deg about z around the origin: e_i = i * sqrt(2).
  const Eigen::Matrix3d Rz = common::so3_exp(Eigen::Vector3d(0, 0, M_PI / 2));
  Trajectory gt, est;
  for (int i = 0; i < 5; ++i) {
    gt.push_back(pose_at(i, {double(i), 0, 0}));
    est.push_back(pose_at(i, Rz * Eigen::Vector3d(i, 0, 0), Rz));
  }
  const EvaluationResult r = evaluate(gt, est, params(Alignment::kNone));
  EXPECT_EQ(r.matched, 5u);
  EXPECT_NEAR(r.ape.max, 4 * kSqrt2, 1e-12);
  EXPECT_NEAR(r.ape.mean, 2 * kSqrt2, 1e-12);
  EXPECT_NEAR(r.ape.median, 2 * kSqrt2, 1e-12);
  EXPECT_NEAR(r.ape.rmse, std::sqrt(12.0), 1e-12);  // sqrt(2 * (0+1+4+9+16) / 5)
  EXPECT_NEAR(r.ape.std, 2.0, 1e-12);               // sqrt(2) * population std of 0..4
  EXPECT_NEAR(r.ape.sse, 60.0, 1e-12);
  EXPECT_NEAR(r.ape.min, 0.0, 1e-12);
  // A global transform leaves relative motion unchanged: RPE 0 (4 pairs for delta 1).
  EXPECT_EQ(r.rpe.n, 4u);
  EXPECT_NEAR(r.rpe.max, 0.0, 1e-12);
}

TEST(EvaluationHand, CollinearPathCannotBeAligned) {
  Trajectory gt;
  for (int i = 0; i < 5; ++i) gt.push_back(pose_at(i, {double(i), 0, 0}));
  try {
    evaluate(gt, gt, params(Alignment::kSe3));
    FAIL() << "no error";
  } catch (const EvaluationError& e) {
    EXPECT_NE(std::string(e.what()).find("Degenerate"), std::string::npos);
  }
}

TEST(EvaluationHand, BodyRotationGivesRpeButNoApe) {
  // Each estimated pose is the gt pose turned 90 deg about its own z: P_i = Q_i Rz. With
  // Q_rel = (I, d): E = Q_rel^-1 Rz^-1 Q_rel Rz = (I, Rz^T d - d), |.| = 2 |d| sin(45 deg).
  const Eigen::Matrix3d Rz = common::so3_exp(Eigen::Vector3d(0, 0, M_PI / 2));
  Trajectory gt, est;
  for (int i = 0; i < 4; ++i) {
    gt.push_back(pose_at(i, {double(i), 0, 0}));
    est.push_back(pose_at(i, {double(i), 0, 0}, Rz));
  }
  const EvaluationResult r = evaluate(gt, est, params(Alignment::kNone));
  EXPECT_NEAR(r.ape.max, 0.0, 1e-15);
  ASSERT_EQ(r.rpe.n, 3u);
  for (double e : r.rpe_errors) EXPECT_NEAR(e, kSqrt2, 1e-12);
  // delta 2 frames: ids 0, 2 -> one pair, |d| = 2 -> 2 sqrt(2).
  const EvaluationResult r2 = evaluate(gt, est, params(Alignment::kNone, 2));
  ASSERT_EQ(r2.rpe_pairs, (IndexPairs{{0, 2}}));
  EXPECT_NEAR(r2.rpe_errors[0], 2 * kSqrt2, 1e-12);
}

TEST(EvaluationHand, KnownOffset) {
  const Eigen::Vector3d c(0.1, -0.2, 0.3);
  const Trajectory gt = l_path();
  Trajectory est = gt;
  for (auto& p : est) p.T_world_imu.translation() += c;
  const EvaluationResult none = evaluate(gt, est, params(Alignment::kNone));
  for (double e : none.ape_errors) EXPECT_NEAR(e, std::sqrt(0.14), 1e-12);
  EXPECT_NEAR(none.ape.std, 0.0, 1e-12);
  EXPECT_NEAR(none.rpe.max, 0.0, 1e-12);
  const EvaluationResult se3 = evaluate(gt, est, params(Alignment::kSe3));
  EXPECT_NEAR(se3.ape.max, 0.0, 1e-12);
  EXPECT_LT((se3.alignment.t + c).norm(), 1e-12);
  EXPECT_TRUE(se3.alignment.R.isIdentity(1e-12));
}

TEST(EvaluationHand, Sim3RecoversScaleTwo) {
  // The estimate is the ground truth at half size, shifted: Sim(3) finds scale 2 and APE 0;
  // SE(3) cannot fix the size and keeps an error.
  const Trajectory gt = l_path();
  Trajectory est = gt;
  for (auto& p : est)
    p.T_world_imu.translation() = 0.5 * p.T_world_imu.translation() + Eigen::Vector3d(5, 0, 0);
  const EvaluationResult sim3 = evaluate(gt, est, params(Alignment::kSim3));
  EXPECT_NEAR(sim3.alignment.scale, 2.0, 1e-12);
  EXPECT_NEAR(sim3.ape.max, 0.0, 1e-12);
  EXPECT_NEAR(sim3.rpe.max, 0.0, 1e-12);
  const EvaluationResult se3 = evaluate(gt, est, params(Alignment::kSe3));
  EXPECT_DOUBLE_EQ(se3.alignment.scale, 1.0);
  EXPECT_GT(se3.ape.rmse, 0.1);
  // Unaligned consecutive steps are half as long: each RPE is half the step length.
  const EvaluationResult none = evaluate(gt, est, params(Alignment::kNone));
  EXPECT_NEAR(none.rpe_errors[0], 0.5, 1e-12);                    // step (1,0,0)
  EXPECT_NEAR(none.rpe_errors[3], 0.5 * std::sqrt(1.25), 1e-12);  // step (0,1,0.5)
}

TEST(EvaluationPairs, MetreDeltaChoosesPairsAsEvo) {
  // Steps 0.5 0.25 0.25 | 1.25 | 0.25 0.5 1.0 along changing axes (exact in binary).
  // Path since reset: 0, .5, .75, 1.0 -> id 3; 1.25 -> id 4; .25, .75, 1.75 -> id 7.
  const Trajectory t = path({{0, 0, 0},
                             {0.5, 0, 0},
                             {0.75, 0, 0},
                             {0.75, 0.25, 0},
                             {0.75, 1.5, 0},
                             {0.75, 1.5, 0.25},
                             {0.25, 1.5, 0.25},
                             {0.25, 1.5, 1.25}});
  EXPECT_EQ(pairs_by_path(t, 1.0), (IndexPairs{{3, 4}, {4, 7}}));
  // Pose 0 is never an id for delta > 0; delta 0 takes every pose.
  EXPECT_EQ(pairs_by_path(t, 0.0).size(), 7u);
  EXPECT_EQ(pairs_by_path(t, 0.0).front(), (std::pair<std::size_t, std::size_t>{0, 1}));
  // 1.5: 2.25 at pose 4 -> id 4; then .25, .75, 1.75 -> id 7.
  EXPECT_EQ(pairs_by_path(t, 1.5), (IndexPairs{{4, 7}}));
  // 2.0: id 4 only (then 1.75 < 2 by the end): one id makes no pair.
  EXPECT_TRUE(pairs_by_path(t, 2.0).empty());
  EXPECT_EQ(pairs_by_frames(8, 3), (IndexPairs{{0, 3}, {3, 6}}));
  EXPECT_EQ(pairs_by_frames(7, 3), (IndexPairs{{0, 3}, {3, 6}}));
  EXPECT_EQ(pairs_by_frames(6, 3), (IndexPairs{{0, 3}}));
}

TEST(EvaluationPairs, MetrePairsComeFromTheEstimate) {
  // evo's default (pairs_from_reference false): the estimate's path picks the pairs.
  Trajectory gt = path({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {3, 1, 0}});
  Trajectory est = path({{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}, {1.5, 0, 0}, {1.5, 0.5, 0}});
  const EvaluationResult r = evaluate(gt, est, params(Alignment::kNone, 1.0, DeltaUnit::kMeters));
  EXPECT_EQ(r.rpe_pairs, (IndexPairs{{2, 4}}));
  // E = Q_rel^-1 P_rel = (I, (0.5, 0.5, 0) - (1, 1, 0)).
  EXPECT_NEAR(r.rpe_errors[0], std::sqrt(0.5), 1e-12);
}

TEST(EvaluationErrors, EmptyPairListAndCounts) {
  const Trajectory gt = l_path();
  try {
    evaluate(gt, gt, params(Alignment::kNone, 100.0, DeltaUnit::kMeters));
    FAIL();
  } catch (const EvaluationError& e) {
    EXPECT_NE(std::string(e.what()).find("produced an empty index list"), std::string::npos);
  }
  EXPECT_THROW(evaluate(gt, gt, params(Alignment::kNone, 1.5)), EvaluationError);
  EXPECT_THROW(evaluate(gt, gt, params(Alignment::kNone, 0.0)), EvaluationError);
  EvaluationParams by_index = params(Alignment::kNone);
  by_index.associate_by_time = false;
  Trajectory shorter(gt.begin(), gt.end() - 1);
  EXPECT_THROW(evaluate(gt, shorter, by_index), EvaluationError);
  EXPECT_THROW(evaluate({}, gt), EvaluationError);
}

TEST(EvaluationJson, HasTheDocumentedStructure) {
  const Trajectory gt = l_path();
  Trajectory est = gt;
  for (auto& p : est) p.T_world_imu.translation() += Eigen::Vector3d(0.1, 0, 0);
  const EvaluationResult r = evaluate(gt, est, params(Alignment::kNone));
  const nlohmann::json j = nlohmann::json::parse(to_json(r));
  EXPECT_EQ(j["format"], "emvlio-evaluation");
  EXPECT_EQ(j["params"]["alignment"], "none");
  EXPECT_EQ(j["params"]["rpe_delta_unit"], "f");
  EXPECT_EQ(j["poses"]["matched"], 6);
  EXPECT_NEAR(j["ape"]["stats"]["rmse"].get<double>(), 0.1, 1e-12);
  EXPECT_EQ(j["ape"]["stats"]["n"], 6);
  EXPECT_EQ(j["ape"]["errors"].size(), 6u);
  EXPECT_EQ(j["ape"]["stamps_s"].size(), 6u);
  EXPECT_EQ(j["rpe"]["pairs"][0][1], 1);
  EXPECT_EQ(j["alignment"]["rotation"].size(), 3u);
  for (const char* k : {"rmse", "mean", "median", "std", "min", "max", "sse", "n"})
    EXPECT_TRUE(j["rpe"]["stats"].contains(k)) << k;
  EXPECT_FALSE(nlohmann::json::parse(to_json(r, false))["ape"].contains("errors"));
  EXPECT_EQ(to_json(r), to_json(evaluate(gt, est, params(Alignment::kNone))));  // deterministic
}

TEST(EvaluationParamsConfig, LoadsAndWritesThroughTheConfigVisitor) {
  const EvaluationParams p = io::load_params_text<EvaluationParams>(
      "alignment: sim3\nrpe_delta: 10\nrpe_delta_unit: m\nmax_diff_s: 0.02\n", "eval.yaml");
  EXPECT_EQ(p.alignment, Alignment::kSim3);
  EXPECT_EQ(p.rpe_delta, 10.0);
  EXPECT_EQ(p.rpe_delta_unit, DeltaUnit::kMeters);
  EXPECT_EQ(p.max_diff_s, 0.02);
  EXPECT_TRUE(p.associate_by_time);
  const EvaluationParams back = io::load_params_text<EvaluationParams>(io::params_to_yaml(p), "back.yaml");
  EXPECT_EQ(back.alignment, p.alignment);
  EXPECT_EQ(back.rpe_delta_unit, p.rpe_delta_unit);
  EXPECT_EQ(back.rpe_delta, p.rpe_delta);
  EXPECT_THROW(io::load_params_text<EvaluationParams>("alignment: affine\n", "eval.yaml"), io::ConfigError);
  EXPECT_THROW(io::load_params_text<EvaluationParams>("max_diff_s: -1\n", "eval.yaml"), io::ConfigError);
}

}  // namespace
}  // namespace emvlio::eval
