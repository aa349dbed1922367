// The VIO's visual SfM initialization on noiseless synthetic data: two cameras in a box of
// landmarks along the backend tests' synthetic motion, IMU at 200 Hz with a gyroscope bias.
// Once its window is full it must give the truth's velocity, attitude against gravity and
// gyroscope bias (position and heading are its own: nothing observes them), with the scale
// from the LiDAR depths and without them; and it must refuse while there is no parallax.
#include <gtest/gtest.h>

#include <random>

#include "../backend/synthetic_motion.hpp"
#include "../backend/synthetic_scene.hpp"
#include "estimator/common/lie.hpp"
#include "estimator/odometry/visual_sfm_init.hpp"

namespace emvlio::odometry {
namespace {

using backend::testing::SyntheticMotion;

const Eigen::Vector3d kGyroBias(0.01, -0.015, 0.02);

Eigen::Isometry3d extrinsic(int c) { return backend::testing::synthetic_extrinsic(c); }

struct World {
  std::vector<Eigen::Vector3d> landmarks = backend::testing::box_landmarks(5);
  // Observations of the motion at t; `still` freezes it at t = 0 (no parallax).
  backend::VioFrame frame(double t, bool with_depth, bool still) const {
    backend::VioFrame f;
    f.stamp = common::from_seconds(t);
    const double tm = still ? 0.0 : t;
    const Eigen::Isometry3d T_wi = common::make_isometry(SyntheticMotion::R(tm), SyntheticMotion::p(tm));
    for (int c = 0; c < 2; ++c) {
      const Eigen::Isometry3d T_cw = (T_wi * extrinsic(c)).inverse();
      for (std::size_t k = 0; k < landmarks.size(); ++k) {
        const Eigen::Vector3d p = T_cw * landmarks[k];
        if (p.z() < 0.5 || std::abs(p.x() / p.z()) > 0.8 || std::abs(p.y() / p.z()) > 0.6) continue;
        backend::VisualObservation o;
        o.feature_id = (static_cast<std::uint64_t>(c) << 48) | k;
        o.camera = static_cast<std::uint32_t>(c);
        o.bearing = p.normalized();
        if (with_depth && k % 4 == 0) o.depth_m = p.norm();
        f.observations.push_back(o);
      }
    }
    return f;
  }
};

imu::ImuBuffer imu_samples(double t_end, double g, bool still) {
  imu::ImuBuffer buf;
  for (int k = 0; k * 0.005 <= t_end + 1e-9; ++k) {
    const double t = still ? 0.0 : k * 0.005;
    buf.push({common::from_seconds(k * 0.005), SyntheticMotion::acc(t, g),
              (still ? Eigen::Vector3d::Zero() : SyntheticMotion::gyro(t)) + kGyroBias});
  }
  return buf;
}

std::vector<backend::VioCamera> cameras() { return {{extrinsic(0), 400.0}, {extrinsic(1), 400.0}}; }

// Feeds frame sets at 20 Hz until the initializer succeeds (or 4 s pass).
std::optional<SfmInitResult> run(bool with_depth, bool still, double& t_done, std::string& failure) {
  const World w;
  common::ImuParams imu;
  const imu::ImuBuffer buf = imu_samples(5.0, imu.gravity_mps2, still);
  VisualSfmInitializer init(backend::SfmInitParams{}, imu, cameras());
  for (int k = 0; k <= 80; ++k) {
    t_done = 0.05 * k;
    auto r = init.add(w.frame(t_done, with_depth, still), buf);
    failure = init.last_failure();
    if (r) return r;
  }
  return std::nullopt;
}

void expect_true_state(const SfmInitResult& r, double t) {
  const common::NavState& s = r.state();
  EXPECT_EQ(s.stamp, common::from_seconds(t));
  const Eigen::Matrix3d R_true = SyntheticMotion::R(t);
  // Attitude against gravity: the body's up vector in the world.
  const Eigen::Vector3d up_est = s.q_world_imu.toRotationMatrix().transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_true = R_true.transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::clamp(up_est.dot(up_true), -1.0, 1.0)), 0.5 * M_PI / 180);
  // Velocity in the body frame (heading-free), and its vertical component.
  const Eigen::Vector3d v_body_est = s.q_world_imu.conjugate() * s.v_world;
  EXPECT_LT((v_body_est - R_true.transpose() * SyntheticMotion::v(t)).norm(), 0.05);
  EXPECT_NEAR(s.v_world.z(), SyntheticMotion::v(t).z(), 0.05);
  EXPECT_LT((s.bias.gyro - kGyroBias).norm(), 2e-3);
}

TEST(VisualSfmInit, RecoversVelocityAttitudeAndGyroBiasWithLidarScale) {
  double t = 0;
  std::string failure;
  const auto r = run(true, false, t, failure);
  ASSERT_TRUE(r.has_value()) << failure;
  EXPECT_TRUE(r->scale_from_lidar);
  EXPECT_GE(r->points, 50);
  EXPECT_LE(t, 1.6);  // the first full window: 10 frame sets 0.15 s apart
  expect_true_state(*r, t);
  // The whole window, for a joint start: its newest state is the result's.
  ASSERT_EQ(r->window_states.size(), 10u);
  EXPECT_EQ(r->window_frames.size(), 10u);
  EXPECT_EQ(r->window_pre.size(), 9u);
  EXPECT_EQ(r->window_states.back().p_world_imu, r->state().p_world_imu);
  EXPECT_EQ(r->window_frames.back().stamp, r->state().stamp);
}

TEST(VisualSfmInit, RecoversTheScaleFromTheImuWithoutLidarDepths) {
  double t = 0;
  std::string failure;
  const auto r = run(false, false, t, failure);
  ASSERT_TRUE(r.has_value()) << failure;
  EXPECT_FALSE(r->scale_from_lidar);
  expect_true_state(*r, t);
}

TEST(VisualSfmInit, RefusesWithoutParallax) {
  double t = 0;
  std::string failure;
  EXPECT_FALSE(run(true, true, t, failure).has_value());
  EXPECT_NE(failure.find("parallax"), std::string::npos) << failure;
}

}  // namespace
}  // namespace emvlio::odometry
