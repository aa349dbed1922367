#pragma once
// Which frame sets become keyframes of the multi-camera window (issue #14, deliver 2):
// VINS-Mono's rule (enough parallax since the last keyframe, or too few features still tracked
// from it) taken over *all* cameras together. The public EMV-LIO code evaluated it camera by
// camera and returned at the first camera's answer, so cam0 alone decided; here every tracked
// feature of every camera counts once, and a blind camera only lowers the count.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/common/params.hpp"

namespace emvlio::backend {

struct KeyframeParams {
  // Mean parallax since the last keyframe [px at each camera's focal length]; VINS-Mono's
  // MIN_PARALLAX is 10 px at its virtual focal length of 460 px.
  double min_parallax_px = 10.0;
  // Fewer features (all cameras) tracked since the last keyframe: a keyframe, before the
  // window loses its constraints.
  int min_tracked = 20;
  // A keyframe at least this often [s], which bounds the IMU preintegration between two.
  double max_interval_s = 1.0;

  template <class V>
  void visit(V& v) {
    v.field("min_parallax_px", min_parallax_px, common::Limits<double>{0.0, 1000.0});
    v.field("min_tracked", min_tracked, common::Limits<int>{0, 100000});
    v.field("max_interval_s", max_interval_s, common::Limits<double>{0.01, 60.0});
  }
};

// One camera's features tracked since the last keyframe: unit bearings then and now.
struct CameraParallaxInput {
  double focal_px = 0.0;
  // The camera's rotation from the last keyframe to now (camera now <- camera then), from the
  // IMU; identity when unknown. Rotation alone makes no parallax, so it is taken out.
  Eigen::Matrix3d R_now_then = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> bearings_then, bearings_now;  // same length, same order
};

struct KeyframeDecision {
  bool keyframe = false;
  std::string reason;           // "parallax", "few_tracks", "interval" or "" (not one)
  double mean_parallax_px = 0.0;
  int tracked = 0;              // over all cameras
};

// Throws std::invalid_argument when a camera's bearing lists differ in length or its focal
// length is not positive while it has features.
KeyframeDecision decide_keyframe(const std::vector<CameraParallaxInput>& cameras, double seconds_since_keyframe,
                                 const KeyframeParams& params);

}  // namespace emvlio::backend
