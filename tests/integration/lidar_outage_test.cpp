// A LiDAR outage in the full system (issue #21): every scan dropped for a stretch while three
// cameras keep going. The VIO bridges it (its poses continue the trajectory in the LIO's
// world, health degraded, not ok) and hands back to the LIO without a reset: the first scan
// after the outage starts from the VIO's state. ci_quad raised to 20 s with 10 s dark here;
// quad_medium with a 10 s outage is the slow variant (lidar_outage_slow_test.cpp).
#include "lidar_outage_run.hpp"

namespace emvlio::testing {
namespace {

TEST(LidarOutage, TheVioBridgesTenSecondsOfCiQuadAndHandsBack) {
  const OutageRun r = run_with_outage("ci_quad", 6.0, 16.0, {{"duration_s", "20"}});
  EXPECT_LE(r.evaluation.ape.rmse, 0.10);
  expect_bridged(r, 6.0, 16.0);
}

}  // namespace
}  // namespace emvlio::testing
