// The visual-inertial alignment against the synthetic motion it must recover: camera centres
// scaled down by an unknown factor in a reference frame tilted away from gravity, IMU readings
// with a gyroscope bias. The alignment must find the bias, the scale, gravity and velocities,
// with the scale free and with the scale given (as the LiDAR depths give it).
#include <gtest/gtest.h>

#include <cstdio>

#include "estimator/backend/visual_inertial_alignment.hpp"
#include "estimator/common/lie.hpp"
#include "synthetic_motion.hpp"

namespace emvlio::backend {
namespace {

using testing::SyntheticMotion;

constexpr double kScale = 2.7;  // metres per SfM unit
const Eigen::Vector3d kGyroBias(0.01, -0.02, 0.015);

Eigen::Isometry3d camera_on_imu() {
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return common::make_isometry(R, Eigen::Vector3d(0.08, -0.05, 0.03));
}

struct Window {
  std::vector<SfmFrame> frames;
  std::vector<imu::Preintegration> pre;
  Eigen::Matrix3d R_c0_w;
  std::vector<double> times;
};

Window make_window(const common::ImuParams& imu) {
  Window w;
  const Eigen::Isometry3d T_ic = camera_on_imu();
  for (int k = 0; k < 10; ++k) w.times.push_back(0.3 + 0.15 * k);
  const double t_ref = w.times[3];
  const Eigen::Isometry3d T_w_c0 = common::make_isometry(SyntheticMotion::R(t_ref), SyntheticMotion::p(t_ref)) * T_ic;
  w.R_c0_w = T_w_c0.linear().transpose();
  for (double t : w.times) {
    const Eigen::Isometry3d T_w_cam = common::make_isometry(SyntheticMotion::R(t), SyntheticMotion::p(t)) * T_ic;
    const Eigen::Isometry3d T_c0_cam = T_w_c0.inverse() * T_w_cam;
    w.frames.push_back({common::from_seconds(t), w.R_c0_w * SyntheticMotion::R(t), T_c0_cam.translation() / kScale});
  }
  for (std::size_t k = 0; k + 1 < w.times.size(); ++k) {
    imu::Preintegration pre(imu, common::ImuBias{});
    const double h = 0.001;
    const int steps = static_cast<int>(std::lround((w.times[k + 1] - w.times[k]) / h));
    for (int s = 0; s < steps; ++s) {
      const double tm = w.times[k] + (s + 0.5) * h;
      pre.integrate(SyntheticMotion::acc(tm, imu.gravity_mps2), SyntheticMotion::gyro(tm) + kGyroBias, h);
    }
    w.pre.push_back(pre);
  }
  return w;
}

void expect_recovered(const Window& w, const Alignment& a, const common::ImuParams& imu) {
  ASSERT_TRUE(a.ok()) << a.failure;
  EXPECT_LT((a.gyro_bias - kGyroBias).norm(), 5e-4);
  EXPECT_NEAR(a.scale, kScale, 0.01 * kScale);
  const Eigen::Vector3d g_c0 = w.R_c0_w * Eigen::Vector3d(0, 0, -imu.gravity_mps2);
  EXPECT_LT(std::acos(std::clamp(a.gravity_c0.normalized().dot(g_c0.normalized()), -1.0, 1.0)), 0.2 * M_PI / 180);
  // The aligned world differs from the true one by a heading only.
  const Eigen::Matrix3d R_est_true = a.states[0].q_world_imu.toRotationMatrix() * SyntheticMotion::R(w.times[0]).transpose();
  EXPECT_GT((R_est_true * Eigen::Vector3d::UnitZ()).z(), std::cos(0.2 * M_PI / 180));
  for (std::size_t k = 0; k < w.times.size(); ++k) {
    const double t = w.times[k];
    EXPECT_LT((a.states[k].v_world - R_est_true * SyntheticMotion::v(t)).norm(), 0.03) << k;
    const Eigen::Vector3d moved = a.states[k].p_world_imu - a.states[0].p_world_imu;
    EXPECT_LT((moved - R_est_true * (SyntheticMotion::p(t) - SyntheticMotion::p(w.times[0]))).norm(), 0.02) << k;
  }
}

TEST(VisualInertialAlignment, RecoversGyroBiasScaleGravityAndVelocities) {
  const common::ImuParams imu;
  const Window w = make_window(imu);
  expect_recovered(w, align_visual_inertial(w.frames, w.pre, camera_on_imu(), 0.0, AlignmentParams{}), imu);
}

TEST(VisualInertialAlignment, AKnownScaleIsKept) {
  const common::ImuParams imu;
  const Window w = make_window(imu);
  const Alignment a = align_visual_inertial(w.frames, w.pre, camera_on_imu(), kScale, AlignmentParams{});
  expect_recovered(w, a, imu);
  EXPECT_EQ(a.scale, kScale);
  EXPECT_LT(a.residual_rms, 1e-3);  // noiseless: the IMU and the reconstruction agree
}

// A scale 70 % off leaves velocities and gravity to absorb most of it over a short window, but
// not all: the residual grows, and a bound below it rejects the alignment.
TEST(VisualInertialAlignment, AWrongScaleRaisesTheResidualAndABoundRejectsIt) {
  const common::ImuParams imu;
  const Window w = make_window(imu);
  const Alignment right = align_visual_inertial(w.frames, w.pre, camera_on_imu(), kScale, AlignmentParams{});
  const Alignment wrong = align_visual_inertial(w.frames, w.pre, camera_on_imu(), 0.3 * kScale, AlignmentParams{});
  std::printf("residual RMS: right scale %.5f, 0.3 x scale %.5f\n", right.residual_rms, wrong.residual_rms);
  EXPECT_GT(wrong.residual_rms, 10 * right.residual_rms);
  AlignmentParams strict;
  strict.max_residual_rms = 0.5 * wrong.residual_rms;
  const Alignment rejected = align_visual_inertial(w.frames, w.pre, camera_on_imu(), 0.3 * kScale, strict);
  EXPECT_FALSE(rejected.ok());
  EXPECT_NE(rejected.failure.find("residual"), std::string::npos) << rejected.failure;
  EXPECT_TRUE(align_visual_inertial(w.frames, w.pre, camera_on_imu(), kScale, strict).ok());
  EXPECT_FALSE(align_visual_inertial({w.frames[0], w.frames[1]}, {w.pre[0]}, camera_on_imu(), 0.0, {}).ok());
}

}  // namespace
}  // namespace emvlio::backend
