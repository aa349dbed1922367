#include "estimator/backend/keyframe_policy.hpp"

#include <cmath>
#include <stdexcept>

namespace emvlio::backend {

namespace {
// The angle between two unit vectors, robust near 0 (atan2 of |a x b| and a . b).
double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }
}  // namespace

KeyframeDecision decide_keyframe(const std::vector<CameraParallaxInput>& cameras, double seconds_since_keyframe,
                                 const KeyframeParams& params) {
  KeyframeDecision d;
  double sum_px = 0.0;
  for (const auto& cam : cameras) {
    if (cam.bearings_then.size() != cam.bearings_now.size())
      throw std::invalid_argument("decide_keyframe: bearing lists of a camera differ in length");
    if (cam.bearings_now.empty()) continue;  // a blind camera: nothing to count
    if (!(cam.focal_px > 0.0)) throw std::invalid_argument("decide_keyframe: focal length must be > 0");
    for (std::size_t i = 0; i < cam.bearings_now.size(); ++i)
      sum_px += cam.focal_px * angle(cam.R_now_then * cam.bearings_then[i].normalized(), cam.bearings_now[i].normalized());
    d.tracked += static_cast<int>(cam.bearings_now.size());
  }
  d.mean_parallax_px = d.tracked > 0 ? sum_px / d.tracked : 0.0;
  if (d.tracked < params.min_tracked) d.reason = "few_tracks";
  else if (d.mean_parallax_px >= params.min_parallax_px) d.reason = "parallax";
  else if (seconds_since_keyframe >= params.max_interval_s) d.reason = "interval";
  d.keyframe = !d.reason.empty();
  return d;
}

}  // namespace emvlio::backend
