// Registration of the real scan pair (koide3/small_gicp data): the matcher recovers the
// reference T_target_source within 5 cm and 0.5 deg from starts perturbed by up to 0.5 m and
// 5 deg on every axis.
#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "estimator/io/point_cloud_io.hpp"
#include "tests/support/transform_file.hpp"
#include "estimator/lidar/voxel_filter.hpp"
#include "estimator/registration/scan_matcher.hpp"
#include "tests/registration/grid_map.hpp"

namespace emvlio::registration {
namespace {

const std::string kDir = std::string(EMVLIO_SHARED_DATA_DIR) + "/scan_pair";

common::PointVector load(const std::string& path, float leaf) {
  const auto cloud = io::read_point_cloud(path);
  common::PointVector pts;
  pts.reserve(cloud.points.size());
  for (const auto& p : cloud.points) pts.emplace_back(p.x, p.y, p.z);
  common::PointVector out;
  lidar::VoxelFilter().apply(pts, leaf, out);
  return out;
}

TEST(ScanPair, RecoversTheReferenceFromPerturbedStarts) {
  if (!std::ifstream(kDir + "/source.ply")) GTEST_SKIP() << "no real data at " << kDir;
  const Eigen::Isometry3d T_ref = emvlio::testing::read_transform_file(kDir + "/T_target_source.txt");
  // Both clouds at a 0.3 m voxel (about LIO-SAM's map leaf): with a 0.1 m target the 5-NN
  // planes are tiny and noisy, and some starts settled 1.2 deg off in roll.
  testing::GridMap target(1.0f);
  target.insert(load(kDir + "/target.ply", 0.3f));
  const common::PointVector source = load(kDir + "/source.ply", 0.3f);
  ASSERT_GT(source.size(), 1000u);

  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ScanMatcher matcher;
  double worst_t = 0.0, worst_r = 0.0;
  for (int trial = 0; trial < 6; ++trial) {
    common::Vector6d d;
    for (int i = 0; i < 3; ++i) d(i) = 0.5 * u(rng);
    for (int i = 3; i < 6; ++i) d(i) = 5.0 * M_PI / 180 * u(rng);
    if (trial == 0) d << 0.5, -0.5, 0.5, 5 * M_PI / 180, -5 * M_PI / 180, 5 * M_PI / 180;  // a corner
    Eigen::Isometry3d guess = T_ref;
    guess.translation() += d.head<3>();
    guess.linear() = common::so3_exp(d.tail<3>()) * T_ref.linear();
    const auto r = matcher.match({}, source, nullptr, &target, guess);
    const double et = (r.T_world_imu.translation() - T_ref.translation()).norm();
    const double er = common::rotation_angle(r.T_world_imu.linear().transpose() * T_ref.linear());
    EXPECT_TRUE(r.ok);
    EXPECT_LT(et, 0.05) << "trial " << trial << " iterations " << r.iterations;
    EXPECT_LT(er, 0.5 * M_PI / 180) << "trial " << trial;
    worst_t = std::max(worst_t, et);
    worst_r = std::max(worst_r, er);
  }
  std::printf("scan_pair: worst error %.4f m, %.4f deg over 6 starts\n", worst_t, worst_r * 180 / M_PI);
}

}  // namespace
}  // namespace emvlio::registration
