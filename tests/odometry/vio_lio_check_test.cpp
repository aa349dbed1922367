// The VIO-against-LIO check: agreeing motions pass, a VIO velocity 15 cm/s off is caught
// after one window of well-constrained scans (not before), a degenerate scan or a VIO gap
// restarts the run, and the VIO's world frame (rotated, offset) does not matter.
#include <gtest/gtest.h>

#include "estimator/common/lie.hpp"
#include "estimator/odometry/vio_lio_check.hpp"

namespace emvlio::odometry {
namespace {

Eigen::Isometry3d lio_pose(double t) {
  return common::make_isometry(common::so3_exp(Eigen::Vector3d(0.0, 0.0, 0.3 * t)),
                               Eigen::Vector3d(1.0 * t, 0.2 * std::sin(t), 0.0));
}

// The VIO in its own world: rotated and shifted, its motion `drift_mps` faster along x.
Eigen::Isometry3d vio_pose(double t, double drift_mps) {
  const Eigen::Isometry3d world = common::make_isometry(common::so3_exp(Eigen::Vector3d(0.1, -0.2, 2.0)),
                                                        Eigen::Vector3d(5.0, -3.0, 1.0));
  Eigen::Isometry3d T = lio_pose(t);
  T.translation().x() += drift_mps * t;
  return world * T;
}

TEST(VioLioCheck, AgreeingMotionsPassInAnyVioWorld) {
  VioLioCheck check(VioLioCheckParams{});
  for (int k = 0; k < 100; ++k) {
    const double t = 0.1 * k;
    EXPECT_EQ(check.add(common::from_seconds(t), lio_pose(t), true, vio_pose(t, 0.0)), "") << t;
  }
}

TEST(VioLioCheck, AVelocityErrorIsCaughtAfterOneWindow) {
  VioLioCheck check(VioLioCheckParams{});  // 0.1 m over 1 s
  std::string why;
  double caught = -1;
  for (int k = 0; k < 30 && why.empty(); ++k) {
    const double t = 0.1 * k;
    why = check.add(common::from_seconds(t), lio_pose(t), true, vio_pose(t, 0.15));
    if (!why.empty()) caught = t;
  }
  EXPECT_NEAR(caught, 1.0, 1e-9);  // 0.15 m over the first full second
  EXPECT_NE(why.find("disagreement"), std::string::npos) << why;
}

TEST(VioLioCheck, DegenerateScansAndVioGapsRestartTheRun) {
  VioLioCheck check(VioLioCheckParams{});
  for (int k = 0; k < 40; ++k) {
    const double t = 0.1 * k;
    // Every 8th scan is degenerate, every 8th + 4 has no VIO pose: no run reaches 1 s.
    const bool degenerate = k % 8 == 0;
    const auto vio = k % 8 == 4 ? std::nullopt : std::optional<Eigen::Isometry3d>(vio_pose(t, 0.3));
    EXPECT_EQ(check.add(common::from_seconds(t), lio_pose(t), !degenerate, vio), "") << t;
  }
}

// Scans before and after a LiDAR outage are not one run: the VIO drifted 0.3 m over the 10 s
// it bridged alone, which the LIO's first match corrects; only drift within one window of
// consecutive scans counts.
TEST(VioLioCheck, ALidarOutageBetweenScansStartsANewRun) {
  VioLioCheck check(VioLioCheckParams{});
  auto vio = [](double t) { return vio_pose(t, 0.0) * common::make_isometry(Eigen::Matrix3d::Identity(),
                                                                            Eigen::Vector3d(t > 10 ? 0.3 : 0.0, 0, 0)); };
  for (int k = 0; k < 60; ++k) {
    const double t = k < 30 ? 0.1 * k : 10.0 + 0.1 * k;  // scans to 2.9 s, then from 13 s
    EXPECT_EQ(check.add(common::from_seconds(t), lio_pose(t), true, vio(t)), "") << t;
  }
}

}  // namespace
}  // namespace emvlio::odometry
