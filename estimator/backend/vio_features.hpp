#pragma once
// The feature tracks of the sliding-window VIO (no Ceres): which window states saw which
// feature, its anchor (first observation in the window) and inverse depth there, and the
// geometry that initializes and re-anchors it.
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace emvlio::backend {

struct TrackObservation {
  std::int64_t node = 0;  // the window state's serial number
  Eigen::Vector3d bearing = Eigen::Vector3d::UnitZ();
  double depth_m = 0.0;   // LiDAR depth along the bearing; 0 = none
};

struct FeatureTrack {
  std::uint64_t id = 0;
  std::uint32_t camera = 0;
  std::vector<TrackObservation> observations;  // window order; [0] is the anchor
  double inverse_depth = 0.0;                  // along observations[0].bearing; valid when estimated
  bool estimated = false;
  bool depth_guessed = false;  // neither LiDAR nor triangulation gave it: init_depth_m, weakly held
  const TrackObservation& anchor() const { return observations.front(); }
  const TrackObservation* at(std::int64_t node) const;
};

// Triangulation by the midpoint method over every observation: the point minimizing the sum
// of squared distances to the rays (camera centres c_k, unit world directions d_k):
//   sum_k (I - d_k d_k^T) (X - c_k) = 0.
// Empty when fewer than two rays, the system is singular, or the widest angle between two
// rays is below min_angle_rad (too little parallax to trust the depth).
std::optional<Eigen::Vector3d> triangulate_midpoint(const std::vector<Eigen::Vector3d>& centres,
                                                    const std::vector<Eigen::Vector3d>& directions,
                                                    double min_angle_rad);

// The inverse distance along `bearing` (camera frame, unit) of a world point seen from
// T_world_cam; empty when the point is behind the camera or beyond the depth bounds.
std::optional<double> inverse_depth_of(const Eigen::Vector3d& point_world, const Eigen::Isometry3d& T_world_cam,
                                       const Eigen::Vector3d& bearing, double min_depth_m, double max_depth_m);

// The tracks by id (ordered: iteration order, and so the solve, never depends on hashing).
class FeatureBook {
 public:
  void add(std::uint64_t id, std::uint32_t camera, const TrackObservation& obs);
  // Removes the state's observations; tracks left without any are erased.
  void remove_node(std::int64_t node);
  void erase(std::uint64_t id) { tracks_.erase(id); }
  void clear() { tracks_.clear(); }
  std::map<std::uint64_t, FeatureTrack>& tracks() { return tracks_; }
  const std::map<std::uint64_t, FeatureTrack>& tracks() const { return tracks_; }
  std::size_t size() const { return tracks_.size(); }

 private:
  std::map<std::uint64_t, FeatureTrack> tracks_;
};

}  // namespace emvlio::backend
