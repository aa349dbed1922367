#pragma once
// The bundle adjustment of the VIO's visual structure from motion (issue #14, deliver 3):
// the camera poses of one camera over a few frames and the inverse depths of the points they
// share, refined on the bearing error of every observation (ReprojectionFactor with an
// identity extrinsic: the poses are the camera's own). The gauge: one frame stays fixed and
// the distance from it to a second frame is held, since a single camera cannot see scale.
// Ceres stays in sfm_bundle_adjustment.cpp.
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace emvlio::backend {

struct SfmTrack {
  int anchor = 0;                                     // frame of the first observation
  Eigen::Vector3d anchor_bearing = Eigen::Vector3d::UnitZ();
  double inverse_depth = 0.0;                         // along anchor_bearing; > 0
  std::vector<std::pair<int, Eigen::Vector3d>> seen;  // the other frames and their bearings
};

struct SfmBundleParams {
  int max_iterations = 20;
  double focal_px = 460.0;   // scales the bearing error to pixels
  double huber_px = 1.5;
};

// T_ref_cam[k] (in/out): the camera's pose at frame k in the reference frame. Tracks with a
// non-positive inverse depth or no other observation are left out. False when the solve
// failed (a non-finite result); poses and depths are then unchanged.
bool bundle_adjust(std::vector<Eigen::Isometry3d>& T_ref_cam, std::vector<SfmTrack>& tracks, int fixed_frame,
                   int scale_frame, const SfmBundleParams& params);

}  // namespace emvlio::backend
