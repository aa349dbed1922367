#pragma once
// A spinning LiDAR: rings x columns rays per revolution, each column fired at its own time
// (t = start + c * period / columns) from the pose the trajectory has then, so a moving sensor
// gets real motion distortion. Column c looks at azimuth pi - 2*pi*c/columns in the LiDAR
// frame (Ouster-like: starts facing -x, turns clockwise seen from above); ring r at the rig's
// elevation r (lowest first). Points are in the LiDAR frame at their own time, ring-major
// (like an organized Ouster cloud) with the zero-range ones left out.
//
// Imperfections (SensorNoiseParams): Gaussian range noise; a return whose incidence cosine c
// is below lidar_grazing_cos drops with probability 1 - c / lidar_grazing_cos; nothing
// beyond max range or inside min range; with probability lidar_spurious_rate a ray returns
// from dust/speckle at a uniform range in [min range, min(hit, spurious max)].
#include <cstdint>
#include <random>
#include <vector>

#include "estimator/common/measurements.hpp"
#include "estimator/common/rig.hpp"
#include "sim/ray_caster.hpp"
#include "sim/scenario_params.hpp"
#include "sim/trajectory.hpp"

namespace emvlio::sim {

struct RayResult {
  float range = 0.f;  // 0: no return
  float intensity = 0.f;
};

// The random numbers one ray uses (drawn up front, in a fixed order).
struct RayDraws {
  double spurious = 1.0, drop = 0.0, range = 0.0, gauss = 0.0;
};

class LidarSynthesizer {
 public:
  LidarSynthesizer(const Trajectory& trajectory, const RayCaster& caster,
                   const common::LidarParams& lidar, const SensorNoiseParams& noise,
                   std::uint64_t seed);
  // The revolution that starts at `start` (scans must be asked for in increasing order for
  // the noise stream to be reproducible). Casts on two threads; the bytes do not depend on it.
  common::LidarScan scan(common::Timestamp start);
  // Offset of column c from the scan start [ns].
  std::int32_t column_offset_ns(int c) const;
  // Unit ray of (ring, column) in the LiDAR frame.
  Eigen::Vector3d ray(int ring, int column) const;

 private:
  RayResult shoot(const Eigen::Isometry3d& T_world_lidar, int ring, int column, const RayDraws& u) const;

  const Trajectory& trajectory_;
  const RayCaster& caster_;
  common::LidarParams lidar_;
  SensorNoiseParams noise_;
  // The nominal ray(r, c) at r * columns + c, along which points are reported, and the ray
  // the beam really travels (they differ by the ring's elevation error), computed once.
  std::vector<Eigen::Vector3d> rays_;
  std::vector<Eigen::Vector3d> true_rays_;
  std::mt19937_64 rng_;
  std::vector<RayDraws> draws_;    // per-scan scratch, reused (2 MB at 64 x 1024)
  std::vector<RayResult> grid_;
};

}  // namespace emvlio::sim
