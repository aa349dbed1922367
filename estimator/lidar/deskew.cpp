#include "estimator/lidar/deskew.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "estimator/common/lie.hpp"

namespace emvlio::lidar {
namespace {
constexpr std::int64_t kMaxBins = 1 << 20;  // bounds the cache for absurd time spans
}

void Deskewer::apply(const common::LidarScan& in, const PoseFunction& T_world_imu,
                     const Eigen::Isometry3d& T_imu_lidar, common::LidarScan& out) {
  if (&out != &in) {
    out.stamp = in.stamp;
    out.points.assign(in.points.begin(), in.points.end());
  }
  if (!params_.enabled || out.points.empty()) return;

  std::int32_t min_offset = out.points.front().time_offset_ns;
  std::int32_t max_offset = min_offset;
  for (const auto& p : out.points) {
    min_offset = std::min(min_offset, p.time_offset_ns);
    max_offset = std::max(max_offset, p.time_offset_ns);
  }
  const common::Timestamp t_end = out.stamp + std::max<std::int32_t>(max_offset, 0);
  const Eigen::Isometry3d T_lidarend_world = (T_world_imu(t_end) * T_imu_lidar).inverse();

  std::int64_t res = params_.time_resolution_ns;
  const std::int64_t span = static_cast<std::int64_t>(max_offset) - min_offset;
  if (span / res + 1 > kMaxBins) res = span / (kMaxBins - 1) + 1;
  const std::size_t n_bins = static_cast<std::size_t>((span + res / 2) / res + 1);
  bins_.resize(n_bins);
  bin_ready_.assign(n_bins, 0);

  for (auto& p : out.points) {
    const std::int64_t rel = static_cast<std::int64_t>(p.time_offset_ns) - min_offset;
    // Nearest bin: the pose error is that of a time shift of at most res / 2.
    const std::size_t bin = static_cast<std::size_t>((rel + res / 2) / res);
    BinTransform& T = bins_[bin];
    if (!bin_ready_[bin]) {
      // Bin time, clamped to the scan end so that end points map to themselves.
      const common::Timestamp t = std::min<common::Timestamp>(
          out.stamp + min_offset + static_cast<common::Timestamp>(bin) * res, t_end);
      const Eigen::Isometry3d T_end_i = T_lidarend_world * T_world_imu(t) * T_imu_lidar;
      T.R = T_end_i.linear().cast<float>();
      T.t = T_end_i.translation().cast<float>();
      bin_ready_[bin] = 1;
    }
    const Eigen::Vector3f q = T.R * Eigen::Vector3f(p.x, p.y, p.z) + T.t;
    p.x = q.x();
    p.y = q.y();
    p.z = q.z();
  }
}

}  // namespace emvlio::lidar
