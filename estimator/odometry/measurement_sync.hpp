#pragma once
// Holds LiDAR scans until the IMU covers their end, so deskew and prediction never
// extrapolate. The scan end (stamp + the largest point offset) is computed once, on arrival.
#include <deque>
#include <optional>

#include "estimator/common/measurements.hpp"
#include "estimator/imu/imu_buffer.hpp"

namespace emvlio::odometry {

struct TimedScan {
  common::LidarScan scan;
  common::Timestamp end = 0;  // stamp + the largest per-point time offset
};

class MeasurementSync {
 public:
  // False when the sample is older than the newest (it is ignored).
  bool push(const common::ImuSample& sample) { return imu_.push(sample); }
  void push(common::LidarScan scan);
  // The oldest waiting scan once the IMU reaches its end (any waiting scan when `force`, at the
  // end of input), removed from the queue; nothing otherwise.
  std::optional<TimedScan> pop_ready(bool force);
  std::size_t waiting() const { return pending_.size(); }

  const imu::ImuBuffer& imu() const { return imu_; }
  // Drops IMU samples older than t (the history kept for re-initialization).
  void drop_imu_before(common::Timestamp t) { imu_.drop_before(t); }

 private:
  imu::ImuBuffer imu_;
  std::deque<TimedScan> pending_;
};

}  // namespace emvlio::odometry
