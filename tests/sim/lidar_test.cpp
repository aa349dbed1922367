// Physical consistency of the LiDAR: after motion compensation with the ground truth every
// noiseless point lies on a world triangle (oracle: brute-force point-triangle distance over
// a uniform grid, independent of Embree), and rings and times are where the rig says.
#include <gtest/gtest.h>

#include <cmath>
#include <unordered_map>

#include "sim/lidar_synth.hpp"
#include "sim/simulation.hpp"
#include "sim_test_util.hpp"

namespace emvlio::sim {
namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

class TriangleGrid {
 public:
  explicit TriangleGrid(const World& w) : world_(w) {
    for (std::size_t m = 0; m < w.meshes.size(); ++m)
      for (std::size_t t = 0; t < w.meshes[m].triangle_count(); ++t) {
        Eigen::AlignedBox3d box;
        for (int k = 0; k < 3; ++k) box.extend(vertex(m, t, k));
        const Eigen::Vector3i lo = cell(box.min().array() - 0.01), hi = cell(box.max().array() + 0.01);
        for (int x = lo.x(); x <= hi.x(); ++x)
          for (int y = lo.y(); y <= hi.y(); ++y)
            for (int z = lo.z(); z <= hi.z(); ++z) cells_[key({x, y, z})].emplace_back(m, t);
      }
  }
  double distance(const Eigen::Vector3d& p) const {
    const auto it = cells_.find(key(cell(p)));
    double best = 1e9;
    if (it == cells_.end()) return best;
    for (const auto& [m, t] : it->second)
      best = std::min(best, (p - closest_on_triangle(p, vertex(m, t, 0), vertex(m, t, 1), vertex(m, t, 2))).norm());
    return best;
  }

