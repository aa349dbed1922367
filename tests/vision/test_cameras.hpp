#pragma once
// The two real lenses the camera-model tests use: EuRoC's left camera (radtan, read from the
// calibration file itself) and Newer College's Alphasense cam0 (equidistant).
#include <cstdio>
#include <string>

#include <opencv2/core.hpp>

#include "estimator/common/rig.hpp"

namespace emvlio::vision::testing {

// Newer College multi-camera cam0 (/work/shared/docs/newer_college_multicam.md).
inline common::CameraParams ncd_cam0() {
  common::CameraParams c;
  c.id = "ncd_cam0";
  c.model = common::CameraModel::kPinholeEquidistant;
  c.intrinsics << 352.779, 354.609, 359.035, 260.546;
  c.distortion << -0.04217, -0.00413, 0.00179, -0.00063;
  c.width = 720;
  c.height = 540;
  return c;
}

// A EuRoC camera from its sensor.yaml (an OpenCV FileStorage file). Throws if it cannot be
// read, so a missing file fails the test instead of silently testing other numbers.
inline common::CameraParams euroc_camera(const std::string& file, const std::string& id) {
  const std::string path = std::string(EMVLIO_SHARED_DATA_DIR) + "/stereo_frames/" + file;
  cv::FileStorage fs(path, cv::FileStorage::READ);
  if (!fs.isOpened()) throw std::runtime_error("cannot read " + path);
  std::vector<double> k, d;
  std::vector<int> size;
  fs["intrinsics"] >> k;
  fs["distortion_coefficients"] >> d;
  fs["resolution"] >> size;
  if (k.size() != 4 || d.size() != 4 || size.size() != 2)
    throw std::runtime_error(path + ": intrinsics, distortion or resolution missing");
  common::CameraParams c;
  c.id = id;
  c.model = common::CameraModel::kPinholeRadtan;
  c.intrinsics << k[0], k[1], k[2], k[3];
  c.distortion << d[0], d[1], d[2], d[3];
  c.width = size[0];
  c.height = size[1];
  return c;
}

inline common::CameraParams euroc_left() { return euroc_camera("camLeftEuroc.yaml", "euroc_left"); }
inline common::CameraParams euroc_right() { return euroc_camera("camRightEuroc.yaml", "euroc_right"); }

// A measured error for RecordProperty (std::to_string prints 1e-9 as 0.000000).
inline std::string sci(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", x);
  return buf;
}

}  // namespace emvlio::vision::testing
