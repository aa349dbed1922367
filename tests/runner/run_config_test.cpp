// The run configuration: estimator tuning + rig, --set routed by prefix, written back as the
// effective config that loads unchanged.
#include "runner/run_config.hpp"

#include <gtest/gtest.h>

#include "estimator/io/config.hpp"

namespace emvlio::runner {
namespace {

const std::string kConfigDir = std::string(EMVLIO_SOURCE_DIR) + "/config";

TEST(RunConfig, RunConfigRoutesRigOverridesAndWritesBothFiles) {
  const auto cfg = load_run_config(kConfigDir + "/estimator.yaml", kConfigDir + "/rigs/sim_default.yaml",
                                   {"rig.lidar.max_range_m=40", "lio.nns_skip.enabled=false"});
  EXPECT_DOUBLE_EQ(cfg.rig.lidar.max_range_m, 40.0);
  EXPECT_FALSE(cfg.estimator.lio.nns_skip.enabled);
  const std::string dir = std::string(EMVLIO_TEST_OUTPUT_DIR) + "/effective_config";
  write_effective_config(cfg, dir);
  const auto back = load_run_config(dir + "/config.yaml", dir + "/rig.yaml", {});
  EXPECT_DOUBLE_EQ(back.rig.lidar.max_range_m, 40.0);
  EXPECT_FALSE(back.estimator.lio.nns_skip.enabled);
  EXPECT_EQ(io::params_to_yaml(back.rig), io::params_to_yaml(cfg.rig));
}

}  // namespace
}  // namespace emvlio::runner
