#pragma once
// A time-sorted table of poses T_world_imu(t) with interpolation between entries (slerp for
// the rotation, linear for the translation: common::interpolate). IMU propagation fills it at
// IMU rate and deskew reads it at every point's own time; outside its span it holds the
// first / last pose.
#include <functional>
#include <vector>

#include <Eigen/Geometry>

#include "estimator/common/nav_state.hpp"
#include "estimator/common/time.hpp"

namespace emvlio::common {

class PoseTable {
 public:
  void clear() { poses_.clear(); }
  void reserve(std::size_t n) { poses_.reserve(n); }
  // Stamps must not decrease (std::invalid_argument otherwise); a pose at the newest entry's
  // stamp replaces it, so a zero-length IMU interval cannot make a duplicate.
  void add(Timestamp stamp, const Eigen::Isometry3d& T_world_imu);
  bool empty() const { return poses_.empty(); }
  std::size_t size() const { return poses_.size(); }
  const std::vector<StampedPose>& poses() const { return poses_; }
  // True when [t0, t1] lies inside the table's span.
  bool covers(Timestamp t0, Timestamp t1) const;
  // The interpolated pose at t; std::logic_error on an empty table.
  Eigen::Isometry3d at(Timestamp t) const;
  // A callable over this table (it refers to the table: keep the table alive while it is used).
  std::function<Eigen::Isometry3d(Timestamp)> as_function() const {
    return [this](Timestamp t) { return at(t); };
  }

 private:
  std::vector<StampedPose> poses_;
};

}  // namespace emvlio::common
