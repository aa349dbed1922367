#pragma once
// Two-view geometry on unit bearings for the VIO's visual structure from motion (issue #14,
// deliver 3; VINS-Mono's initial SfM): the five-point relative pose with RANSAC (Nister 2004,
// through OpenCV's findEssentialMat and recoverPose) and a pose from known points (PnP with
// RANSAC). Bearings are unit rays in one camera's frame, from that camera model's unproject,
// so any lens works as long as the rays point forward (z > 0.1: a fisheye's side rays are
// left out, the normalized image plane does not hold them). Deterministic: OpenCV's RANSAC
// draws from a fixed seed. OpenCV stays in two_view.cpp.
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace emvlio::vision {

struct TwoViewParams {
  double threshold_rad = 1.5 / 460.0;  // RANSAC inlier distance on the normalized plane
  int min_inliers = 20;
  double confidence = 0.999;
};

// The motion between two views of one camera: X_b = R_b_a X_a + t_b_a, |t_b_a| = 1 (the
// scale is unobservable), with the correspondences that agree with it.
struct RelativePose {
  Eigen::Matrix3d R_b_a = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_b_a = Eigen::Vector3d::UnitZ();
  std::vector<bool> inliers;  // per input pair; false also for pairs not facing forward
  int inlier_count = 0;
};

// bearings_a[k] and bearings_b[k] see the same point. Empty with fewer than min_inliers
// inliers (after the cheirality check) or when the essential matrix cannot be found.
std::optional<RelativePose> relative_pose_five_point(const std::vector<Eigen::Vector3d>& bearings_a,
                                                      const std::vector<Eigen::Vector3d>& bearings_b,
                                                      const TwoViewParams& params);

// The camera pose T_cam_ref from points in the reference frame and their bearings in the
// camera: PnP with RANSAC (EPnP hypotheses), refined on the inliers. Empty with fewer than
// min_inliers inliers.
std::optional<Eigen::Isometry3d> pose_from_points(const std::vector<Eigen::Vector3d>& points_ref,
                                                  const std::vector<Eigen::Vector3d>& bearings,
                                                  const TwoViewParams& params);

}  // namespace emvlio::vision
