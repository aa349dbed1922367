#include "estimator/registration/scan_matcher.hpp"

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "tests/registration/grid_map.hpp"

namespace emvlio::registration {
namespace {

// Surfaces of a room with a pillar and a ramp, sampled every `step` metres: enough structure
// to constrain all six degrees of freedom.
common::PointVector room(float step) {
  common::PointVector pts;
  for (float a = -10; a <= 10; a += step)
    for (float b = -8; b <= 8; b += step) pts.emplace_back(a, b, 0.f);  // floor
  for (float a = -10; a <= 10; a += step)
    for (float z = 0; z <= 3; z += step) {
      pts.emplace_back(a, -8.f, z);
      pts.emplace_back(a, 8.f, z);
    }
  for (float b = -8; b <= 8; b += step)
    for (float z = 0; z <= 3; z += step) {
      pts.emplace_back(-10.f, b, z);
      pts.emplace_back(10.f, b, z);
    }
  for (float a = 2; a <= 3; a += step)
    for (float z = 0; z <= 3; z += step) {
      pts.emplace_back(a, 1.f, z);
      pts.emplace_back(a, 2.f, z);
      pts.emplace_back(2.f, a - 1.f, z);
      pts.emplace_back(3.f, a - 1.f, z);
    }
  for (float a = -6; a <= -2; a += step)
    for (float b = -6; b <= -3; b += step) pts.emplace_back(a, b, 0.3f * (a + 6.f));  // ramp
  return pts;
}

// The z = 0 plane over [lo, hi]^2, sampled every `step` metres.
common::PointVector floor_grid(float lo, float hi, float step) {
  common::PointVector pts;
  for (float a = lo; a <= hi; a += step)
    for (float b = lo; b <= hi; b += step) pts.emplace_back(a, b, 0.f);
  return pts;
}

common::PointVector room_edges(float step) {
  common::PointVector pts;
  for (float z = 0; z <= 3; z += step)
    for (auto [x, y] : {std::pair{2.f, 1.f}, {3.f, 1.f}, {2.f, 2.f}, {3.f, 2.f}, {-10.f, -8.f},
                        {10.f, -8.f}, {-10.f, 8.f}, {10.f, 8.f}})
      pts.emplace_back(x, y, z);
  return pts;
}

Eigen::Isometry3d perturb(const Eigen::Isometry3d& T, std::mt19937& rng, double t_max, double r_max) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  common::Vector6d xi;
  xi << t_max * u(rng), t_max * u(rng), t_max * u(rng), r_max * u(rng), r_max * u(rng), r_max * u(rng);
  return common::make_isometry(common::so3_exp(xi.tail<3>()), T.translation() + xi.head<3>()) *
         common::make_isometry(T.linear(), Eigen::Vector3d::Zero());
}

// The scan: map points seen from body pose T_true, in the body frame, with noise.
common::PointVector body_points(const common::PointVector& world, const Eigen::Isometry3d& T_true,
                             std::mt19937& rng, double noise) {
  std::normal_distribution<float> n(0.f, static_cast<float>(noise));
  common::PointVector out;
  const Eigen::Isometry3f inv = T_true.inverse().cast<float>();
  for (const auto& p : world) out.push_back(inv * (p + common::Point(n(rng), n(rng), n(rng))));
  return out;
}

double translation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
double rotation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return common::rotation_angle(a.linear().transpose() * b.linear());
}

struct Fixture {
  testing::GridMap planar_map{1.0f}, edge_map{1.0f};
  common::PointVector scan_planar, scan_edges;
  Eigen::Isometry3d T_true = common::make_isometry(common::so3_exp(Eigen::Vector3d(0.02, -0.03, 0.4)),
                                                   Eigen::Vector3d(1.0, -0.5, 1.2));
  Fixture() {
    planar_map.insert(room(0.1f));
    edge_map.insert(room_edges(0.05f));
    std::mt19937 rng(9);
    scan_planar = body_points(room(0.5f), T_true, rng, 0.01);
    scan_edges = body_points(room_edges(0.3f), T_true, rng, 0.01);
  }
};

