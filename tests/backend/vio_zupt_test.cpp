// Zero-velocity updates of the sliding-window VIO (issue #21): a platform at rest in a box of
// landmarks, features without depth (no LiDAR) and so without parallax, and an accelerometer
// whose mean drifts as a vibrating MAV's does (a slowly growing offset the bias random walk
// cannot follow). With every frame set marked stationary the pose stays put; without, the IMU
// carries it away. The oracle is the true pose: the platform does not move.
#include <gtest/gtest.h>

#include <vector>

#include "estimator/backend/sliding_window_vio.hpp"
#include "estimator/common/lie.hpp"
#include "synthetic_scene.hpp"

namespace emvlio::backend {
namespace {

const Eigen::Quaterniond kAttitude(common::so3_exp(Eigen::Vector3d(0.05, -0.03, 0.4)));

struct RestingWorld {
  std::vector<Eigen::Vector3d> landmarks = testing::box_landmarks(11);
  common::ImuParams imu;

  VioFrame frame(double t, bool stationary) const {
    VioFrame f;
    f.stamp = common::from_seconds(t);
    f.stationary = stationary;
    const Eigen::Isometry3d T_wi = common::make_isometry(kAttitude, Eigen::Vector3d::Zero());
    for (int c = 0; c < 2; ++c) {
      const Eigen::Isometry3d T_cw = (T_wi * testing::synthetic_extrinsic(c)).inverse();
      for (std::size_t k = 0; k < landmarks.size(); ++k) {
        const Eigen::Vector3d p = T_cw * landmarks[k];
        if (p.z() < 0.5 || std::abs(p.x() / p.z()) > 0.8 || std::abs(p.y() / p.z()) > 0.6) continue;
        f.observations.push_back({(static_cast<std::uint64_t>(c) << 48) | k, static_cast<std::uint32_t>(c),
                                  p.normalized(), 0.0});
      }
    }
    return f;
  }

  // Specific force at rest plus an offset growing 0.075 m/s^2 per second (vibration rectified).
  imu::Preintegration preintegrate(double t0, double t1, const common::ImuBias& lin) const {
    imu::Preintegration pre(imu, lin);
    const double h = 0.005;
    const Eigen::Vector3d f_rest = kAttitude.conjugate() * Eigen::Vector3d(0, 0, imu.gravity_mps2);
    for (double t = t0; t < t1 - 1e-9; t += h)
      pre.integrate(f_rest + Eigen::Vector3d(0.06, -0.04, 0.02) * (t + 0.5 * h), Eigen::Vector3d::Zero(), h);
    return pre;
  }
};

// The largest distance from the start over 4 s at 20 Hz.
double max_excursion(bool stationary) {
  const RestingWorld w;
  VioParams params;
  SlidingWindowVio vio(params, w.imu, {{testing::synthetic_extrinsic(0), 400.0}, {testing::synthetic_extrinsic(1), 400.0}});
  common::NavState start;
  start.q_world_imu = kAttitude;
  vio.initialize(start, w.frame(0.0, stationary));
  double worst = 0.0;
  for (int k = 1; k <= 80; ++k) {
    const double t = 0.05 * k;
    const double t_kf = common::to_seconds(vio.last_keyframe_stamp());
    const VioResult r = vio.add_frame(w.frame(t, stationary), w.preintegrate(t_kf, t, vio.last_keyframe_bias()));
    EXPECT_FALSE(r.failed) << r.reason << " at " << t;
    worst = std::max(worst, r.state.p_world_imu.norm());
  }
  return worst;
}

TEST(VioZupt, StationaryFrameSetsHoldTheRestingPose) {
  const double held = max_excursion(true);
  const double free = max_excursion(false);
  std::printf("max excursion over 4 s at rest: %.4f m with ZUPT, %.4f m without\n", held, free);
  EXPECT_LT(held, 0.005);
  EXPECT_GT(free, 4 * held);  // the drifting accelerometer moves it without
}

}  // namespace
}  // namespace emvlio::backend
