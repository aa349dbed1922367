#include "estimator/common/pose_table.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "estimator/common/lie.hpp"

namespace emvlio::common {

void PoseTable::add(Timestamp stamp, const Eigen::Isometry3d& T_world_imu) {
  if (!poses_.empty() && stamp <= poses_.back().stamp) {
    if (stamp == poses_.back().stamp) {
      poses_.back().T_world_imu = T_world_imu;
      return;
    }
    throw std::invalid_argument("PoseTable: stamp " + std::to_string(stamp) +
                                " is before the newest entry " + std::to_string(poses_.back().stamp));
  }
  poses_.push_back({stamp, T_world_imu});
}

bool PoseTable::covers(Timestamp t0, Timestamp t1) const {
  return !poses_.empty() && poses_.front().stamp <= t0 && t1 <= poses_.back().stamp;
}

Eigen::Isometry3d PoseTable::at(Timestamp t) const {
  if (poses_.empty()) throw std::logic_error("PoseTable::at on an empty table");
  if (t <= poses_.front().stamp) return poses_.front().T_world_imu;
  if (t >= poses_.back().stamp) return poses_.back().T_world_imu;
  const auto hi = std::upper_bound(poses_.begin(), poses_.end(), t,
                                   [](Timestamp s, const StampedPose& p) { return s < p.stamp; });
  const auto lo = hi - 1;
  const double s = static_cast<double>(t - lo->stamp) / static_cast<double>(hi->stamp - lo->stamp);
  return interpolate(lo->T_world_imu, hi->T_world_imu, s);
}

}  // namespace emvlio::common
