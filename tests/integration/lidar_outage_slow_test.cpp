// The issue's own case (issue #21): quad_medium with a 10 s LiDAR outage and three cameras,
// away from its camera faults (front blinded 20-30 s, left occluded 45-55 s).
#include "lidar_outage_run.hpp"

namespace emvlio::testing {
namespace {

TEST(LidarOutageSlow, TheVioBridgesTenSecondsOfQuadMedium) {
  expect_bridged(run_with_outage("quad_medium", 60.0, 70.0), 60.0, 70.0, 0.10);
}

}  // namespace
}  // namespace emvlio::testing
