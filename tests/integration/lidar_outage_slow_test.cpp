// The issue's own case (issue #21): quad_medium with a 10 s LiDAR outage and three cameras,
// away from its camera faults (front blinded 20-30 s, left occluded 45-55 s).
#include "lidar_outage_run.hpp"

namespace emvlio::testing {
namespace {

TEST(LidarOutageSlow, TheVioBridgesTenSecondsOfQuadMedium) {
  const OutageRun r = run_with_outage("quad_medium", 60.0, 70.0);
  EXPECT_LE(r.evaluation.ape.rmse, 0.10);  // the bound
  expect_bridged(r, 60.0, 70.0);
}

}  // namespace
}  // namespace emvlio::testing