TEST(ScanMatcher, RecoversThePoseFromPerturbedStarts) {
  Fixture f;
  std::mt19937 rng(4);
  ScanMatcher matcher;
  for (int trial = 0; trial < 8; ++trial) {
    const Eigen::Isometry3d guess = perturb(f.T_true, rng, 0.5, 5.0 * M_PI / 180);
    const auto r = matcher.match(f.scan_edges, f.scan_planar, &f.edge_map, &f.planar_map, guess);
    EXPECT_TRUE(r.ok);
    EXPECT_TRUE(r.converged) << "trial " << trial << " iterations " << r.iterations;
    EXPECT_FALSE(r.degenerate);
    EXPECT_EQ(r.status, ScanMatchStatus::kOk) << r.failure;
    EXPECT_GT(r.inlier_fraction, 0.8);
    EXPECT_LT(translation_error(r.T_world_imu, f.T_true), 0.01) << "trial " << trial;
    EXPECT_LT(rotation_error(r.T_world_imu, f.T_true), 0.1 * M_PI / 180) << "trial " << trial;
    EXPECT_GT(r.edge_correspondences, 10u);
    EXPECT_GT(r.planar_correspondences, 500u);
    // The information J^T W J is symmetric and well conditioned in all six directions.
    EXPECT_LT((r.hessian - r.hessian.transpose()).norm(), 1e-9 * r.hessian.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<common::Matrix6d>(r.hessian).eigenvalues().minCoeff(), 100.0);
  }
}

TEST(ScanMatcher, NnsSkipSavesSearchesAndKeepsTheAnswer) {
  Fixture f;
  std::mt19937 rng(6);
  NnsSkipParams off;
  off.enabled = false;
  ScanMatchParams p;
  p.convergence_translation_m = 1e-5;  // run past the first small steps so skipping shows
  p.convergence_rotation_rad = 1e-5;
  ScanMatcher with_skip(p), without_skip(p, off);
  int skipped = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Isometry3d guess = perturb(f.T_true, rng, 0.3, 3.0 * M_PI / 180);
    const auto a = with_skip.match(f.scan_edges, f.scan_planar, &f.edge_map, &f.planar_map, guess);
    const auto b = without_skip.match(f.scan_edges, f.scan_planar, &f.edge_map, &f.planar_map, guess);
    EXPECT_EQ(b.nns_calls, b.iterations);
    EXPECT_LE(a.nns_calls, a.iterations);
    skipped += a.iterations - a.nns_calls;
    EXPECT_LT(translation_error(a.T_world_imu, b.T_world_imu), 2e-3);
    EXPECT_LT(rotation_error(a.T_world_imu, b.T_world_imu), 0.02 * M_PI / 180);
    EXPECT_LT(translation_error(a.T_world_imu, f.T_true), 0.01);
  }
  EXPECT_GT(skipped, 0);
}

// Reused neighbourhoods change how often the map is searched, never the answer: the same
// correspondences give the same pose, bit for bit.
TEST(ScanMatcher, ReusedNeighbourhoodsGiveTheIdenticalMatchWithFewerSearches) {
  Fixture f;
  std::mt19937 rng(9);
  ScanMatchParams cached, fresh;
  fresh.reuse_neighborhoods = false;
  cached.convergence_translation_m = fresh.convergence_translation_m = 1e-5;
  cached.convergence_rotation_rad = fresh.convergence_rotation_rad = 1e-5;
  NnsSkipParams off;
  off.enabled = false;  // search every iteration: the cache does all the saving
  ScanMatcher with_cache(cached, off), without_cache(fresh, off);
  std::int64_t searches_cached = 0, searches_fresh = 0, reuses = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Isometry3d guess = perturb(f.T_true, rng, 0.3, 3.0 * M_PI / 180);
    const auto a = with_cache.match(f.scan_edges, f.scan_planar, &f.edge_map, &f.planar_map, guess);
    const auto b = without_cache.match(f.scan_edges, f.scan_planar, &f.edge_map, &f.planar_map, guess);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.edge_correspondences, b.edge_correspondences);
    EXPECT_EQ(a.planar_correspondences, b.planar_correspondences);
    EXPECT_TRUE(a.T_world_imu.matrix() == b.T_world_imu.matrix()) << "trial " << trial;
    EXPECT_TRUE(a.hessian == b.hessian);
    EXPECT_EQ(b.knn_reuses, 0);
    searches_cached += a.knn_queries;
    searches_fresh += b.knn_queries;
    reuses += a.knn_reuses;
  }
  EXPECT_EQ(searches_cached + reuses, searches_fresh);  // every query answered once
  EXPECT_LT(2 * searches_cached, searches_fresh);
}

