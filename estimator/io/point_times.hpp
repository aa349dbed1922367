#pragma once
// Rings and per-point times for clouds that do not carry them (issue #16, deliver 3): KITTI's
// HDL-64E scans and many exports have neither a ring nor a time field, so the range image
// would bin by elevation only and deskewing would see every point at the scan start.
//  - ring: the rig ring whose elevation is nearest the point's (LidarParams::nearest_ring,
//    the same rule the range image uses);
//  - time: the fraction of a turn the point's azimuth lies past the scan's start azimuth,
//    times the scan period. The start is the circular mean of each ring's first azimuth (the
//    sensor's encoder start, give or take the beams' azimuth offsets), the sense of rotation is
//    the sign of most small azimuth steps between consecutive points of a ring (Velodyne and
//    Ouster turn clockwise seen from above: azimuth falls). A point within a tenth of a turn of
//    the start is placed before or after it by where it comes in its ring's order.
// Both need the points in firing order per ring (as sensors and their drivers write them);
// a cloud where that does not hold is refused, not given made-up times.
#include <vector>

#include "estimator/common/measurements.hpp"
#include "estimator/common/rig.hpp"

namespace emvlio::io {

void assign_rings_from_elevation(std::vector<common::LidarPoint>& points, const common::LidarParams& lidar);

struct AzimuthTiming {
  int direction = 0;            // +1: azimuth grows with time; -1: it falls
  double start_azimuth_rad = 0.0;
  double in_order_fraction = 0.0;  // consecutive points of a ring whose times do not go back
};

// Sets time_offset_ns of every point (rings must be set). Throws std::runtime_error when fewer
// than 90 % of consecutive same-ring points are in firing order.
AzimuthTiming assign_times_from_azimuth(std::vector<common::LidarPoint>& points, double rate_hz);

}  // namespace emvlio::io
