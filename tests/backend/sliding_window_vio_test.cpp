// The multi-camera sliding-window VIO on noiseless simulated data: two cameras with
// Alphasense-like extrinsics in a box of landmarks, exact IMU readings along the synthetic
// motion. The estimate converges to the ground truth through keyframes and marginalization;
// a camera going blind only lowers the feature count; the same input gives the same bytes.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "estimator/backend/sliding_window_vio.hpp"
#include "estimator/common/lie.hpp"
#include "synthetic_motion.hpp"
#include "synthetic_scene.hpp"

namespace emvlio::backend {
namespace {

using testing::SyntheticMotion;

Eigen::Isometry3d extrinsic(int c) { return testing::synthetic_extrinsic(c); }

struct World {
  std::vector<Eigen::Vector3d> landmarks = testing::box_landmarks(7);
  common::ImuParams imu;

  VioFrame frame(double t, int cameras, bool cam0_blind) const {
    VioFrame f;
    f.stamp = common::from_seconds(t);
    const Eigen::Isometry3d T_wi = common::make_isometry(SyntheticMotion::R(t), SyntheticMotion::p(t));
    for (int c = 0; c < cameras; ++c) {
      if (c == 0 && cam0_blind) continue;
      const Eigen::Isometry3d T_cw = (T_wi * extrinsic(c)).inverse();
      for (std::size_t k = 0; k < landmarks.size(); ++k) {
        const Eigen::Vector3d p = T_cw * landmarks[k];
        if (p.z() < 0.5 || std::abs(p.x() / p.z()) > 0.8 || std::abs(p.y() / p.z()) > 0.6) continue;
        VisualObservation o;
        o.feature_id = (static_cast<std::uint64_t>(c) << 48) | k;
        o.camera = static_cast<std::uint32_t>(c);
        o.bearing = p.normalized();
        if (k % 4 == 0) o.depth_m = p.norm();  // some features with LiDAR depth
        f.observations.push_back(o);
      }
    }
    return f;
  }

