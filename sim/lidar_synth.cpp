#include "sim/lidar_synth.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

namespace emvlio::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;

}  // namespace

LidarSynthesizer::LidarSynthesizer(const Trajectory& trajectory, const RayCaster& caster,
                                   const common::LidarParams& lidar,
                                   const SensorNoiseParams& noise, std::uint64_t seed)
    : trajectory_(trajectory), caster_(caster), lidar_(lidar), noise_(noise), rng_(seed) {
  const std::vector<double> elevations = lidar.ring_elevations_rad();
  std::vector<Eigen::Vector2d> azimuth_cos_sin;
  for (int c = 0; c < lidar_.columns; ++c) {
    const double az = kPi - 2.0 * kPi * c / lidar_.columns;
    azimuth_cos_sin.emplace_back(std::cos(az), std::sin(az));
  }
  // Each ring's fixed elevation error (a calibration error of the sensor), drawn from its own
  // generator so that the per-scan draws stay the same whatever its size.
  std::mt19937_64 calibration_rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::normal_distribution<double> N(0.0, noise.lidar_elevation_error_rad);
  const std::size_t n = static_cast<std::size_t>(lidar_.rings) * static_cast<std::size_t>(lidar_.columns);
  rays_.reserve(n);
  true_rays_.reserve(n);
  for (int r = 0; r < lidar_.rings; ++r) {
    const double el = elevations[static_cast<std::size_t>(r)];
    const double true_el = el + (noise.lidar_elevation_error_rad > 0.0 ? N(calibration_rng) : 0.0);
    for (int c = 0; c < lidar_.columns; ++c) {
      const Eigen::Vector2d& cs = azimuth_cos_sin[static_cast<std::size_t>(c)];
      rays_.emplace_back(std::cos(el) * cs.x(), std::cos(el) * cs.y(), std::sin(el));
      true_rays_.emplace_back(std::cos(true_el) * cs.x(), std::cos(true_el) * cs.y(), std::sin(true_el));
    }
  }
}

std::int32_t LidarSynthesizer::column_offset_ns(int c) const {
  const double period_ns = 1e9 / lidar_.rate_hz;
  return static_cast<std::int32_t>(std::llround(period_ns * c / lidar_.columns));
}

Eigen::Vector3d LidarSynthesizer::ray(int ring, int column) const {
  return rays_[static_cast<std::size_t>(ring) * static_cast<std::size_t>(lidar_.columns) +
               static_cast<std::size_t>(column)];
}

RayResult LidarSynthesizer::shoot(const Eigen::Isometry3d& T_world_lidar, int r, int c,
                                  const RayDraws& u) const {
  RayResult out;
  const Eigen::Vector3d d = T_world_lidar.linear() *
                            true_rays_[static_cast<std::size_t>(r) * static_cast<std::size_t>(lidar_.columns) +
                                       static_cast<std::size_t>(c)];
  const RayHit hit = caster_.cast(T_world_lidar.translation(), d, 1e-3, lidar_.max_range_m);
  if (u.spurious < noise_.lidar_spurious_rate) {
    const double far = std::min(hit.hit ? hit.range : lidar_.max_range_m, noise_.lidar_spurious_max_range_m);
    if (far > lidar_.min_range_m) {
      out.range = static_cast<float>(lidar_.min_range_m + u.range * (far - lidar_.min_range_m));
      out.intensity = static_cast<float>(5.0 + 20.0 * u.range);
    }
    return out;
  }
  if (!hit.hit) return out;
  const double cos_inc = std::abs(hit.normal.dot(d));
  if (cos_inc < noise_.lidar_grazing_cos && u.drop > cos_inc / noise_.lidar_grazing_cos) return out;
  const double range = hit.range + noise_.lidar_range_noise_m * u.gauss;
  if (range < lidar_.min_range_m || range > lidar_.max_range_m) return out;
  out.range = static_cast<float>(range);
  out.intensity = static_cast<float>(std::clamp(255.0 * hit.albedo * (0.3 + 0.7 * cos_inc), 1.0, 255.0));
  return out;
}

common::LidarScan LidarSynthesizer::scan(common::Timestamp start) {
  const int rings = lidar_.rings, cols = lidar_.columns;
  const auto cell = [cols](int r, int c) { return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c); };
  // The random numbers of every ray are drawn first, in one fixed order, so the casting
  // below may run on two threads and still give the same bytes.
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<RayDraws>& draws = draws_;
  draws.resize(static_cast<std::size_t>(rings) * static_cast<std::size_t>(cols));
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < rings; ++r) {
      RayDraws& d = draws[cell(r, c)];
      d.spurious = U(rng_), d.drop = U(rng_), d.range = U(rng_), d.gauss = N(rng_);
    }
  std::vector<RayResult>& grid = grid_;
  grid.resize(draws.size());  // every cell is written below
  auto cast_columns = [&](int c0, int c1) {
    for (int c = c0; c < c1; ++c) {
      const double t = common::to_seconds(start + column_offset_ns(c));
      const Eigen::Isometry3d T_world_lidar = trajectory_.state(t).T_world_imu * lidar_.T_imu_lidar;
      for (int r = 0; r < rings; ++r) grid[cell(r, c)] = shoot(T_world_lidar, r, c, draws[cell(r, c)]);
    }
  };
  std::thread helper(cast_columns, cols / 2, cols);
  cast_columns(0, cols / 2);
  helper.join();
  common::LidarScan scan;
  scan.stamp = start;
  scan.points.reserve(grid.size());
  for (int r = 0; r < rings; ++r)
    for (int c = 0; c < cols; ++c) {
      const RayResult& g = grid[cell(r, c)];
      if (g.range <= 0.f) continue;
      const Eigen::Vector3d p = static_cast<double>(g.range) * ray(r, c);
      common::LidarPoint pt;
      pt.x = static_cast<float>(p.x());
      pt.y = static_cast<float>(p.y());
      pt.z = static_cast<float>(p.z());
      pt.intensity = g.intensity;
      pt.time_offset_ns = column_offset_ns(c);
      pt.ring = static_cast<std::uint16_t>(r);
      scan.points.push_back(pt);
    }
  return scan;
}

}  // namespace emvlio::sim
