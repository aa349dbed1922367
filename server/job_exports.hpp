#pragma once
// The exports of a completed job, written from its final snapshot into the job directory
// (each atomically; files the runner already wrote are kept: the estimator's runner writes
// trajectory.tum/.kitti with every pose and map.pcd with every map point, runner/):
//   trajectory.tum, trajectory.kitti  the snapshot's poses, for runners that wrote none
//   groundtruth_xy.json               x-y of groundtruth.tum for the status page's plot
//   map.glb, map.ply, map.obj (+ map.mtl)   the snapshot's map sample via render::export_scene
//                                     (write_mesh_exports, server/snapshot_scene.hpp)
#include <string>
#include <vector>

#include "estimator/odometry/odometry_snapshot.hpp"

namespace emvlio::server {

void write_trajectory_exports(const odometry::OdometrySnapshot& snapshot, const std::string& dir);

// [[x, y], ...] of the poses, decimated to at most max_points (the last pose always kept).
std::string xy_polyline_json(const std::vector<common::StampedPose>& poses, std::size_t max_points);
// The ground truth of the job in dir as xy_polyline_json, "[]" without one (cached file or
// groundtruth.tum, which a runner writes at the start so live plots get the overlay).
std::string groundtruth_xy_json(const std::string& dir);

}  // namespace emvlio::server
