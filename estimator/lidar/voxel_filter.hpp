#pragma once
// Voxel-grid downsampling: one point per occupied cubic voxel, the centroid of its points
// (as pcl::VoxelGrid). Voxels are accumulated in an open-addressing hash table reused across
// calls, then emitted in voxel-key order, so the output never depends on the input order's
// ties or on the table's history.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "estimator/common/point.hpp"

namespace emvlio::lidar {

using common::Point;
using common::PointVector;

class VoxelFilter {
 public:
  // Writes the downsampled `in` to `out` (must not alias `in`). leaf <= 0 copies.
  void apply(const PointVector& in, float leaf, PointVector& out);

 private:
  struct Slot {
    std::uint64_t key = 0;
    std::uint32_t count = 0;  // 0 = empty
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  };
  std::size_t slot_of(std::uint64_t key);  // finds or opens the key's slot
  void grow(std::size_t capacity);

  std::vector<Slot> table_;
  std::vector<std::uint32_t> used_;  // occupied slots, for reset and output
};

}  // namespace emvlio::lidar
