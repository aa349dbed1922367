#include "estimator/lidar/lidar_frontend.hpp"

#include <chrono>

#include "estimator/common/cpu_clock.hpp"

namespace emvlio::lidar {
namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

LidarFrontend::LidarFrontend(const common::LidarParams& rig_lidar,
                             const LidarFrontendParams& params)
    : T_imu_lidar_(rig_lidar.T_imu_lidar),
      deskewer_(params.deskew),
      image_(rig_lidar),
      noise_(params.ground, params.noise_removal),
      features_(params.features) {}

FrontendResult LidarFrontend::process(const common::LidarScan& scan,
                                      const PoseFunction& T_world_imu, FeatureCloud& out) {
  FrontendResult result;
  result.input_points = scan.points.size();
  result.scan_end = Deskewer::scan_end(scan);

  auto t0 = Clock::now();
  if (T_world_imu) {
    deskewer_.apply(scan, T_world_imu, T_imu_lidar_, deskewed_);
  } else {
    deskewed_.stamp = scan.stamp;
    deskewed_.points.assign(scan.points.begin(), scan.points.end());
  }
  result.timings.deskew_ms = ms_since(t0);

  t0 = Clock::now();
  image_.project(deskewed_.points);
  result.projected_points = image_.valid_pixels();
  result.timings.range_image_ms = ms_since(t0);

  t0 = Clock::now();
  result.noise = noise_.apply(image_);
  result.timings.noise_removal_ms = ms_since(t0);

  t0 = Clock::now();
  const double cpu0 = common::thread_cpu_ms();
  features_.extract(image_, noise_, T_imu_lidar_, out);
  result.timings.features_cpu_ms = common::thread_cpu_ms() - cpu0;
  result.edge_points = out.edges.size();
  result.planar_points = out.planar.size();
  result.timings.features_ms = ms_since(t0);
  return result;
}

}  // namespace emvlio::lidar
