// The keyframe rule over all cameras together, against hand-built bearings: a blind or slow
// camera neither decides alone nor vetoes (the public code let cam0 decide), rotation alone is
// no parallax, and the counts and means are the ones the definition gives.
#include "estimator/backend/keyframe_policy.hpp"

#include <gtest/gtest.h>

#include "estimator/common/lie.hpp"

namespace emvlio::backend {
namespace {

// n features whose bearings moved by `shift_px` (at focal 400 px) between then and now, after
// the camera rotated by R_now_then.
CameraParallaxInput camera(int n, double shift_px, const Eigen::Matrix3d& R_now_then = Eigen::Matrix3d::Identity()) {
  CameraParallaxInput c;
  c.focal_px = 400.0;
  c.R_now_then = R_now_then;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d then = Eigen::Vector3d(0.01 * i - 0.2, 0.005 * i, 1.0).normalized();
    // About an axis perpendicular to the bearing: the angle between then and moved is shift/f.
    const Eigen::Vector3d axis = then.cross(Eigen::Vector3d::UnitY()).normalized();
    const Eigen::Vector3d moved = common::so3_exp(axis * (shift_px / 400.0)) * then;
    c.bearings_then.push_back(then);
    c.bearings_now.push_back(R_now_then * moved);
  }
  return c;
}

TEST(KeyframePolicy, TheMeanParallaxIsOverEveryFeatureOfEveryCamera) {
  KeyframeParams p;
  // cam0: 30 features barely moving; cam1: 90 features with 14 px: the mean (0.5*30 + 14*90)/120 = 10.6 px.
  const KeyframeDecision d = decide_keyframe({camera(30, 0.5), camera(90, 14.0)}, 0.1, p);
  EXPECT_EQ(d.tracked, 120);
  EXPECT_NEAR(d.mean_parallax_px, (0.5 * 30 + 14.0 * 90) / 120.0, 1e-9);
  EXPECT_TRUE(d.keyframe);
  EXPECT_EQ(d.reason, "parallax");
  // The other way round the mean is below the bar: cam0 alone (14 px) must not decide it.
  const KeyframeDecision low = decide_keyframe({camera(30, 14.0), camera(90, 0.5)}, 0.1, p);
  EXPECT_NEAR(low.mean_parallax_px, (14.0 * 30 + 0.5 * 90) / 120.0, 1e-9);
  EXPECT_FALSE(low.keyframe);
  EXPECT_EQ(low.reason, "");
}

TEST(KeyframePolicy, ABlindCameraOnlyLowersTheCount) {
  KeyframeParams p;
  const KeyframeDecision blind_first = decide_keyframe({camera(0, 0.0), camera(40, 2.0), camera(40, 2.0)}, 0.1, p);
  EXPECT_EQ(blind_first.tracked, 80);
  EXPECT_FALSE(blind_first.keyframe) << "a blind cam0 must not force a keyframe while the others track";
  const KeyframeDecision few = decide_keyframe({camera(0, 0.0), camera(12, 2.0), camera(5, 2.0)}, 0.1, p);
  EXPECT_EQ(few.tracked, 17);
  EXPECT_TRUE(few.keyframe);
  EXPECT_EQ(few.reason, "few_tracks");
}

TEST(KeyframePolicy, RotationAloneIsNoParallaxAndTheIntervalIsBounded) {
  KeyframeParams p;
  const Eigen::Matrix3d turn = common::so3_exp(Eigen::Vector3d(0.05, 0.2, -0.1));  // ~13 degrees
  const KeyframeDecision d = decide_keyframe({camera(60, 1.0, turn)}, 0.1, p);
  EXPECT_NEAR(d.mean_parallax_px, 1.0, 1e-6);
  EXPECT_FALSE(d.keyframe);
  const KeyframeDecision late = decide_keyframe({camera(60, 1.0, turn)}, 1.2, p);
  EXPECT_TRUE(late.keyframe);
  EXPECT_EQ(late.reason, "interval");
}

TEST(KeyframePolicy, RejectsInconsistentInput) {
  CameraParallaxInput c = camera(3, 1.0);
  c.bearings_now.pop_back();
  EXPECT_THROW(decide_keyframe({c}, 0.0, KeyframeParams{}), std::invalid_argument);
  CameraParallaxInput f = camera(3, 1.0);
  f.focal_px = 0.0;
  EXPECT_THROW(decide_keyframe({f}, 0.0, KeyframeParams{}), std::invalid_argument);
}

}  // namespace
}  // namespace emvlio::backend
