// The campus world keeps the promises its scenarios are written against: streets clear along
// the walks, the loop and the revisits where campus_loop's comment says they are, the same
// world from the same seed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "sim/simulation.hpp"
#include "sim_test_util.hpp"

namespace emvlio::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d position(const Simulation& sim, double t_s) {
  return sim.state_at(common::from_seconds(t_s)).T_world_imu.translation();
}

// Nothing solid within `clearance` of the walker at IMU height nor at knee height (cars,
// tree trunks, lamp posts, kerbs of the blocks): the walk stays in the streets.
void expect_clear_walk(const std::string& scenario, double clearance) {
  const Simulation sim(load_scenario(scenario), testing::default_rig());
  int blocked = 0, rays = 0;
  for (double t = 0.0; t < sim.scenario().duration_s; t += 0.5) {
    for (const double dz : {0.0, -0.8}) {
      const Eigen::Vector3d origin = position(sim, t) + Eigen::Vector3d(0, 0, dz);
      for (int k = 0; k < 16; ++k, ++rays) {
        const double a = 2.0 * kPi * k / 16;
        const RayHit hit = sim.caster().cast(origin, {std::cos(a), std::sin(a), 0.0}, 0.0, clearance);
        if (hit.hit && blocked++ == 0)
          ADD_FAILURE() << scenario << ": something " << hit.range << " m away at t=" << t << " s, z-offset "
                        << dz << ", heading " << a << " rad, walker at " << origin.transpose();
      }
    }
  }
  EXPECT_GT(rays, 1000);
  EXPECT_EQ(blocked, 0) << scenario;
}

TEST(SimCampus, WalksStayInTheStreets) {
  expect_clear_walk("ci_campus", 1.5);  // parked cars 2 m off its 10 m streets
  expect_clear_walk("campus_loop", 1.5);
}

TEST(SimCampus, CampusLoopClosesAndRevisitsInBothDirections) {
  const Simulation sim(load_scenario("campus_loop"), testing::default_rig());
  const Eigen::Vector3d start = position(sim, 0.0);
  // The big loop comes back to the start crossing after about 1 km / 1.8 m/s... 373 s.
  double closest = 1e9, when = 0.0;
  for (double t = 300.0; t < 420.0; t += 0.1) {
    const double d = (position(sim, t) - start).head<2>().norm();
    if (d < closest) closest = d, when = t;
  }
  EXPECT_LT(closest, 1.0);
  EXPECT_NEAR(when, 373.0, 5.0);
  // The first street is walked east twice; the north street west, then east.
  auto heading_x = [&](double t) { return sim.state_at(common::from_seconds(t)).v_world.x(); };
  const double first_south = 60.0, second_south = 410.0, first_north = 270.0, second_north = 540.0;
  EXPECT_NEAR(position(sim, first_south).y(), -63.0, 0.5);
  EXPECT_NEAR(position(sim, second_south).y(), -63.0, 0.5);
  EXPECT_GT(heading_x(first_south), 1.0);
  EXPECT_GT(heading_x(second_south), 1.0);
  EXPECT_NEAR(position(sim, first_north).y(), 63.0, 0.5);
  EXPECT_NEAR(position(sim, second_north).y(), 63.0, 0.5);
  EXPECT_LT(heading_x(first_north), -1.0);
  EXPECT_GT(heading_x(second_north), 1.0);
}

std::vector<float> vertex_floats(const World& w) {
  std::vector<float> all;
  for (const Mesh& m : w.meshes)
    for (const auto& v : m.vertices) all.insert(all.end(), v.data(), v.data() + 3);
  return all;
}

TEST(SimCampus, SameSeedSameWorldOtherSeedOtherBlocks) {
  WorldParams p = load_scenario("campus_loop").world;
  const World a = build_world(p), b = build_world(p);
  EXPECT_EQ(vertex_floats(a), vertex_floats(b));
  p.seed += 1;
  EXPECT_NE(vertex_floats(a), vertex_floats(build_world(p)));
  // A few hundred metres of streets: the blocks and their border span more than 200 x 120 m.
  EXPECT_GT(a.bounds.sizes().x(), 200.0);
  EXPECT_GT(a.bounds.sizes().y(), 120.0);
}

}  // namespace
}  // namespace emvlio::sim
