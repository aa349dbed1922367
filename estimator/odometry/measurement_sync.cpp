#include "estimator/odometry/measurement_sync.hpp"

#include <utility>

#include "estimator/lidar/deskew.hpp"

namespace emvlio::odometry {

void MeasurementSync::push(common::LidarScan scan) {
  const common::Timestamp end = lidar::Deskewer::scan_end(scan);
  pending_.push_back({std::move(scan), end});
}

std::optional<TimedScan> MeasurementSync::pop_ready(bool force) {
  if (pending_.empty()) return std::nullopt;
  if (!force && (imu_.empty() || imu_.newest() < pending_.front().end)) return std::nullopt;
  TimedScan out = std::move(pending_.front());
  pending_.pop_front();
  return out;
}

}  // namespace emvlio::odometry
