// LIO only on the long quad_medium and quad_hard scenarios (label slow: scripts/test --slow).
#include <gtest/gtest.h>

#include <cstdio>

#include "lio_scenario.hpp"

namespace emvlio::testing {
namespace {

class LioSlow : public ::testing::TestWithParam<const char*> {};

TEST_P(LioSlow, AccurateWithoutDivergence) {
  const LioScenarioRun r = run_lio_scenario(GetParam());
  const auto& c = r.run.counters;
  std::printf("%s: %lld scans, ATE RMSE %.4f m (max %.4f), RPE RMSE %.4f m, real-time factor %.2f\n",
              GetParam(), static_cast<long long>(c.scans_processed), r.evaluation.ape.rmse,
              r.evaluation.ape.max, r.evaluation.rpe.rmse, r.run.real_time_factor);
  EXPECT_EQ(c.reinitializations, 0);
  EXPECT_LE(r.evaluation.ape.rmse, 0.10);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, LioSlow, ::testing::Values("quad_medium", "quad_hard"));

TEST(LioSlowDeterminism, QuadHardTwiceIsIdentical) {
  const LioScenarioRun a = run_lio_scenario("quad_hard");
  const LioScenarioRun b = run_lio_scenario("quad_hard");
  ASSERT_EQ(a.run.trajectory.size(), b.run.trajectory.size());
  for (std::size_t i = 0; i < a.run.trajectory.size(); ++i)
    ASSERT_TRUE(a.run.trajectory[i].T_world_imu.matrix() == b.run.trajectory[i].T_world_imu.matrix());
}

}  // namespace
}  // namespace emvlio::testing