 private:
  Eigen::Vector3d vertex(std::size_t m, std::size_t t, int k) const {
    return world_.meshes[m].vertices[world_.meshes[m].indices[3 * t + static_cast<std::size_t>(k)]].cast<double>();
  }
  static Eigen::Vector3i cell(const Eigen::Vector3d& p) {
    return (p.array() / kCell).floor().cast<int>();
  }
  static std::int64_t key(const Eigen::Vector3i& c) {
    return (static_cast<std::int64_t>(c.x() + 4096) << 26) | (static_cast<std::int64_t>(c.y() + 4096) << 13) | (c.z() + 4096);
  }
  static constexpr double kCell = 1.0;
  const World& world_;
  std::unordered_map<std::int64_t, std::vector<std::pair<std::size_t, std::size_t>>> cells_;
};

void expect_points_on_surfaces(const std::string& scenario, double at_s) {
  const auto rig = testing::default_rig();
  const Simulation sim(testing::noiseless(load_scenario(scenario)), rig);
  LidarSynthesizer lidar(sim.trajectory(), sim.caster(), rig.lidar, sim.scenario().noise, 1);
  const common::LidarScan scan = lidar.scan(common::from_seconds(at_s));
  ASSERT_GT(scan.points.size(), 20000u);
  // The sensor moves during the sweep, so the uncompensated scan is measurably off.
  EXPECT_GT(sim.state_at(scan.stamp).v_world.norm(), 0.5);
  const TriangleGrid grid(sim.world());
  double worst = 0.0, worst_uncompensated = 0.0;
  const Eigen::Isometry3d T_start = sim.state_at(scan.stamp).T_world_imu * rig.lidar.T_imu_lidar;
  for (std::size_t i = 0; i < scan.points.size(); i += 5) {
    const auto& pt = scan.points[i];
    const Eigen::Vector3d p(pt.x, pt.y, pt.z);
    const Eigen::Isometry3d T = sim.state_at(scan.stamp + pt.time_offset_ns).T_world_imu * rig.lidar.T_imu_lidar;
    worst = std::max(worst, grid.distance(T * p));
    worst_uncompensated = std::max(worst_uncompensated, std::min(1.0, grid.distance(T_start * p)));
  }
  EXPECT_LT(worst, 1e-3) << scenario;
  EXPECT_GT(worst_uncompensated, 0.02) << scenario << ": motion distortion should show";
}

TEST(SimLidar, NoiselessPointsLieOnSurfacesAfterMotionCompensationQuad) {
  expect_points_on_surfaces("ci_quad", 5.0);
}
TEST(SimLidar, NoiselessPointsLieOnSurfacesAfterMotionCompensationFastTurns) {
  expect_points_on_surfaces("ci_fast_turns", 4.4);
}

TEST(SimLidar, NoiselessPointsLieOnSurfacesAfterMotionCompensationCampus) {
  expect_points_on_surfaces("ci_campus", 20.0);
}

TEST(SimLidar, RingsAndTimesFollowTheRig) {
  const auto rig = testing::default_rig();
  const Simulation sim(testing::noiseless(load_scenario("ci_quad")), rig);
  LidarSynthesizer lidar(sim.trajectory(), sim.caster(), rig.lidar, sim.scenario().noise, 1);
  const common::LidarScan scan = lidar.scan(common::from_seconds(3.0));
  const auto elevations = rig.lidar.ring_elevations_rad();
  const std::int32_t period = static_cast<std::int32_t>(1e9 / rig.lidar.rate_hz);
  int previous_ring = 0;
  for (const auto& pt : scan.points) {
    ASSERT_LT(pt.ring, rig.lidar.rings);
    EXPECT_GE(pt.ring, previous_ring);  // ring-major order
    previous_ring = pt.ring;
    ASSERT_GE(pt.time_offset_ns, 0);
    ASSERT_LT(pt.time_offset_ns, period);
    const double el = std::atan2(pt.z, std::hypot(pt.x, pt.y));
    EXPECT_NEAR(el, elevations[pt.ring], 1e-5);
    const double range = std::sqrt(pt.x * pt.x + pt.y * pt.y + pt.z * pt.z);
    EXPECT_GE(range, rig.lidar.min_range_m);
    EXPECT_LE(range, rig.lidar.max_range_m);
  }
  EXPECT_GT(scan.end_offset_ns(), period - period / 100);
}

// A ring's elevation error moves the beam, not the reported direction: points keep their
// nominal elevation, yet lie off the surfaces by about range x error (a calibration error the
// odometry cannot see scan by scan).
TEST(SimLidar, ElevationErrorKeepsNominalAnglesAndMovesPointsOffSurfaces) {
  const auto rig = testing::default_rig();
  ScenarioParams s = testing::noiseless(load_scenario("ci_quad"));
  s.noise.lidar_elevation_error_rad = 0.3 * M_PI / 180.0;
  const Simulation sim(s, rig);
  LidarSynthesizer lidar(sim.trajectory(), sim.caster(), rig.lidar, s.noise, 1);
  const common::LidarScan scan = lidar.scan(common::from_seconds(5.0));
  const auto elevations = rig.lidar.ring_elevations_rad();
  const TriangleGrid grid(sim.world());
  int off = 0, far = 0;
  for (std::size_t i = 0; i < scan.points.size(); i += 5) {
    const auto& pt = scan.points[i];
    const Eigen::Vector3d p(pt.x, pt.y, pt.z);
    ASSERT_NEAR(std::atan2(p.z(), std::hypot(p.x(), p.y())), elevations[pt.ring], 1e-5);
    if (p.norm() < 10.0) continue;
    const Eigen::Isometry3d T = sim.state_at(scan.stamp + pt.time_offset_ns).T_world_imu * rig.lidar.T_imu_lidar;
    ++far;
    off += grid.distance(T * p) > 5e-3;  // 10 m x 0.3 deg is 5 cm at grazing-free incidence
  }
  ASSERT_GT(far, 1000);
  EXPECT_GT(off, far / 2);
}

TEST(SimLidar, SpuriousReturnsComeAtTheConfiguredRate) {
  const auto rig = testing::default_rig();
  ScenarioParams s = testing::noiseless(load_scenario("ci_quad"));
  s.noise.lidar_spurious_rate = 0.05;
  s.noise.lidar_spurious_max_range_m = 0.9;  // below anything real around the walker
  const Simulation sim(s, rig);
  LidarSynthesizer lidar(sim.trajectory(), sim.caster(), rig.lidar, s.noise, 3);
  const common::LidarScan scan = lidar.scan(common::from_seconds(3.0));
  int near = 0;
  for (const auto& pt : scan.points)
    near += std::sqrt(pt.x * pt.x + pt.y * pt.y + pt.z * pt.z) < 0.9f;
  const double expected = 0.05 * rig.lidar.rings * rig.lidar.columns;
  EXPECT_NEAR(near, expected, 0.1 * expected);
}

}  // namespace
}  // namespace emvlio::sim
