#pragma once
// LiDAR depth for visual features (after LVI-SAM's depth registration, in our words): the
// recent deskewed LiDAR points, in the world frame, are seen from a camera; a feature takes its
// depth from its three nearest points on the bearing sphere, as the intersection of the
// feature's ray with the plane through them. Plain data in (the odometry hands in the window),
// so vision needs nothing of lidar or map. Maths: estimator/vision/README.md.
#include <cstddef>
#include <deque>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/common/params.hpp"
#include "estimator/vision/camera_model.hpp"
#include "estimator/vision/feature.hpp"

namespace emvlio::vision {

struct DepthAssociationParams {
  bool enabled = true;
  int window_scans = 3;            // the newest scans kept
  int max_window_points = 150000;  // over all kept scans (each scan is thinned to its share)
  double cell_px = 4.0;            // z-buffer cell: only the nearest point of a cell is seen
  double max_neighbour_angle_rad = 0.026179938779914945;  // 1.5 deg: a neighbour's angle to the ray
  double max_range_spread_m = 2.0;       // the three neighbours' ranges must agree to this
  double min_depth_m = 0.5;              // nearer depths are rejected (LiDAR's own body, noise)
  double max_depth_m = 100.0;
  // Cosine of the steepest angle between the plane normal and the ray that still intersects
  // cleanly (a plane seen edge-on gives no depth).
  double min_incidence_cos = 0.1;

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled);
    v.field("window_scans", window_scans, common::Limits<int>{1, 100});
    v.field("max_window_points", max_window_points, common::Limits<int>{3, 10000000});
    v.field("cell_px", cell_px, common::Limits<double>{0.5, 100.0});
    v.degrees("max_neighbour_angle_deg", max_neighbour_angle_rad, common::Limits<double>{0.01, 20.0});
    v.field("max_range_spread_m", max_range_spread_m, common::Limits<double>{0.01, 100.0});
    v.field("min_depth_m", min_depth_m, common::Limits<double>{0.0, 100.0});
    v.field("max_depth_m", max_depth_m, common::Limits<double>{0.1, 10000.0});
    v.field("min_incidence_cos", min_incidence_cos, common::kUnitInterval);
    v.require(min_depth_m < max_depth_m, "min_depth_m", "must be below max_depth_m");
  }
};

// The bounded window of recent LiDAR points in the world frame.
class LidarPointWindow {
 public:
  explicit LidarPointWindow(const DepthAssociationParams& params) : params_(params) {}
  // Adds one scan's points (world frame), thinned evenly to this scan's share of the budget;
  // the oldest scan leaves when the window is full.
  void add(const std::vector<Eigen::Vector3f>& world_points);
  std::size_t size() const;
  bool empty() const { return scans_.empty(); }
  template <class F>
  void for_each(F&& f) const {
    for (const auto& scan : scans_)
      for (const auto& p : scan) f(p);
  }

 private:
  DepthAssociationParams params_;
  std::deque<std::vector<Eigen::Vector3f>> scans_;
};

// Depth of one ray from three camera-frame points, or 0 when they do not give one.
double plane_depth(const Eigen::Vector3d& bearing, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   const Eigen::Vector3d& c, const DepthAssociationParams& params);

// Sets depth_m of every feature that gets one (others: 0); returns how many did. The camera
// sits at T_world_cam; points behind it, outside the image or occluded within a cell are not
// used.
std::size_t associate_depth(const LidarPointWindow& window, const CameraModel& camera,
                            const Eigen::Isometry3d& T_world_cam,
                            const DepthAssociationParams& params, std::vector<Feature>& features);

}  // namespace emvlio::vision
