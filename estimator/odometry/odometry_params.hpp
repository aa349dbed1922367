#pragma once
// Tuning of the LIO orchestration: initialization, health and the snapshot.
#include "estimator/common/params.hpp"

namespace emvlio::odometry {

struct HealthParams {
  // A scan whose match is not ok (too few correspondences) is "degraded": its pose comes from
  // the IMU prediction and it is not added to the map. This many in a row re-initialize.
  int max_consecutive_bad_scans = 5;
  // A match that moves the IMU prediction farther than this is distrusted (degraded) [m, rad].
  double max_correction_m = 2.0;
  double max_correction_rad = 0.5;
  // The estimator gives up (health failed, later scans are not processed) when it must
  // re-initialize again after this many re-initializations without one trusted scan between.
  int max_reinitializations_without_recovery = 3;
  // No scan for this long while the VIO tracks is a LiDAR outage (issue #21): the VIO's poses,
  // moved into the LIO's world, continue the trajectory, health is degraded, and the first
  // scan after it starts the LIO from the VIO's state [s].
  double lidar_outage_s = 0.3;

  template <class V>
  void visit(V& v) {
    v.field("lidar_outage_s", lidar_outage_s, common::Limits<double>{0.01, 3600.0});
    v.field("max_consecutive_bad_scans", max_consecutive_bad_scans, common::Limits<int>{1, 100000});
    v.field("max_correction_m", max_correction_m, common::Limits<double>{0.01, 1000.0});
    v.field("max_correction_rad", max_correction_rad, common::Limits<double>{0.001, 3.15});
    v.field("max_reinitializations_without_recovery", max_reinitializations_without_recovery,
            common::Limits<int>{0, 1000000});
  }
};

// What the snapshots carry, bounded so that building one costs the same after an hour as
// after a minute: a voxel sample of everything mapped (first point per voxel; the voxel
// doubles whenever the sample would exceed max_map_points) and an evenly decimated
// trajectory of at most max_trajectory_poses (plus the newest); the keyframe poses the same.
struct SnapshotParams {
  int max_map_points = 200000;
  double map_voxel_m = 0.2;
  bool keep_trajectory = true;
  int max_trajectory_poses = 4096;

  template <class V>
  void visit(V& v) {
    v.field("max_map_points", max_map_points, common::Limits<int>{0, 100000000});
    v.field("map_voxel_m", map_voxel_m, common::Limits<double>{0.001, 100.0});
    v.field("keep_trajectory", keep_trajectory);
    v.field("max_trajectory_poses", max_trajectory_poses, common::Limits<int>{2, 10000000});
  }
};

}  // namespace emvlio::odometry