  imu::Preintegration preintegrate(double t0, double t1, const common::ImuBias& lin) const {
    imu::Preintegration pre(imu, lin);
    const double h = 0.001;
    const int steps = static_cast<int>(std::lround((t1 - t0) / h));
    for (int k = 0; k < steps; ++k) {
      const double tm = t0 + (k + 0.5) * h;
      pre.integrate(SyntheticMotion::acc(tm, imu.gravity_mps2), SyntheticMotion::gyro(tm), h);
    }
    return pre;
  }
};

struct RunOutcome {
  std::vector<common::NavState> states;
  std::vector<VioResult> results;
  int max_size = 0;
};

RunOutcome run_vio(const World& w, int cameras, double blind_after_s, const VioParams& params) {
  std::vector<VioCamera> cams;
  for (int c = 0; c < cameras; ++c) cams.push_back({extrinsic(c), 400.0});
  SlidingWindowVio vio(params, w.imu, cams);
  common::NavState start = SyntheticMotion::state(0.0);
  start.v_world += Eigen::Vector3d(0.05, -0.04, 0.0);  // the LIO's velocity is never exact
  vio.initialize(start, w.frame(0.0, cameras, false));
  RunOutcome out;
  for (int k = 1; k <= 60; ++k) {  // 3 s at 20 Hz
    const double t = 0.05 * k;
    const double t_kf = common::to_seconds(vio.last_keyframe_stamp());
    const VioResult r =
        vio.add_frame(w.frame(t, cameras, t > blind_after_s), w.preintegrate(t_kf, t, vio.last_keyframe_bias()));
    out.results.push_back(r);
    out.states.push_back(r.state);
    out.max_size = std::max(out.max_size, vio.size());
  }
  return out;
}

double position_error(const common::NavState& s, double t) { return (s.p_world_imu - SyntheticMotion::p(t)).norm(); }
double rotation_error(const common::NavState& s, double t) {
  return common::rotation_angle(SyntheticMotion::R(t).transpose() * s.q_world_imu.toRotationMatrix());
}

// Keyframes often (the box is far for this motion), so the window turns over many times.
VioParams fast_keyframes() {
  VioParams p;
  p.window_size = 6;
  p.keyframe.min_parallax_px = 3.0;
  return p;
}

TEST(SlidingWindowVio, ConvergesToTheTruthOnNoiselessDataThroughMarginalization) {
  const World w;
  const VioParams params = fast_keyframes();
  const RunOutcome run = run_vio(w, 2, 1e9, params);
  int keyframes = 0, marginalized = 0;
  for (const auto& r : run.results) {
    EXPECT_FALSE(r.failed) << r.reason;
    EXPECT_GT(r.features_used_per_camera[0], 20);
    EXPECT_GT(r.features_used_per_camera[1], 20);
    keyframes += r.keyframe;
    marginalized += r.marginalized;
  }
  EXPECT_GT(marginalized, 10);
  EXPECT_LE(run.max_size, params.window_size + 1);
  const double t_end = 3.0;
  EXPECT_LT(position_error(run.states.back(), t_end), 2e-3);
  EXPECT_LT(rotation_error(run.states.back(), t_end), 1e-3);
  EXPECT_LT((run.states.back().v_world - SyntheticMotion::v(t_end)).norm(), 5e-3);
  EXPECT_LT(run.states.back().bias.acc.norm(), 0.02);
  EXPECT_LT(run.states.back().bias.gyro.norm(), 2e-3);
  // The start velocity was 6 cm/s off; vision brings it back (IMU alone would keep it).
  EXPECT_LT((run.states[10].v_world - SyntheticMotion::v(0.55)).norm(), 0.03);
}

TEST(SlidingWindowVio, ABlindCameraOnlyLowersTheFeatureCount) {
  const World w;
  const RunOutcome run = run_vio(w, 2, 1.0, fast_keyframes());
  int cam0_before = 1 << 30;
  for (std::size_t k = 0; k < run.results.size(); ++k) {
    const VioResult& r = run.results[k];
    EXPECT_FALSE(r.failed) << r.reason;
    EXPECT_GT(r.features_used_per_camera[1], 20);
    if (0.05 * (k + 1) <= 1.0) continue;
    EXPECT_LE(r.features_used_per_camera[0], cam0_before);  // blind: its tracks only leave
    cam0_before = r.features_used_per_camera[0];
  }
  EXPECT_EQ(run.results.back().features_used_per_camera[0], 0);  // marginalized with their keyframes
  EXPECT_LT(position_error(run.states.back(), 3.0), 0.01);
  EXPECT_LT(rotation_error(run.states.back(), 3.0), 3e-3);
}

TEST(SlidingWindowVio, FailsWhenNoCameraSeesAnythingAndSameInputGivesSameBytes) {
  const World w;
  const RunOutcome a = run_vio(w, 2, 1e9, VioParams{});
  const RunOutcome b = run_vio(w, 2, 1e9, VioParams{});
  ASSERT_EQ(a.states.size(), b.states.size());
  for (std::size_t k = 0; k < a.states.size(); ++k) {
    EXPECT_EQ(0, std::memcmp(a.states[k].p_world_imu.data(), b.states[k].p_world_imu.data(), 3 * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(a.states[k].q_world_imu.coeffs().data(), b.states[k].q_world_imu.coeffs().data(),
                             4 * sizeof(double)));
  }
  // One camera, blind after 1 s: once the window is full the VIO reports too few features.
  const RunOutcome blind = run_vio(w, 1, 1.0, fast_keyframes());
  bool failed = false;
  for (const auto& r : blind.results) failed = failed || (r.failed && r.reason.rfind("features", 0) == 0);
  EXPECT_TRUE(failed);
}

// The joint start (vio.sfm.joint_cameras): a whole SfM-like window at once, its states a few
// centimetres and 5 cm/s off the truth, solved with both cameras and the IMU; the window then
// runs on from there.
TEST(SlidingWindowVio, AWindowStartSolvesEveryFrameWithEveryCamera) {
  const World w;
  VioParams params = fast_keyframes();
  params.window_size = 10;
  std::vector<VioCamera> cams = {{extrinsic(0), 400.0}, {extrinsic(1), 400.0}};
  SlidingWindowVio vio(params, w.imu, cams);
  std::vector<common::NavState> states;
  std::vector<VioFrame> frames;
  std::vector<imu::Preintegration> pre;
  for (int k = 0; k < 10; ++k) {
    const double t = 0.15 * k;
    common::NavState s = SyntheticMotion::state(t);
    s.p_world_imu += Eigen::Vector3d(0.02, -0.03, 0.01) * (k % 3);
    s.v_world += Eigen::Vector3d(0.05, 0.0, -0.03);
    states.push_back(s);
    frames.push_back(w.frame(t, 2, false));
    if (k > 0) pre.push_back(w.preintegrate(0.15 * (k - 1), t, common::ImuBias{}));
  }
  const VioResult r = vio.initialize_window(states, frames, pre);
  ASSERT_FALSE(r.failed) << r.reason;
  EXPECT_EQ(vio.size(), 10);
  EXPECT_GT(r.features_used_per_camera[0], 20);
  EXPECT_GT(r.features_used_per_camera[1], 20);
  // Positions relative to the first state (the prior holds it where it was put).
  const double t_end = 1.35;
  EXPECT_LT(position_error(r.state, t_end), 5e-3);
  EXPECT_LT(rotation_error(r.state, t_end), 1e-3);
  EXPECT_LT((r.state.v_world - SyntheticMotion::v(t_end)).norm(), 0.01);
  for (int k = 1; k <= 20; ++k) {
    const double t = t_end + 0.05 * k;
    const VioResult next = vio.add_frame(
        w.frame(t, 2, false), w.preintegrate(common::to_seconds(vio.last_keyframe_stamp()), t, vio.last_keyframe_bias()));
    ASSERT_FALSE(next.failed) << next.reason;
    EXPECT_LT(position_error(next.state, t), 5e-3) << t;
  }
  EXPECT_THROW(vio.initialize_window(states, frames, {}), std::invalid_argument);
}

}  // namespace
}  // namespace emvlio::backend
