// The simulator uses the estimator's plain types and io, not its estimation: neither Ceres
// nor PCL may be loaded into a binary that links emvlio_sim alone.
#include <gtest/gtest.h>

#include "sim/scenario.hpp"
#include "tests/support/loaded_libraries.hpp"

namespace emvlio::sim {
namespace {

TEST(SimLinkage, NeitherCeresNorPclIsLoaded) {
  EXPECT_FALSE(scenario_names().empty());  // sim's code is linked
  const auto libs = testing::loaded_libraries();
  if (libs.empty()) GTEST_SKIP() << "/proc/self/maps is not readable here";
  EXPECT_EQ(testing::first_loaded(libs, {"libceres", "libpcl_", "libglog"}), "");
}

}  // namespace
}  // namespace emvlio::sim
