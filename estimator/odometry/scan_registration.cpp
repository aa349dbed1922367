#include "estimator/odometry/scan_registration.hpp"

#include "estimator/lidar/lidar_frontend.hpp"
#include "estimator/registration/keyframe_map.hpp"

namespace emvlio::odometry {

ScanRegistration register_scans(const common::LidarScan& target, const common::LidarScan& source,
                                const common::RigParams& rig, const EstimatorParams& params,
                                const Eigen::Isometry3d& guess) {
  lidar::LidarFrontend frontend(rig.lidar, params.lidar);
  lidar::FeatureCloud target_features, source_features;
  frontend.process(target, {}, target_features);  // features in the IMU frame
  frontend.process(source, {}, source_features);

  // The target's IMU frame is the map's world frame.
  registration::KeyframeMap map(params.lio.map_structure, params.map, params.lio.keyframes);
  const Eigen::Isometry3d identity = Eigen::Isometry3d::Identity();
  map.prepare(identity);  // ikd_tree: centres the local-map cube before the insert
  map.add_if_keyframe(0, identity, target_features.edges, target_features.planar);
  map.prepare(identity);  // kd_tree: builds the maps from the keyframe just stored

  const Eigen::Isometry3d& T_imu_lidar = rig.lidar.T_imu_lidar;
  registration::ScanMatcher matcher(params.lio.scan_match, params.lio.nns_skip);
  ScanRegistration r;
  r.match = matcher.match(source_features.edges, source_features.planar, &map.edge_map(),
                          &map.planar_map(), T_imu_lidar * guess * T_imu_lidar.inverse());
  r.T_target_source = T_imu_lidar.inverse() * r.match.T_world_imu * T_imu_lidar;
  r.target_edges = target_features.edges.size();
  r.target_planar = target_features.planar.size();
  r.source_edges = source_features.edges.size();
  r.source_planar = source_features.planar.size();
  return r;
}

}  // namespace emvlio::odometry
