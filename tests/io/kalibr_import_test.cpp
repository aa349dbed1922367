// Kalibr camchain import: a camchain-imucam.yaml in Kalibr's own layout for the Newer College
// multi-camera rig (values: ../shared/docs/newer_college_multicam.md) comes back as rig
// cameras with T_imu_cam = T_cam_imu^-1, and bad files fail naming camera and key.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "estimator/io/config.hpp"
#include "estimator/io/kalibr_import.hpp"

namespace emvlio::io {
namespace {

Eigen::Isometry3d pose(const Eigen::Matrix3d& R_approx, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(R_approx).normalized().toRotationMatrix();  // 4-8 digit sources
  T.translation() = t;
  return T;
}

// cam0 as calibrated (Alphasense IMU -> cam0); cam1/cam2 the side cameras cam3/cam4 of the
// robot model (their lenses are not published: cam0's stand in).
std::vector<Eigen::Isometry3d> ncd_T_imu_cam() {
  Eigen::Matrix3d R0, R3, R4;
  R0 << 0.00343916, -0.00100545, 0.99999358, 0.99997599, 0.00601977, -0.00343304, -0.00601628,
      0.99998138, 0.00102613;
  R3 << -0.9999, 0.0061, 0.0082, 0.0082, -0.0017, 1.0, 0.0061, 1.0, 0.0017;
  R4 << 1.0, 0.0044, -0.0052, -0.0052, -0.0025, -1.0, -0.0044, 1.0, -0.0025;
  return {pose(R0, {0.04922168, 0.04723672, -0.00939957}), pose(R3, {-0.006, 0.062, -0.0105}),
          pose(R4, {-0.00789, -0.0772, -0.01356})};
}

// One camera block exactly as Kalibr writes it (keys sorted, T_cam_imu as a list of rows).
std::string kalibr_block(int i, const Eigen::Isometry3d& T_imu_cam, const std::string& overlaps,
                         const std::string& topic) {
  const Eigen::Matrix4d T = T_imu_cam.inverse().matrix();
  std::string s = "cam" + std::to_string(i) + ":\n  T_cam_imu:\n";
  char row[256];
  for (int r = 0; r < 4; ++r) {
    std::snprintf(row, sizeof row, "  - [%.12f, %.12f, %.12f, %.12f]\n", T(r, 0), T(r, 1), T(r, 2), T(r, 3));
    s += row;
  }
  s += "  cam_overlaps: " + overlaps + "\n  camera_model: pinhole\n";
  s += "  distortion_coeffs: [-0.04217, -0.00413, 0.00179, -0.00063]\n";
  s += "  distortion_model: equidistant\n  intrinsics: [352.779, 354.609, 359.035, 260.546]\n";
  s += "  resolution: [720, 540]\n  rostopic: " + topic + "\n  timeshift_cam_imu: 0.0031\n";
  return s;
}

std::string ncd_camchain() {
  const auto T = ncd_T_imu_cam();
  return kalibr_block(0, T[0], "[]", "/alphasense_driver_ros/cam0") +
         kalibr_block(1, T[1], "[]", "/alphasense_driver_ros/cam3") +
         kalibr_block(2, T[2], "[]", "/alphasense_driver_ros/cam4");
}

TEST(KalibrImport, NewerCollegeCamchainBecomesRigCameras) {
  const auto cams = parse_kalibr_camchain(ncd_camchain(), "camchain-imucam.yaml");
  const auto truth = ncd_T_imu_cam();
  ASSERT_EQ(cams.size(), 3u);
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const auto& c = cams[i];
    EXPECT_EQ(c.id, "cam" + std::to_string(i));
    EXPECT_EQ(c.model, common::CameraModel::kPinholeEquidistant);
    EXPECT_DOUBLE_EQ(c.intrinsics[0], 352.779);
    EXPECT_DOUBLE_EQ(c.distortion[3], -0.00063);
    EXPECT_EQ(c.width, 720);
    EXPECT_EQ(c.height, 540);
    EXPECT_DOUBLE_EQ(c.time_offset_s, 0.0031);
    EXPECT_LT((c.T_imu_cam.matrix() - truth[i].matrix()).cwiseAbs().maxCoeff(), 1e-10) << i;
  }
  EXPECT_EQ(cams[1].topic, "/alphasense_driver_ros/cam3");
  // cam0 looks forward: its optical axis (camera z) is the IMU's x.
  EXPECT_GT(cams[0].T_imu_cam.linear().col(2).x(), 0.9999);
  // The cameras go into a rig that loads back with the same numbers.
  common::RigParams rig;
  rig.cameras = cams;
  const auto back = load_params_text<common::RigParams>(params_to_yaml(rig), "rig.yaml");
  ASSERT_EQ(back.cameras.size(), 3u);
  EXPECT_LT((back.cameras[2].T_imu_cam.matrix() - truth[2].matrix()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(KalibrImport, BadFilesNameCameraAndKey) {
  std::string text = ncd_camchain();
  text.replace(text.find("distortion_model: equidistant"), 29, "distortion_model: fov");
  try {
    parse_kalibr_camchain(text, "x.yaml");
    FAIL() << "an unsupported distortion model was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.yaml: cam0.distortion_model"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_kalibr_camchain("imu0: {}\n", "y.yaml"), std::runtime_error);
  std::string short_k = ncd_camchain();
  short_k.replace(short_k.find("intrinsics: [352.779, 354.609, 359.035, 260.546]"), 48, "intrinsics: [352.779]");
  EXPECT_THROW(parse_kalibr_camchain(short_k, "z.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace emvlio::io
