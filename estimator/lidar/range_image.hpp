#pragma once
// Range image: rows = rings (row 0 = lowest beam), columns = azimuth bins of 2 pi / columns.
// The row of a point is its ring field (flipped per scan when ring 0 is the top beam, as on
// Ouster sensors), or the nearest rig elevation when the ring field is out of range or absent
// (all zero). Each pixel
// keeps its nearest point; the others that fell on a taken pixel (an unorganized cloud denser
// than the image, issue #16) are listed as displaced, so feature extraction can keep them.
// Buffers are sized once per rig and reused for every scan.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "estimator/common/measurements.hpp"
#include "estimator/common/rig.hpp"

namespace emvlio::lidar {

// Azimuth column of a direction (x, y) in [0, cols): atan2(y, x) + pi in bins of 2 pi / cols,
// exactly as libm's atan2 would place it (a fast approximation decides away from the bin
// boundaries, atan2 itself near them).
int azimuth_column(float x, float y, int cols);

class RangeImage {
 public:
  RangeImage() = default;
  explicit RangeImage(const common::LidarParams& lidar) { configure(lidar); }

  // Sets rows, columns, elevations and the valid range interval from the rig.
  void configure(const common::LidarParams& lidar);

  // Projects points given in the LiDAR frame (deskewed). Points outside
  // [min_range_m, max_range_m] or non-finite are skipped.
  void project(const std::vector<common::LidarPoint>& points);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int pixel(int row, int col) const { return row * cols_ + col; }
  bool valid(int pixel) const { return index_[static_cast<std::size_t>(pixel)] >= 0; }
  float range(int pixel) const { return range_[static_cast<std::size_t>(pixel)]; }
  // Index into the projected point list, or -1 for an empty pixel.
  std::int32_t point_index(int pixel) const { return index_[static_cast<std::size_t>(pixel)]; }
  const Eigen::Vector3f& point(int pixel) const { return xyz_[static_cast<std::size_t>(pixel)]; }
  std::size_t valid_pixels() const { return valid_count_; }
  // Points that fell on an occupied pixel and lost to a nearer one.
  std::size_t collisions() const { return collisions_; }
  // A point that lost its pixel to a nearer one: the pixel, the point and its range.
  struct Displaced {
    int pixel = 0;
    Eigen::Vector3f xyz = Eigen::Vector3f::Zero();
    float range = 0.f;
  };
  const std::vector<Displaced>& displaced() const { return displaced_; }
  // Points skipped for their range or a non-finite coordinate.
  std::size_t out_of_range() const { return out_of_range_; }

  // Azimuth column of a direction (x, y) in [0, cols).
  int column_of(float x, float y) const;

 private:
  int row_of(const common::LidarPoint& p, bool ring_zero_is_top) const;
  bool ring_zero_is_top(const std::vector<common::LidarPoint>& points) const;

  int rows_ = 0;
  int cols_ = 0;
  float min_range_ = 0.f;
  float max_range_ = 0.f;
  std::vector<double> elevations_;  // lowest first
  std::vector<float> range_;
  std::vector<std::int32_t> index_;
  std::vector<Eigen::Vector3f> xyz_;
  std::vector<Displaced> displaced_;
  bool use_ring_field_ = true;
  std::size_t valid_count_ = 0;
  std::size_t collisions_ = 0;
  std::size_t out_of_range_ = 0;
};

}  // namespace emvlio::lidar
