#pragma once
// A 4x4 transform written as 16 whitespace-separated numbers, row-major (the real scan pair's
// T_target_source.txt).
#include <fstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace emvlio::testing {

inline Eigen::Isometry3d read_transform_file(const std::string& path) {
  std::ifstream in(path);
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) in >> M(r, c);
  if (!in) throw std::runtime_error(path + ": expected 16 numbers");
  Eigen::Isometry3d T;
  T.matrix() = M;
  return T;
}

}  // namespace emvlio::testing
