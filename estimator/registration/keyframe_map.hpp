#pragma once
// Keyframes and the local map that scan matching searches (two maps: edges and planar points).
//
// Keyframe selection (LIO-SAM saveFrame): a scan becomes a keyframe when it moved distance_m or
// turned angle_rad from the last keyframe. At most max_keyframes are kept (the oldest are
// dropped), with their clouds in the IMU frame when the map structure rebuilds from them.
//
// map_structure kd_tree (LIO-SAM, methods A-C): before every scan the maps are rebuilt from the
// keyframes within surrounding_radius_m of the pose guess, transformed to the world frame
// ("keyframe extraction"). map_structure ikd_tree (method D): a new keyframe's points are
// inserted into incremental maps once; a FAST-LIO2 local-map cube (map::LocalMap) box-deletes
// what the sensor leaves behind, so nothing is rebuilt per scan.
#include <deque>
#include <functional>
#include <memory>

#include <Eigen/Geometry>

#include "estimator/common/time.hpp"
#include "estimator/map/local_map.hpp"
#include "estimator/map/map_params.hpp"
#include "estimator/map/nearest_neighbor_map.hpp"
#include "estimator/registration/scan_match_params.hpp"

namespace emvlio::registration {

class KeyframeSelector {
 public:
  explicit KeyframeSelector(KeyframeParams params = {}) : params_(params) {}
  // True for the first pose and whenever T moved or turned enough since the last accept().
  bool is_keyframe(const Eigen::Isometry3d& T_world_imu) const;
  void accept(const Eigen::Isometry3d& T_world_imu);
  void reset() { has_last_ = false; }

 private:
  KeyframeParams params_;
  Eigen::Isometry3d last_ = Eigen::Isometry3d::Identity();
  bool has_last_ = false;
};

struct Keyframe {
  common::Timestamp stamp = 0;
  Eigen::Isometry3d T_world_imu = Eigen::Isometry3d::Identity();
  common::PointVector edges;   // IMU frame
  common::PointVector planar;  // IMU frame
};

// How the maps that scan matching searches follow the keyframes: one interface, two
// structures (keyframe_map.cpp): rebuilt from nearby keyframes before every scan (kd_tree) or
// fed each keyframe once and trimmed to a local cube (ikd_tree).
class ScanMatchMaps {
 public:
  virtual ~ScanMatchMaps() = default;
  // Before matching a scan at T_guess; returns the time taken [ms].
  virtual double prepare(const Eigen::Isometry3d& T_guess, const std::deque<Keyframe>& keyframes) = 0;
  // A new keyframe (already stored in `keyframes`).
  virtual void add(const Keyframe& keyframe) = 0;
  // Every map point in the world frame (map.pcd), thinned to the map's voxels.
  virtual common::PointVector all_points(const std::deque<Keyframe>& keyframes) const = 0;
  virtual const map::NearestNeighborMap& edge_map() const = 0;
  virtual const map::NearestNeighborMap& planar_map() const = 0;
  // Keyframes used by the last prepare() (kd_tree), 0 otherwise.
  virtual std::size_t keyframes_in_local_map() const { return 0; }
  // Whether prepare() and all_points() read the keyframes' clouds (kd_tree); if not, only
  // the keyframes' poses are kept.
  virtual bool reads_keyframe_clouds() const = 0;
};

class KeyframeMap {
 public:
  // Makes one map per feature kind: planar with map.voxel_size_m, edges with edge_leaf_m.
  using MapFactory =
      std::function<std::unique_ptr<map::NearestNeighborMap>(double voxel_size_m)>;

  // With the map module's structures (map::make_nearest_neighbor_map).
  KeyframeMap(map::MapStructure structure, const map::MapParams& map_params,
              KeyframeParams params);
  // With any map implementation (tests).
  KeyframeMap(map::MapStructure structure, const map::MapParams& map_params,
              KeyframeParams params, const MapFactory& factory);

  // Before matching a scan at T_guess. kd_tree: rebuilds both maps from the keyframes near
  // T_guess; ikd_tree: moves the local-map cubes. Returns the time taken [ms].
  double prepare(const Eigen::Isometry3d& T_guess) { return maps_->prepare(T_guess, keyframes_); }

  // After matching: stores the scan as a keyframe when the selector says so (always for the
  // first); ikd_tree also inserts its points. Returns true when it became a keyframe.
  bool add_if_keyframe(common::Timestamp stamp, const Eigen::Isometry3d& T_world_imu,
                       const common::PointVector& edges, const common::PointVector& planar);

  const map::NearestNeighborMap& edge_map() const { return maps_->edge_map(); }
  const map::NearestNeighborMap& planar_map() const { return maps_->planar_map(); }
  const std::deque<Keyframe>& keyframes() const { return keyframes_; }
  // Every map point in the world frame, thinned to the map voxel (map.pcd).
  common::PointVector all_points() const { return maps_->all_points(keyframes_); }
  // Keyframes used by the last kd_tree prepare().
  std::size_t keyframes_in_local_map() const { return maps_->keyframes_in_local_map(); }

 private:
  KeyframeParams params_;
  KeyframeSelector selector_;
  std::deque<Keyframe> keyframes_;
  std::unique_ptr<ScanMatchMaps> maps_;
};

}  // namespace emvlio::registration
