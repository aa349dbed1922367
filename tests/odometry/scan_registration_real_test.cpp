// Real scans through odometry::register_scans (issue #16): the Ouster OS0-128 frame of
// ../shared/data/real, decimated to 64, 32 and 16 rings, matched to itself from eight starts
// 0.3 m / 3 deg off on every axis, and the small_gicp scan pair against its reference. Every
// match either lands within 5 cm / 0.5 deg or says degenerate / failed: never ok when off.
#include <cmath>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "estimator/common/lie.hpp"
#include "estimator/io/point_cloud_io.hpp"
#include "tests/support/transform_file.hpp"
#include "estimator/odometry/scan_registration.hpp"
#include "runner/run_config.hpp"

namespace emvlio::odometry {
namespace {

const std::string kReal = EMVLIO_SHARED_DATA_DIR;
const std::string kConfig = std::string(EMVLIO_SOURCE_DIR) + "/config";
constexpr double kDeg = M_PI / 180.0;

runner::RunConfig config(const std::string& feature_mode) {
  return runner::load_run_config(kConfig + "/estimator.yaml", kConfig + "/rigs/ncd_multi.yaml",
                                 {"lidar.features.mode=" + feature_mode});
}

common::LidarScan read_scan(const std::string& path) {
  common::LidarScan s;
  s.points = io::read_point_cloud(path).points;
  return s;
}

// Every `step`-th ring of the 128, renumbered, and the rig's vertical extent shrunk to match
// (evenly spaced rings, as the OS0-128's are to within a fraction of a degree).
common::LidarScan decimate(const common::LidarScan& scan, int step, common::RigParams& rig) {
  common::LidarScan out;
  for (const auto& p : scan.points)
    if (p.ring % step == 0) {
      out.points.push_back(p);
      out.points.back().ring = static_cast<std::uint16_t>(p.ring / step);
    }
  const int rings = rig.lidar.rings;
  const double spacing = (rig.lidar.vertical_fov_max_rad - rig.lidar.vertical_fov_min_rad) / (rings - 1);
  rig.lidar.rings = rings / step;
  rig.lidar.vertical_fov_max_rad = rig.lidar.vertical_fov_min_rad + (rig.lidar.rings - 1) * step * spacing;
  return out;
}

struct Error {
  double m, rad;
};
Error error_of(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return {(a.translation() - b.translation()).norm(), common::rotation_angle(a.linear().transpose() * b.linear())};
}

// Eight starts at the corners of the +-0.3 m / +-3 deg box around `truth`, signs drawn per axis.
std::vector<Eigen::Isometry3d> starts_around(const Eigen::Isometry3d& truth) {
  std::mt19937 rng(16);
  std::vector<Eigen::Isometry3d> out;
  for (int i = 0; i < 8; ++i) {
    common::Vector6d d;
    for (int k = 0; k < 6; ++k) d(k) = (rng() & 1 ? 1.0 : -1.0) * (k < 3 ? 0.3 : 3.0 * kDeg);
    Eigen::Isometry3d g = truth;
    g.translation() += d.head<3>();
    g.linear() = common::so3_exp(d.tail<3>()) * truth.linear();
    out.push_back(g);
  }
  return out;
}

struct Tally {
  int ok_on = 0, ok_off = 0, flagged = 0;  // flagged: degenerate or failed
  std::string first_flag;                   // the first flagged match's verdict and reason
};

Tally register_from_starts(const common::LidarScan& target, const common::LidarScan& source,
                           const runner::RunConfig& cfg, const Eigen::Isometry3d& truth) {
  Tally t;
  for (const auto& guess : starts_around(truth)) {
    const ScanRegistration r = register_scans(target, source, cfg.rig, cfg.estimator, guess);
    const Error e = error_of(r.T_target_source, truth);
    const bool on = e.m < 0.05 && e.rad < 0.5 * kDeg;
    if (r.match.status != registration::ScanMatchStatus::kOk) {
      if (t.flagged++ == 0)
        t.first_flag = std::string(registration::scan_match_status_name(r.match.status)) + " " + r.match.failure;
    } else {
      ++(on ? t.ok_on : t.ok_off);
    }
  }
  return t;
}

class DecimatedOusterFrame : public ::testing::TestWithParam<std::tuple<int, const char*>> {};

TEST_P(DecimatedOusterFrame, MatchedToItselfIsAccurateOrFlagged) {
  const std::string path = kReal + "/ouster_os0_128/frame_0000.pcd";
  if (!std::ifstream(path)) GTEST_SKIP() << "no real data at " << path;
  const auto [step, mode] = GetParam();
  runner::RunConfig cfg = config(mode);
  const common::LidarScan scan = decimate(read_scan(path), step, cfg.rig);
  const Tally t = register_from_starts(scan, scan, cfg, Eigen::Isometry3d::Identity());
  std::printf("OS0-128 / %d rings, %s: %d ok and on, %d flagged (%s), %d ok but off\n", 128 / step,
              mode, t.ok_on, t.flagged, t.first_flag.c_str(), t.ok_off);
  EXPECT_EQ(t.ok_off, 0) << "a match that is off was reported ok";
  // Down to 32 rings the matches must really work, not only be flagged (the absolute
  // eigenvalue test of LIO-SAM left 32-beam Ouster frames 0-1 of 8 from such starts).
  if (step <= 4) {
    EXPECT_EQ(t.ok_on, 8);
  }
}

INSTANTIATE_TEST_SUITE_P(RingsAndModes, DecimatedOusterFrame,
                         ::testing::Combine(::testing::Values(1, 2, 4, 8), ::testing::Values("loam", "all_planar")));

TEST(ScanPairRegistration, ReproducesTheReferenceAndIsNeverOkWhenOff) {
  const std::string dir = kReal + "/scan_pair";
  if (!std::ifstream(dir + "/source.ply")) GTEST_SKIP() << "no real data at " << dir;
  const Eigen::Isometry3d truth = testing::read_transform_file(dir + "/T_target_source.txt");
  const common::LidarScan target = read_scan(dir + "/target.ply"), source = read_scan(dir + "/source.ply");
  for (const char* mode : {"loam", "all_planar"}) {
    const runner::RunConfig cfg = config(mode);
    const ScanRegistration r = register_scans(target, source, cfg.rig, cfg.estimator);  // from identity
    const Error e = error_of(r.T_target_source, truth);
    std::printf("scan pair, %s, from identity: %s, %.4f m, %.3f deg\n", mode,
                registration::scan_match_status_name(r.match.status), e.m, e.rad / kDeg);
    if (std::string(mode) == "loam") {
      EXPECT_EQ(r.match.status, registration::ScanMatchStatus::kOk) << r.match.failure;
      EXPECT_LT(e.m, 0.05);
      EXPECT_LT(e.rad, 0.5 * kDeg);
    }
    const Tally t = register_from_starts(target, source, cfg, truth);
    std::printf("scan pair, %s, 8 starts: %d ok and on, %d flagged, %d ok but off\n", mode, t.ok_on,
                t.flagged, t.ok_off);
    EXPECT_EQ(t.ok_off, 0) << mode;
  }
}

TEST(ScanPairRegistration, UnrelatedScansFail) {
  const std::string a = kReal + "/scan_pair/target.ply", b = kReal + "/ouster_os0_128/frame_0000.pcd";
  if (!std::ifstream(a) || !std::ifstream(b)) GTEST_SKIP() << "no real data at " << kReal;
  const runner::RunConfig cfg = config("loam");
  const ScanRegistration ab = register_scans(read_scan(a), read_scan(b), cfg.rig, cfg.estimator);
  const ScanRegistration ba = register_scans(read_scan(b), read_scan(a), cfg.rig, cfg.estimator);
  EXPECT_EQ(ab.match.status, registration::ScanMatchStatus::kFailed);
  EXPECT_EQ(ba.match.status, registration::ScanMatchStatus::kFailed);
  EXPECT_FALSE(ab.match.failure.empty());
}

}  // namespace
}  // namespace emvlio::odometry
