#pragma once
// LOAM features (Zhang & Singh 2014, as LIO-SAM's featureExtraction): along each ring of the
// kept range-image pixels, the curvature of point i is
//   c_i = ( sum_{j=-5..5, j!=0} r_{i+j} - 10 r_i )^2,
// points next to occlusions (a depth jump > occlusion_depth_m between neighbouring columns) and
// on surfaces parallel to the beam (|dr| > parallel_beam_ratio * r to both sides) are never
// picked; per sector (sectors per ring) the up to max_edges_per_sector sharpest points above
// edge_threshold become edges, and every other point is planar. "all_planar" mode makes every
// kept point planar. Both clouds are voxel-downsampled and returned in the body (IMU) frame.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "estimator/lidar/lidar_params.hpp"
#include "estimator/lidar/noise_removal.hpp"
#include "estimator/common/point.hpp"
#include "estimator/lidar/range_image.hpp"
#include "estimator/lidar/voxel_filter.hpp"

namespace emvlio::lidar {

using common::Point;
using common::PointVector;

struct FeatureCloud {
  PointVector edges;   // IMU frame
  PointVector planar;  // IMU frame
  void clear() {
    edges.clear();
    planar.clear();
  }
};

class FeatureExtractor {
 public:
  explicit FeatureExtractor(FeatureParams params = {}) : params_(params) {}

  // Features of the kept pixels of `image`, moved to the IMU frame with T_imu_lidar (the
  // rig's T_imu_lidar). `out` is cleared first; its capacity is reused.
  void extract(const RangeImage& image, const NoiseRemoval& kept,
               const Eigen::Isometry3d& T_imu_lidar, FeatureCloud& out);

  // Before downsampling, of the last extract() (for stats and tests).
  std::size_t edge_candidates() const { return edges_raw_.size(); }
  std::size_t planar_candidates() const { return planar_raw_.size(); }
  // The planar voxel leaf the last extract() used (planar_leaf_m, or a halving of it).
  double planar_leaf_used() const { return planar_leaf_used_; }
  // Displaced points (RangeImage::displaced) the last extract() added to the planar candidates:
  // the last displaced_kept() of planar_candidate_points().
  std::size_t displaced_kept() const { return displaced_kept_; }
  const PointVector& planar_candidate_points() const { return planar_raw_; }

 private:
  void gather(const RangeImage& image, const NoiseRemoval& kept);
  void compute_curvature();
  bool window_is_contiguous(std::size_t i) const;
  void mark_unreliable();
  void select_in_ring(std::size_t begin, std::size_t end);
  void mark_neighbours(std::size_t i);
  void downsample_planar(FeatureCloud& out);
  void keep_displaced(const RangeImage& image, const Eigen::Matrix3f& R, const Eigen::Vector3f& t);

  FeatureParams params_;
  // The kept pixels ring by ring (columns ascending), with per-ring [begin, end).
  PointVector points_;
  std::vector<float> range_;
  std::vector<int> column_;
  std::vector<std::int32_t> point_of_pixel_;  // index into points_, -1: not kept
  std::vector<std::size_t> ring_begin_, ring_end_;
  std::vector<float> curvature_;
  std::vector<unsigned char> picked_;
  std::vector<signed char> label_;  // 1 edge, 0 planar
  std::vector<std::uint32_t> order_;
  PointVector edges_raw_, planar_raw_;
  VoxelFilter voxel_;
  double planar_leaf_used_ = 0.0;
  std::size_t displaced_kept_ = 0;
};

}  // namespace emvlio::lidar
