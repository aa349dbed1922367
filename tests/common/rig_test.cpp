#include "estimator/common/rig.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace emvlio::common {
namespace {

TEST(Rig, EvenRingSpreadCoversTheFov) {
  LidarParams lidar;
  lidar.rings = 5;
  lidar.vertical_fov_min_rad = -0.4;
  lidar.vertical_fov_max_rad = 0.4;
  const auto e = lidar.ring_elevations_rad();
  ASSERT_EQ(e.size(), 5u);
  EXPECT_DOUBLE_EQ(e.front(), -0.4);
  EXPECT_DOUBLE_EQ(e.back(), 0.4);
  EXPECT_NEAR(e[2], 0.0, 1e-15);
}

TEST(Rig, CameraLookupAndUniqueIds) {
  RigParams rig;
  rig.cameras.resize(2);
  rig.cameras[0].id = "front";
  rig.cameras[1].id = "left";
  EXPECT_TRUE(rig.cameras_have_unique_ids());
  EXPECT_EQ(rig.camera_index("left"), 1);
  EXPECT_EQ(rig.camera_index("right"), -1);
  rig.cameras[1].id = "front";
  EXPECT_FALSE(rig.cameras_have_unique_ids());
}

TEST(Rig, CamerasResolveByIdFirstThenByRole) {
  RigParams rig;
  rig.cameras.resize(3);
  rig.cameras[0].id = "cam0";
  rig.cameras[0].role = "front";
  rig.cameras[1].id = "cam3";
  rig.cameras[1].role = "right";
  rig.cameras[2].id = "left";  // a role equal to its own id is no ambiguity
  rig.cameras[2].role = "left";
  EXPECT_TRUE(rig.camera_roles_are_unambiguous());
  EXPECT_EQ(rig.camera_index_by_id_or_role("cam3"), 1);
  EXPECT_EQ(rig.camera_index_by_id_or_role("front"), 0);
  EXPECT_EQ(rig.camera_index_by_id_or_role("left"), 2);
  EXPECT_EQ(rig.camera_index_by_id_or_role("rear"), -1);
  EXPECT_EQ(rig.camera_index_by_id_or_role(""), -1);  // cameras without a role match nothing
  EXPECT_EQ(rig.camera_index("front"), -1);           // ids only
  rig.cameras[1].role = "front";
  EXPECT_FALSE(rig.camera_roles_are_unambiguous()) << "two front cameras";
  rig.cameras[1].role = "cam0";
  EXPECT_FALSE(rig.camera_roles_are_unambiguous()) << "a role that is another camera's id";
}

}  // namespace
}  // namespace emvlio::common
