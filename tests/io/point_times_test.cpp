// Rings and times derived for clouds without those fields (issue #16, deliver 3), checked
// against a real Ouster OS0-128 frame that has both (its own t and ring are the oracle), and
// against the refusal of a cloud that is not in firing order.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "estimator/io/config.hpp"
#include "estimator/io/point_cloud_io.hpp"
#include "estimator/io/point_times.hpp"

namespace emvlio::io {
namespace {

const std::string kFrame = std::string(EMVLIO_SHARED_DATA_DIR) + "/ouster_os0_128/frame_0000.pcd";

common::LidarParams os0_lidar() {
  return load_params_file<common::RigParams>(std::string(EMVLIO_SOURCE_DIR) + "/config/rigs/ouster_os0_128.yaml").lidar;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

std::vector<double> time_errors_ms(const std::vector<common::LidarPoint>& truth,
                                   const std::vector<common::LidarPoint>& derived) {
  std::vector<double> e;
  for (std::size_t i = 0; i < truth.size(); ++i)
    e.push_back(std::abs(derived[i].time_offset_ns - truth[i].time_offset_ns) * 1e-6);
  return e;
}

TEST(PointTimes, TimesFromAzimuthMatchTheRealOusterTimes) {
  if (!std::ifstream(kFrame)) GTEST_SKIP() << "no real data at " << kFrame;
  const auto truth = read_pcd(kFrame).points;
  auto derived = truth;
  for (auto& p : derived) p.time_offset_ns = 0;
  const AzimuthTiming timing = assign_times_from_azimuth(derived, 10.0);
  EXPECT_EQ(timing.direction, -1) << "Ouster turns clockwise: azimuth falls with time";
  const auto e = time_errors_ms(truth, derived);
  std::printf("times from azimuth, rings from the file: median %.3f ms, p99 %.3f ms, max %.3f ms, in order %.4f\n",
              quantile(e, 0.5), quantile(e, 0.99), quantile(e, 1.0), timing.in_order_fraction);
  EXPECT_LT(quantile(e, 0.5), 0.5);  // of a 100 ms scan
  EXPECT_LT(quantile(e, 0.99), 2.0);
  EXPECT_GT(timing.in_order_fraction, 0.99);
}

TEST(PointTimes, WithoutRingAndTimeFieldsBothAreRecovered) {
  if (!std::ifstream(kFrame)) GTEST_SKIP() << "no real data at " << kFrame;
  const auto truth = read_pcd(kFrame).points;
  auto derived = truth;
  for (auto& p : derived) p.time_offset_ns = 0, p.ring = 0;
  assign_rings_from_elevation(derived, os0_lidar());
  // Ouster numbers its rings from the top; the rig's table is lowest first.
  std::size_t same_ring = 0, next_ring = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const int d = std::abs(int(derived[i].ring) - (127 - int(truth[i].ring)));
    same_ring += d == 0;
    next_ring += d <= 1;
  }
  const double ring_agreement = static_cast<double>(same_ring) / static_cast<double>(truth.size());
  const double within_one = static_cast<double>(next_ring) / static_cast<double>(truth.size());
  assign_times_from_azimuth(derived, 10.0);
  const auto e = time_errors_ms(truth, derived);
  std::printf("rings from elevation: %.4f agree, %.4f within one ring; times: median %.3f ms, p99 %.3f ms\n",
              ring_agreement, within_one, quantile(e, 0.5), quantile(e, 0.99));
  // The rig spreads 128 rings evenly over +-45 deg; the sensor's beams are not quite even, so
  // a derived ring mixes neighbouring beams and their azimuth offsets: times stay within a few
  // milliseconds of a 100 ms scan (a beam table from the sensor's metadata would do better).
  EXPECT_GT(ring_agreement, 0.7);
  EXPECT_GT(within_one, 0.9);
  EXPECT_LT(quantile(e, 0.5), 0.5);
  EXPECT_LT(quantile(e, 0.99), 5.0);
}

TEST(PointTimes, ACloudOutOfFiringOrderIsRefused) {
  if (!std::ifstream(kFrame)) GTEST_SKIP() << "no real data at " << kFrame;
  auto points = read_pcd(kFrame).points;
  std::mt19937 rng(7);
  std::shuffle(points.begin(), points.end(), rng);
  EXPECT_THROW(assign_times_from_azimuth(points, 10.0), std::runtime_error);
}

// A synthetic counter-clockwise sensor, ring by ring, each ring starting a little before the
// common start (beam azimuth offsets): times are exact to the azimuth step, none wrapped to
// the scan's end.
TEST(PointTimes, CounterClockwiseRingByRingWithBeamOffsets) {
  std::vector<common::LidarPoint> points, truth;
  const int columns = 512;
  for (int ring = 0; ring < 16; ++ring) {
    const double offset = 0.03 * ((ring % 4) - 1.5);  // rad, +-2.6 deg
    for (int c = 0; c < columns; ++c) {
      const double a = 1.0 + offset + 6.283185307179586 * c / columns;
      common::LidarPoint p;
      p.x = static_cast<float>(10 * std::cos(a));
      p.y = static_cast<float>(10 * std::sin(a));
      p.ring = static_cast<std::uint16_t>(ring);
      p.time_offset_ns = static_cast<std::int32_t>(std::lround(1e8 * c / columns));
      truth.push_back(p);
      p.time_offset_ns = 0;
      points.push_back(p);
    }
  }
  const AzimuthTiming timing = assign_times_from_azimuth(points, 10.0);
  EXPECT_EQ(timing.direction, 1);
  const auto e = time_errors_ms(truth, points);
  // Listed ring after ring, a beam's azimuth offset cannot be told from time: what is left is
  // each ring's offset from the median ring's (at most 0.06 rad here: 0.95 ms), and no point
  // wrapped to the scan's end (that would be ~100 ms).
  EXPECT_LT(quantile(e, 1.0), 0.96);
}

// Every shipped rig (the real-sensor presets of issue #16 among them) bins a point at each of
// its rings' elevations, a quarter of the way to the next ring, back into that ring: tables
// ascending, one angle per ring, no two rings closer than the binning can tell.
TEST(PointTimes, ShippedRigsBinEachRingsElevationIntoThatRing) {
  int rigs = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(EMVLIO_SOURCE_DIR) + "/config/rigs")) {
    const common::LidarParams lidar = load_params_file<common::RigParams>(e.path().string()).lidar;
    const std::vector<double> table = lidar.ring_elevations_rad();
    ASSERT_EQ(static_cast<int>(table.size()), lidar.rings) << e.path();
    EXPECT_TRUE(std::is_sorted(table.begin(), table.end())) << e.path();
    for (int r = 0; r < lidar.rings; ++r) {
      const auto k = static_cast<std::size_t>(r);
      const double up = r + 1 < lidar.rings ? 0.25 * (table[k + 1] - table[k]) : 0.0;
      EXPECT_EQ(common::LidarParams::nearest_ring(table, table[k] + up), r) << e.path() << " ring " << r;
    }
    ++rigs;
  }
  EXPECT_GE(rigs, 15);
}

}  // namespace
}  // namespace emvlio::io
