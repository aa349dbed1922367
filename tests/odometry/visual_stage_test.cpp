// The snapshot's camera entries carry the frontend's own verdict: a black camera is "blind"
// because it is "dark" (its light shows failed), not just a failed light.
#include "estimator/odometry/visual_stage.hpp"

#include <gtest/gtest.h>

#include "estimator/io/config.hpp"

namespace emvlio::odometry {
namespace {

TEST(VisualStage, SnapshotHealthNamesTheFrontendsStatusAndReason) {
  const auto rig = io::load_params_file<common::RigParams>(std::string(EMVLIO_SOURCE_DIR) +
                                                           "/config/rigs/sim_default.yaml");
  ASSERT_FALSE(rig.cameras.empty());
  const common::CameraParams cam = rig.cameras[0];
  VisualStage stage(vision::VisionParams{}, {cam});
  const auto before = stage.health();
  ASSERT_EQ(before.size(), 1u);
  EXPECT_EQ(before[0].status, "");  // no frame yet
  const PoseAt no_pose = [](common::Timestamp) { return std::optional<Eigen::Isometry3d>(); };
  for (int k = 0; k < 4; ++k) {
    common::CameraImage black;
    black.camera_id = cam.id;
    black.stamp = k * 50'000'000LL;
    black.width = cam.width;
    black.height = cam.height;
    black.pixels.assign(static_cast<std::size_t>(cam.width) * cam.height, k % 2 ? 5 : 0);  // changing: not frozen
    stage.add_image(black, no_pose);
  }
  stage.finish(no_pose);
  const auto after = stage.health();
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].camera_id, cam.id);
  EXPECT_EQ(after[0].status, "blind");
  EXPECT_EQ(after[0].reason, "dark");
  EXPECT_EQ(after[0].health, Health::kFailed);
}

}  // namespace
}  // namespace emvlio::odometry
