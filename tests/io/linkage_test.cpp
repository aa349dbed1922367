// emvlio_io is the I/O layer below the estimator: it links common (and its own readers'
// libraries), not the LIO, so neither Ceres nor PCL may come along.
#include <gtest/gtest.h>

#include "estimator/io/trajectory_io.hpp"
#include "tests/support/loaded_libraries.hpp"

namespace emvlio::io {
namespace {

TEST(IoLinkage, NeitherCeresNorPclIsLoaded) {
  EXPECT_THROW(read_tum("/nonexistent/trajectory.tum"), std::exception);  // io's code is linked
  const auto libs = testing::loaded_libraries();
  if (libs.empty()) GTEST_SKIP() << "/proc/self/maps is not readable here";
  EXPECT_EQ(testing::first_loaded(libs, {"libceres", "libpcl_", "libglog"}), "");
}

}  // namespace
}  // namespace emvlio::io
