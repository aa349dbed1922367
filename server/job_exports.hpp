#pragma once
// The exports of a completed job, written from its final snapshot into the job directory
// (each atomically; files the runner already wrote are kept: the estimator's runner writes
// trajectory.tum/.kitti with every pose and map.pcd with every map point, runner/):
//   trajectory.tum, trajectory.kitti  the snapshot's poses, for runners that wrote none
//   map.glb, map.ply, map.obj (+ map.mtl)   the snapshot's map sample via render::export_scene
//                                     (write_mesh_exports, server/snapshot_scene.hpp)
#include <string>

#include "estimator/odometry/odometry_snapshot.hpp"

namespace emvlio::server {

void write_trajectory_exports(const odometry::OdometrySnapshot& snapshot, const std::string& dir);

}  // namespace emvlio::server
