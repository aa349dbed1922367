#pragma once
// Two scans aligned with the LIO's own front end and scan matcher, outside any run (issue
// #16; what users ask KISS-ICP or small_gicp for): the target scan becomes the map exactly as
// the LIO's first scan does (range image, noise removal, features, the map's voxels), the
// source scan's features are matched to it from a guess. No IMU: no deskew. The result is in
// the LiDAR frames: T_target_source maps source-scan points into the target scan's frame.
#include <Eigen/Geometry>

#include "estimator/common/measurements.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/odometry/estimator_params.hpp"
#include "estimator/registration/scan_matcher.hpp"

namespace emvlio::odometry {

struct ScanRegistration {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();  // LiDAR frames
  registration::ScanMatchResult match;  // in the IMU frames of the rig
  std::size_t target_edges = 0, target_planar = 0;  // features after downsampling
  std::size_t source_edges = 0, source_planar = 0;
};

// `guess` is T_target_source in the LiDAR frames (identity for consecutive scans).
ScanRegistration register_scans(const common::LidarScan& target, const common::LidarScan& source,
                                const common::RigParams& rig, const EstimatorParams& params,
                                const Eigen::Isometry3d& guess = Eigen::Isometry3d::Identity());

}  // namespace emvlio::odometry
