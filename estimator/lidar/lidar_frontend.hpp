#pragma once
// The LiDAR front end of the LIO, one call per scan:
//   deskew -> range image -> ground + noise removal -> LOAM features (+ voxel downsampling).
// Owns every buffer, so steady-state scans allocate nothing new.
#include <Eigen/Geometry>

#include "estimator/common/measurements.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/lidar/deskew.hpp"
#include "estimator/lidar/feature_extractor.hpp"
#include "estimator/lidar/lidar_params.hpp"
#include "estimator/lidar/noise_removal.hpp"
#include "estimator/lidar/range_image.hpp"

namespace emvlio::lidar {

struct FrontendTimings {  // [ms]
  double deskew_ms = 0.0;
  double range_image_ms = 0.0;
  double noise_removal_ms = 0.0;  // ground marking and clustering
  double features_ms = 0.0;
  double features_cpu_ms = 0.0;  // CPU time of the calling thread in feature extraction
  double total_ms() const { return deskew_ms + range_image_ms + noise_removal_ms + features_ms; }
};

struct FrontendResult {
  common::Timestamp scan_end = 0;   // the time the feature clouds live at
  std::size_t input_points = 0;
  std::size_t projected_points = 0;  // valid range-image pixels (before noise removal)
  NoiseRemovalStats noise;           // kept = points after noise removal
  std::size_t edge_points = 0;       // after downsampling
  std::size_t planar_points = 0;
  FrontendTimings timings;
};

class LidarFrontend {
 public:
  LidarFrontend(const common::LidarParams& rig_lidar, const LidarFrontendParams& params);

  // Processes one scan. `T_world_imu` gives IMU-propagated poses over the scan (may be empty:
  // then no deskew). Features are written to `out` in the IMU frame at the scan end.
  FrontendResult process(const common::LidarScan& scan, const PoseFunction& T_world_imu,
                         FeatureCloud& out);

  // The deskewed scan of the last process() (LiDAR frame at the scan end).
  const common::LidarScan& deskewed() const { return deskewed_; }

 private:
  Eigen::Isometry3d T_imu_lidar_;
  Deskewer deskewer_;
  RangeImage image_;
  NoiseRemoval noise_;
  FeatureExtractor features_;
  common::LidarScan deskewed_;
};

}  // namespace emvlio::lidar
