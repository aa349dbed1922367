// LIO only on the short ci_* scenarios (CI, label integration): ATE RMSE (SE(3)-aligned)
// <= 0.10 m, no re-initialization, and the same input gives the identical trajectory.
#include <gtest/gtest.h>

#include <cstdio>

#include "lio_scenario.hpp"

namespace emvlio::testing {
namespace {

constexpr double kMaxAteRmse = 0.10;  // m, issue 7

void expect_good_run(const LioScenarioRun& r, const std::string& name) {
  const auto& c = r.run.counters;
  std::printf("%s: %lld scans, ATE RMSE %.4f m (max %.4f), RPE RMSE %.4f m, degraded %lld, "
              "real-time factor %.2f\n",
              name.c_str(), static_cast<long long>(c.scans_processed), r.evaluation.ape.rmse,
              r.evaluation.ape.max, r.evaluation.rpe.rmse, static_cast<long long>(c.scans_degraded),
              r.run.real_time_factor);
  const runner::PerScanStats& per_scan = r.run.per_scan;
  std::printf("  per matched scan: points %.0f -> %.0f after noise removal, %.0f edges, %.0f planar, "
              "%.1f iterations, %.1f NNS calls, %.0f kNN queries\n",
              per_scan.mean("matched.points_before_noise_removal"),
              per_scan.mean("matched.points_after_noise_removal"), per_scan.mean("matched.edge_points"),
              per_scan.mean("matched.planar_points"), per_scan.mean("iterations"), per_scan.mean("nns_calls"),
              per_scan.mean("knn_queries"));
  for (const auto& [stage, t] : r.run.stages)
    std::printf("  %-20s median %7.2f ms  p95 %7.2f ms\n", stage.c_str(), t.median_ms, t.p95_ms);
  EXPECT_GT(c.scans_processed, 50);
  EXPECT_TRUE(c.static_initialization);
  EXPECT_EQ(c.reinitializations, 0) << "diverged";
  EXPECT_NE(r.run.final_health, odometry::Health::kFailed);
  EXPECT_LE(r.evaluation.ape.rmse, kMaxAteRmse);
  EXPECT_GE(r.evaluation.matched, static_cast<std::size_t>(c.scans_processed));
}

class LioCi : public ::testing::TestWithParam<const char*> {};

TEST_P(LioCi, AccurateWithoutDivergence) {
  expect_good_run(run_lio_scenario(GetParam()), GetParam());
}

// ci_corridor is the LiDAR-degenerate one: a smooth 3 m wide corridor where only the end walls,
// 50-70 m away, say where along it the sensor is. It holds the bound because sparse scenes get
// a finer planar leaf (lidar.features.min_feature_points): at the 0.8 m leaf only ~1k features
// survive and simulator seeds 3-6 gave 0.03-0.21 m (0.04-0.047 m with it).
INSTANTIATE_TEST_SUITE_P(Scenarios, LioCi,
                         ::testing::Values("ci_quad", "ci_fast_turns", "ci_faults", "ci_corridor"));

// Sparse LiDARs (issue #16): ci_quad with the VLP-16's and HDL-32E's vertical layouts holds
// the same bound, and no match is failed on more than a few scans.
class LioCiSparseLidar : public ::testing::TestWithParam<const char*> {};

TEST_P(LioCiSparseLidar, AccurateWithoutDivergence) {
  const LioScenarioRun r = run_lio_scenario("ci_quad", {}, {}, GetParam());
  expect_good_run(r, std::string("ci_quad on ") + GetParam());
  EXPECT_LE(r.run.counters.scans_match_failed, 3);
}

INSTANTIATE_TEST_SUITE_P(Rigs, LioCiSparseLidar, ::testing::Values("sim_vlp16", "sim_hdl32"));

TEST(LioCiDeterminism, SameInputGivesIdenticalTrajectory) {
  // The first 5 s of ci_quad (rest, start walking, first turn) keep the test short.
  const LioScenarioRun a = run_lio_scenario("ci_quad", {}, {{"duration_s", "5"}});
  const LioScenarioRun b = run_lio_scenario("ci_quad", {}, {{"duration_s", "5"}});
  EXPECT_GT(a.run.trajectory.size(), 30u);
  ASSERT_EQ(a.run.trajectory.size(), b.run.trajectory.size());
  for (std::size_t i = 0; i < a.run.trajectory.size(); ++i) {
    ASSERT_EQ(a.run.trajectory[i].stamp, b.run.trajectory[i].stamp);
    ASSERT_TRUE(a.run.trajectory[i].T_world_imu.matrix() == b.run.trajectory[i].T_world_imu.matrix())
        << "pose " << i << " differs";
  }
}

}  // namespace
}  // namespace emvlio::testing