TEST(ScanMatcher, FlatGroundIsDegenerateAndKeepsTheGuessInFreeDirections) {
  testing::GridMap ground(1.0f);
  ground.insert(floor_grid(-10.f, 10.f, 0.1f));
  std::mt19937 rng(1);
  const Eigen::Isometry3d T_true = Eigen::Isometry3d::Identity();
  const auto scan = body_points(floor_grid(-8.f, 8.f, 0.5f), T_true, rng, 0.0);
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.translation() = Eigen::Vector3d(0.3, -0.2, 0.2);  // x, y free; z constrained
  ScanMatcher matcher;
  const auto r = matcher.match({}, scan, nullptr, &ground, guess);
  EXPECT_TRUE(r.degenerate);
  EXPECT_EQ(r.status, ScanMatchStatus::kDegenerate);
  EXPECT_NEAR(r.T_world_imu.translation().z(), 0.0, 1e-3);
  EXPECT_NEAR(r.T_world_imu.translation().x(), 0.3, 1e-6);
  EXPECT_NEAR(r.T_world_imu.translation().y(), -0.2, 1e-6);
  // x, y and yaw are unobservable on a plane: the information has (almost) nothing along x.
  EXPECT_LT(r.hessian(0, 0), 1e-6 * r.hessian(2, 2));
}

// The x = x0 wall over y in [-8, 8], z in [0, 3], sampled every `step` metres.
common::PointVector wall_at(float x0, float step) {
  common::PointVector pts;
  for (float y = -8; y <= 8; y += step)
    for (float z = 0; z <= 3; z += step) pts.emplace_back(x0, y, z);
  return pts;
}

// The VIO's guess as a prior (issue #14), on the corridor's mechanism: a floor and one far wall
// that the map holds 0.5 m off (as a map built at lagging poses does). The wall constrains x
// weakly but above the degeneracy threshold, y and yaw not at all, so the scan is degenerate.
// Projection alone follows the wall's wrong x; the prior keeps x near the guess, while z (the
// floor, strong) still follows the LiDAR.
TEST(ScanMatcher, AVioGuessIsAPriorWhereTheScanIsDegenerate) {
  testing::GridMap map(1.0f);
  map.insert(floor_grid(-10.f, 10.f, 0.1f));
  map.insert(wall_at(30.5f, 0.1f));
  std::mt19937 rng(3);
  common::PointVector world = floor_grid(-8.f, 8.f, 0.5f);
  for (const auto& p : wall_at(30.f, 1.0f)) world.push_back(p);
  const auto scan = body_points(world, Eigen::Isometry3d::Identity(), rng, 0.0);
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.translation() = Eigen::Vector3d(0.0, 0.0, 0.15);
  ScanMatcher matcher;
  const auto projected = matcher.match({}, scan, nullptr, &map, guess);
  const auto with_prior = matcher.match({}, scan, nullptr, &map, guess, true);
  ASSERT_TRUE(projected.degenerate);
  ASSERT_TRUE(with_prior.degenerate);
  EXPECT_GT(projected.constrained_projection(0, 0), 0.99);  // x counted as constrained
  EXPECT_GT(projected.T_world_imu.translation().x(), 0.4);  // pulled by the wrong wall
  EXPECT_LT(std::abs(with_prior.T_world_imu.translation().x()), 0.15);
  EXPECT_NEAR(with_prior.T_world_imu.translation().z(), 0.0, 1e-3);  // the floor's, not the guess's
  EXPECT_NEAR(with_prior.T_world_imu.translation().y(), 0.0, 1e-3);
}

