#include "estimator/io/config.hpp"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "estimator/common/rig.hpp"
#include "estimator/odometry/estimator_params.hpp"

namespace emvlio::io {
namespace {

using common::RigParams;
using odometry::EstimatorParams;

const std::string kConfigDir = std::string(EMVLIO_SOURCE_DIR) + "/config";

// Runs f, expecting a ConfigError; returns it for inspection.
template <class F>
ConfigError expect_config_error(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError thrown";
  return ConfigError("", "", -1, "");
}

TEST(Config, ShippedConfigsLoad) {
  EXPECT_NO_THROW(load_params_file<EstimatorParams>(kConfigDir + "/estimator.yaml"));
  const auto sim = load_params_file<RigParams>(kConfigDir + "/rigs/sim_default.yaml");
  EXPECT_EQ(sim.cameras.size(), 3u);
  EXPECT_EQ(sim.lidar.rings, 64);
  const auto ncd = load_params_file<RigParams>(kConfigDir + "/rigs/ncd_multi.yaml");
  EXPECT_EQ(ncd.lidar.rings, 128);
  ASSERT_EQ(ncd.cameras.size(), 3u);
  EXPECT_EQ(ncd.cameras[0].model, common::CameraModel::kPinholeEquidistant);
  EXPECT_NEAR(ncd.lidar.vertical_fov_max_rad, M_PI / 4, 1e-12);
}

TEST(Config, UnknownKeyNamesFilePathAndLine) {
  const std::string text =
      "lidar:\n"
      "  noise_removal:\n"
      "    enabled: true\n"
      "    angle_treshold_rad: 0.5\n";
  const auto e = expect_config_error([&] { load_params_text<EstimatorParams>(text, "tune.yaml"); });
  EXPECT_EQ(e.file(), "tune.yaml");
  EXPECT_EQ(e.key_path(), "lidar.noise_removal.angle_treshold_rad");
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(std::string(e.what()).find("tune.yaml:4"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
}

TEST(Config, NegativeRangeIsRejectedWithKeyPathAndLine) {
  const std::string text =
      "name: r\n"
      "lidar:\n"
      "  rings: 16\n"
      "  min_range_m: -1.0\n";
  const auto e = expect_config_error([&] { load_params_text<RigParams>(text, "rig.yaml"); });
  EXPECT_EQ(e.key_path(), "lidar.min_range_m");
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(std::string(e.what()).find("outside"), std::string::npos) << e.what();
}

TEST(Config, ListItemsAreNamedByIndex) {
  const std::string text =
      "cameras:\n"
      "  - id: a\n"
      "  - id: b\n"
      "    model: fisheye\n";
  const auto e = expect_config_error([&] { load_params_text<RigParams>(text, "rig.yaml"); });
  EXPECT_EQ(e.key_path(), "cameras[1].model");
  EXPECT_EQ(e.line(), 4);
  EXPECT_NE(std::string(e.what()).find("pinhole_radtan | pinhole_equidistant"), std::string::npos);
}

TEST(Config, WrongTypesAndCrossFieldRules) {
  auto e = expect_config_error([] { load_params_text<RigParams>("lidar:\n  rings: many\n", "r"); });
  EXPECT_EQ(e.key_path(), "lidar.rings");
  EXPECT_NE(std::string(e.what()).find("expected an integer"), std::string::npos);
  e = expect_config_error([] {
    load_params_text<RigParams>("lidar:\n  min_range_m: 5\n  max_range_m: 2\n", "r");
  });
  EXPECT_EQ(e.key_path(), "lidar.min_range_m");
  e = expect_config_error([] {
    load_params_text<RigParams>("cameras:\n  - id: x\n  - id: x\n", "r");
  });
  EXPECT_EQ(e.key_path(), "cameras");
}

TEST(Config, TransformsAreCheckedAndAcceptQuaternions) {
  auto e = expect_config_error([] {
    load_params_text<RigParams>(
        "lidar:\n  T_imu_lidar: [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]\n", "r");
  });
  EXPECT_NE(std::string(e.what()).find("not a rotation"), std::string::npos);
  const auto rig = load_params_text<RigParams>(
      "lidar:\n  T_imu_lidar:\n    translation: [1, 2, 3]\n"
      "    quaternion_xyzw: [0, 0, 0.7071067811865476, 0.7071067811865476]\n",
      "r");
  EXPECT_TRUE(rig.lidar.T_imu_lidar.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE((rig.lidar.T_imu_lidar.linear() * Eigen::Vector3d::UnitX())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(Config, DegreesAreConvertedToRadians) {
  const auto rig = load_params_text<RigParams>(
      "lidar:\n  rings: 2\n  vertical_angles_deg: [-15, 15]\n  vertical_fov_max_deg: 30\n", "r");
  ASSERT_EQ(rig.lidar.vertical_angles_rad.size(), 2u);
  EXPECT_NEAR(rig.lidar.vertical_angles_rad[1], 15.0 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(rig.lidar.vertical_fov_max_rad, M_PI / 6, 1e-15);
}

TEST(Config, OverridesApplyAndAreReportedAsSet) {
  const std::string text = "lio:\n  nns_skip:\n    alpha: 2.0\n";
  auto p = load_params_text<EstimatorParams>(
      text, "t", {parse_override("lio.nns_skip.alpha=3.5"), parse_override("lio.map_structure=kd_tree"),
                  parse_override("lidar.noise_removal.enabled=false")});
  EXPECT_DOUBLE_EQ(p.lio.nns_skip.alpha, 3.5);
  EXPECT_EQ(p.lio.map_structure, map::MapStructure::kKdTree);
  EXPECT_FALSE(p.lidar.noise_removal.enabled);
  const auto e = expect_config_error([&] {
    load_params_text<EstimatorParams>(text, "t", {parse_override("lio.nns_skip.alpa=1")});
  });
  EXPECT_EQ(e.key_path(), "lio.nns_skip.alpa");
  EXPECT_EQ(e.line(), 0);
  EXPECT_NE(std::string(e.what()).find("--set"), std::string::npos);
  EXPECT_THROW(parse_override("no_equals_sign"), ConfigError);
}

TEST(Config, OverrideReachesListItems) {
  const auto rig = load_params_file<RigParams>(kConfigDir + "/rigs/sim_default.yaml",
                                               {parse_override("cameras.1.topic=/x/y")});
  EXPECT_EQ(rig.cameras[1].topic, "/x/y");
}

TEST(Config, EffectiveConfigRoundTripsExactly) {
  auto rig = load_params_file<RigParams>(kConfigDir + "/rigs/ncd_multi.yaml");
  const std::string yaml = params_to_yaml(rig);
  const auto again = load_params_text<RigParams>(yaml, "effective");
  EXPECT_EQ(params_to_yaml(again), yaml);
  EXPECT_TRUE(again.cameras[2].T_imu_cam.isApprox(rig.cameras[2].T_imu_cam, 1e-15));
  EXPECT_EQ(again.lidar.vertical_fov_min_rad, rig.lidar.vertical_fov_min_rad);
}

TEST(Config, MissingFileAndBadSyntax) {
  auto e = expect_config_error([] { load_params_file<RigParams>("/nonexistent/rig.yaml"); });
  EXPECT_EQ(e.file(), "/nonexistent/rig.yaml");
  e = expect_config_error([] { load_params_text<RigParams>("lidar: [1, 2\n", "bad.yaml"); });
  EXPECT_EQ(e.file(), "bad.yaml");
  EXPECT_GT(e.line(), 0);
}

}  // namespace
}  // namespace emvlio::io
