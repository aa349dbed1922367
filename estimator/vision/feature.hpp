#pragma once
// One tracked corner of one camera, as the frontend hands it to the sliding-window estimator.
#include <cstdint>

#include <Eigen/Core>

namespace emvlio::vision {

// A feature id names its camera: the camera's index in the frontend's list in the top 16 bits,
// the tracker's own counter below. Each tracker counts alone, so ids never depend on which
// worker thread ran which camera first (no shared atomic counter).
using FeatureId = std::uint64_t;
inline constexpr int kLocalIdBits = 48;

constexpr FeatureId make_feature_id(std::uint32_t camera_index, std::uint64_t local_id) {
  return (static_cast<FeatureId>(camera_index) << kLocalIdBits) |
         (local_id & ((FeatureId{1} << kLocalIdBits) - 1));
}
constexpr std::uint32_t camera_index_of(FeatureId id) {
  return static_cast<std::uint32_t>(id >> kLocalIdBits);
}

struct Feature {
  FeatureId id = 0;
  std::uint32_t camera_index = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  // Unit ray in the camera frame (CameraModel::unproject of the pixel): undistorted.
  Eigen::Vector3d bearing = Eigen::Vector3d::UnitZ();
  // Pixel motion since the previous frame [px/s]; zero on the frame a feature is born.
  Eigen::Vector2d velocity_px_s = Eigen::Vector2d::Zero();
  int track_length = 1;  // frames this feature has been seen in, this one included
  // Distance along the bearing to the LiDAR surface [m]; 0 when no depth was associated.
  double depth_m = 0.0;
};

}  // namespace emvlio::vision
