#pragma once
// The point type of every LiDAR point container below the I/O layer (features, maps, map
// samples): one definition, so clouds move between front end, map and matcher without copies.
#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

namespace emvlio::common {

using Point = Eigen::Vector3f;
using PointVector = std::vector<Point, Eigen::aligned_allocator<Point>>;

}  // namespace emvlio::common