// A scan that is not degenerate never takes the prior: the same bits as without it.
TEST(ScanMatcher, AWellConstrainedScanIgnoresTheGuessPrior) {
  testing::GridMap planar(1.0f);
  planar.insert(room(0.1f));
  std::mt19937 rng(5);
  const auto scan = body_points(room(0.4f), Eigen::Isometry3d::Identity(), rng, 0.005);
  const Eigen::Isometry3d guess = perturb(Eigen::Isometry3d::Identity(), rng, 0.2, 0.05);
  ScanMatcher matcher;
  const auto a = matcher.match({}, scan, nullptr, &planar, guess);
  const auto b = matcher.match({}, scan, nullptr, &planar, guess, true);
  ASSERT_FALSE(a.degenerate);
  EXPECT_TRUE(a.T_world_imu.matrix() == b.T_world_imu.matrix());
  EXPECT_LT(translation_error(a.T_world_imu, Eigen::Isometry3d::Identity()), 0.01);
}

// The relative degeneracy test does not depend on how many correspondences there are: the
// same floor sampled 16x more densely gives the same scaled eigenvalues (an absolute
// threshold on J^T J would flip between them), and it is judged at every linearization.
TEST(ScanMatcher, RelativeDegeneracyIsIndependentOfThePointCount) {
  testing::GridMap ground(1.0f);
  ground.insert(floor_grid(-10.f, 10.f, 0.1f));
  std::mt19937 rng(3);
  auto floor = [&](float step) {
    return body_points(floor_grid(-8.f, 8.f, step), Eigen::Isometry3d::Identity(), rng, 0.002);
  };
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.translation().z() = 0.1;
  ScanMatcher matcher;
  const auto sparse = matcher.match({}, floor(2.0f), nullptr, &ground, guess);
  const auto dense = matcher.match({}, floor(0.5f), nullptr, &ground, guess);
  EXPECT_GT(dense.planar_correspondences, 12 * sparse.planar_correspondences);
  for (const auto* r : {&sparse, &dense}) {
    EXPECT_EQ(r->status, ScanMatchStatus::kDegenerate) << r->failure;
    EXPECT_EQ(r->degenerate_directions, 3);  // x, y, yaw
    EXPECT_NEAR(r->T_world_imu.translation().z(), 0.0, 2e-3);
  }
  EXPECT_NEAR(sparse.min_relative_eigenvalue, dense.min_relative_eigenvalue, 1e-3);
}

// Started ever farther from the truth (up to 4 m and 60 deg per axis), matches begin to settle
// in wrong minima or run out of iterations; whatever they do, none reports ok while off.
TEST(ScanMatcher, IsNeverOkWhenOff) {
  Fixture f;
  std::mt19937 rng(12);
  ScanMatcher matcher;
  int ok = 0, flagged = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const double scale = (trial + 1) / 12.0;  // near starts first, then farther ones
    const Eigen::Isometry3d guess = perturb(f.T_true, rng, 4.0 * scale, 60.0 * scale * M_PI / 180);
    const auto r = matcher.match(f.scan_edges, f.scan_planar, &f.edge_map, &f.planar_map, guess);
    const bool on = translation_error(r.T_world_imu, f.T_true) < 0.05 &&
                    rotation_error(r.T_world_imu, f.T_true) < 0.5 * M_PI / 180;
    if (r.status == ScanMatchStatus::kOk) {
      EXPECT_TRUE(on) << "trial " << trial << ": ok but "
                      << translation_error(r.T_world_imu, f.T_true) << " m off, inliers " << r.inlier_fraction
                      << " rms " << r.rms_residual_m << " it " << r.iterations << " conv " << r.converged
                      << " corr " << r.planar_correspondences << "+" << r.edge_correspondences;
      ++ok;
    } else {
      EXPECT_TRUE(r.status != ScanMatchStatus::kFailed || !r.failure.empty());
      ++flagged;
    }
  }
  EXPECT_GT(ok, 0);       // the near starts still work
  EXPECT_GT(flagged, 0);  // and the far ones are caught
}

TEST(ScanMatcher, TooFewCorrespondencesIsNotOk) {
  testing::GridMap empty(1.0f);
  common::PointVector scan = {common::Point(1, 2, 3)};
  ScanMatcher matcher;
  const auto r = matcher.match({}, scan, nullptr, &empty, Eigen::Isometry3d::Identity());
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, ScanMatchStatus::kFailed);
  EXPECT_NE(r.failure.find("too few correspondences"), std::string::npos) << r.failure;
  EXPECT_TRUE(r.T_world_imu.isApprox(Eigen::Isometry3d::Identity()));
}

}  // namespace
}  // namespace emvlio::registration
