#pragma once
// Deskew (motion compensation): every point of a scan moved from the LiDAR frame at its own
// time to the LiDAR frame at the scan end, using IMU-propagated poses T_world_imu(t).
//
//   p_end = (T_world_imu(t_end) T_imu_lidar)^-1 T_world_imu(t_i) T_imu_lidar p_i
//
// Poses are evaluated once per time bin (DeskewParams::time_resolution_ns) and cached in a
// buffer reused across scans, so a 128 x 1024 scan costs ~1000 pose look-ups, not 131k.
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/common/measurements.hpp"
#include "estimator/common/nav_state.hpp"
#include "estimator/common/pose_table.hpp"
#include "estimator/common/time.hpp"
#include "estimator/lidar/lidar_params.hpp"

namespace emvlio::lidar {

// T_world_imu at an absolute time [ns].
using PoseFunction = std::function<Eigen::Isometry3d(common::Timestamp)>;

class Deskewer {
 public:
  explicit Deskewer(DeskewParams params = {}) : params_(params) {}

  // Writes the deskewed scan to `out` (which may be `in`): same points, same order and fields,
  // coordinates in the LiDAR frame at the scan end (stamp + end_offset_ns()). When deskew is
  // disabled the points are copied unchanged.
  void apply(const common::LidarScan& in, const PoseFunction& T_world_imu,
             const Eigen::Isometry3d& T_imu_lidar, common::LidarScan& out);

  // The scan end time of `scan` [ns].
  static common::Timestamp scan_end(const common::LidarScan& scan) {
    return scan.stamp + scan.end_offset_ns();
  }

 private:
  struct BinTransform {
    Eigen::Matrix3f R;
    Eigen::Vector3f t;
  };

  DeskewParams params_;
  std::vector<BinTransform> bins_;
  std::vector<unsigned char> bin_ready_;
};

}  // namespace emvlio::lidar
