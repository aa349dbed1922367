#pragma once
// Ouster's sensor metadata (the JSON a sensor serves and its drivers store next to a
// recording) as a rig's LiDAR (issue #16): the beam altitude table, the columns per frame and
// the rotation rate. Both layouts are read: the legacy one (beam_altitude_angles,
// beam_azimuth_angles, lidar_mode at the top) and firmware 2.x's (beam_intrinsics,
// lidar_data_format.columns_per_frame / pixels_per_column, config_params.lidar_mode,
// sensor_info.prod_line). The per-beam azimuth offsets have no place in the rig: the range
// image takes each point's own azimuth, so they need none.
#include <string>

#include "estimator/common/rig.hpp"

namespace emvlio::io {

struct OusterMetadata {
  common::LidarParams lidar;  // `base` with rings, vertical angles (lowest first), FOV, columns, rate
  std::string prod_line;      // "OS-0-128", ... ("" when the file does not say)
};

// Throws std::runtime_error naming the file and the key on anything missing, malformed or
// inconsistent (an altitude outside +-90 deg, pixels_per_column not the table's length, a
// lidar_mode not "<columns>x<rate>").
OusterMetadata parse_ouster_metadata(const std::string& text, const std::string& source_name,
                                     const common::LidarParams& base);
OusterMetadata read_ouster_metadata(const std::string& path, const common::LidarParams& base);

}  // namespace emvlio::io
