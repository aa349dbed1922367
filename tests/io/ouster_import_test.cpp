// Ouster metadata import (issue #16): the same beam table in the legacy and the firmware 2.x
// layout gives the same LiDAR (rings, elevations lowest first, FOV, columns, rate), the base
// rig's other keys are kept, and malformed or inconsistent files fail naming the key.
// The table is the OS-1-64 altitude table Ouster published (as reproduced in the lidar-utils
// crate's ouster/consts.rs, OS_1_BEAM_ALTITUDE_DEGREES).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "estimator/io/ouster_import.hpp"

namespace emvlio::io {
namespace {

const std::vector<double> kOs1_64 = {
    17.042, 16.427, 15.872, 15.324, 14.851, 14.269, 13.733, 13.18,  12.713, 12.136, 11.599, 11.067, 10.587,
    10.046, 9.503,  8.966,  8.504,  7.952,  7.414,  6.869,  6.417,  5.866,  5.331,  4.792,  4.329,  3.791,
    3.248,  2.699,  2.26,   1.709,  1.17,   0.62,   0.177,  -0.37,  -0.916, -1.466, -1.924, -2.454, -3.001,
    -3.551, -3.997, -4.545, -5.088, -5.64,  -6.08,  -6.638, -7.17,  -7.736, -8.197, -8.728, -9.282, -9.854,
    -10.299, -10.833, -11.386, -11.965, -12.422, -12.957, -13.525, -14.109, -14.576, -15.133, -15.691, -16.3};

std::string list(const std::vector<double>& v) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  return s.str() + "]";
}

std::string legacy(const std::string& mode = "2048x10") {
  return R"({"hostname": "os1-991900123456.local", "prod_line": "OS-1-64", "lidar_mode": ")" + mode +
         R"(", "beam_altitude_angles": )" + list(kOs1_64) + R"(, "beam_azimuth_angles": )" +
         list(std::vector<double>(64, 3.1)) + R"(, "lidar_origin_to_beam_origin_mm": 12.163})";
}

std::string v2(int pixels_per_column = 64) {
  return R"({"sensor_info": {"prod_line": "OS-1-64", "build_rev": "v2.4.0"},
 "config_params": {"lidar_mode": "1024x20", "udp_port_lidar": 7502},
 "lidar_data_format": {"columns_per_frame": 1024, "pixels_per_column": )" +
         std::to_string(pixels_per_column) + R"(, "column_window": [0, 1023]},
 "beam_intrinsics": {"beam_altitude_angles": )" + list(kOs1_64) + R"(, "beam_azimuth_angles": )" +
         list(std::vector<double>(64, -1.2)) + R"(, "lidar_origin_to_beam_origin_mm": 15.806}})";
}

std::string error_of(const std::string& text) {
  try {
    parse_ouster_metadata(text, "meta.json", common::LidarParams{});
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(OusterImport, BothLayoutsGiveTheTableLowestFirst) {
  common::LidarParams base;
  base.topic = "/os_cloud_node/points";
  base.max_range_m = 120.0;
  for (const auto& [text, cols, rate] : {std::tuple{legacy(), 2048, 10.0}, std::tuple{v2(), 1024, 20.0}}) {
    const OusterMetadata m = parse_ouster_metadata(text, "meta.json", base);
    EXPECT_EQ(m.prod_line, "OS-1-64");
    ASSERT_EQ(m.lidar.rings, 64);
    ASSERT_EQ(m.lidar.vertical_angles_rad.size(), 64u);
    EXPECT_EQ(m.lidar.columns, cols);
    EXPECT_EQ(m.lidar.rate_hz, rate);
    for (int r = 0; r < 64; ++r)  // ring r (lowest first) is Ouster's beam 63 - r
      EXPECT_NEAR(m.lidar.vertical_angles_rad[static_cast<std::size_t>(r)] * 180.0 / M_PI,
                  kOs1_64[static_cast<std::size_t>(63 - r)], 1e-12);
    EXPECT_NEAR(m.lidar.vertical_fov_min_rad * 180.0 / M_PI, -16.3, 1e-12);
    EXPECT_NEAR(m.lidar.vertical_fov_max_rad * 180.0 / M_PI, 17.042, 1e-12);
    EXPECT_EQ(m.lidar.max_range_m, 120.0);  // kept from the base
    EXPECT_EQ(m.lidar.topic, base.topic);
    // The nearest ring of an elevation is the table's (not an even spread's): 0.177 deg is
    // Ouster's beam 32, our ring 31.
    EXPECT_EQ(common::LidarParams::nearest_ring(m.lidar.ring_elevations_rad(), 0.18 * M_PI / 180.0), 31);
  }
}

TEST(OusterImport, BadFilesNameTheKey) {
  EXPECT_NE(error_of(v2(128)).find("meta.json: lidar_data_format.pixels_per_column: 128 but the altitude table lists 64"),
            std::string::npos) << error_of(v2(128));
  EXPECT_NE(error_of(legacy("1024-10")).find("lidar_mode: '1024-10' is not <columns>x<rate>"), std::string::npos)
      << error_of(legacy("1024-10"));
  EXPECT_NE(error_of(R"({"lidar_mode": "1024x10"})").find("beam_altitude_angles"), std::string::npos);
  EXPECT_NE(error_of(R"({"beam_altitude_angles": [1.0, "up", 2.0]})").find("beam_altitude_angles[1]: not a number"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"beam_altitude_angles": [1.0, 95.0]})").find("outside +-90"), std::string::npos);
  EXPECT_NE(error_of("[1, 2]").find("expected a JSON object"), std::string::npos);
  EXPECT_NE(error_of("{\"beam_altitude_angles\": [1.0,").find("meta.json"), std::string::npos);
}

}  // namespace
}  // namespace emvlio::io
