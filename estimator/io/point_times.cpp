#include "estimator/io/point_times.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace emvlio::io {

namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kNearStart = 0.1;       // of a turn: where order decides the side of the start
constexpr double kSmallStep_rad = 0.2;   // consecutive points this close are neighbours in a ring
constexpr double kMinInOrder = 0.9;

// Runs of this many consecutive points hold every ring at one moment when the file lists the
// scan column by column (column_major, ring_time_corrections_ns).
std::size_t block_size(std::size_t ring_count) { return std::max<std::size_t>(16, 2 * ring_count); }

double azimuth(const common::LidarPoint& p) { return std::atan2(double(p.y), double(p.x)); }

double wrap_pi(double a) { return a - kTwoPi * std::floor((a + kTwoPi / 2) / kTwoPi); }

std::vector<std::vector<std::size_t>> indices_by_ring(const std::vector<common::LidarPoint>& points) {
  std::vector<std::vector<std::size_t>> rings;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].ring >= rings.size()) rings.resize(points[i].ring + 1u);
    rings[points[i].ring].push_back(i);
  }
  return rings;
}

int rotation_direction(const std::vector<common::LidarPoint>& points,
                       const std::vector<std::vector<std::size_t>>& rings) {
  std::size_t rising = 0, falling = 0;
  for (const auto& ring : rings)
    for (std::size_t k = 1; k < ring.size(); ++k) {
      const double d = wrap_pi(azimuth(points[ring[k]]) - azimuth(points[ring[k - 1]]));
      if (std::abs(d) >= kSmallStep_rad || d == 0.0) continue;
      (d > 0 ? rising : falling) += 1;
    }
  return falling > rising ? -1 : 1;
}

double start_azimuth(const std::vector<common::LidarPoint>& points,
                     const std::vector<std::vector<std::size_t>>& rings) {
  double s = 0.0, c = 0.0;
  for (const auto& ring : rings) {
    if (ring.empty()) continue;
    const double a = azimuth(points[ring.front()]);
    s += std::sin(a);
    c += std::cos(a);
  }
  return std::atan2(s, c);
}

// The fraction of a turn since the start, in [-kNearStart, 1 + kNearStart]; `place` in [0, 1)
// is where the point comes in its ring's order and decides the side for points near the start.
// Not clamped: the ring corrections below need the true side of the start.
double turn_fraction(double a, double start, int direction, double place) {
  double f = direction * (a - start) / kTwoPi;
  f -= std::floor(f);
  if (f > 1.0 - kNearStart && place < 0.5) return f - 1.0;  // just before the start: a beam offset
  if (f < kNearStart && place >= 0.5) return f + 1.0;       // a full turn on: the scan's end
  return f;
}

double median_of(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// True when the file lists the scan column by column: then a run of 2 x rings points holds
// points of more than a quarter of the rings (listed ring by ring, one or two).
bool column_major(const std::vector<common::LidarPoint>& points, std::size_t ring_count) {
  const std::size_t run = block_size(ring_count);
  std::size_t runs = 0, mixed = 0;
  std::vector<char> seen(ring_count, 0);
  for (std::size_t start = 0; start + run <= points.size(); start += run) {
    std::fill(seen.begin(), seen.end(), 0);
    std::size_t distinct = 0;
    for (std::size_t i = start; i < start + run; ++i) distinct += seen[points[i].ring]++ == 0;
    ++runs;
    mixed += distinct * 4 > ring_count;
  }
  return runs > 0 && mixed * 2 > runs;
}

// Each ring's constant time error (its beams' azimuth offset, seen as time): the median, over
// the ring, of a point's time minus the median time of its block of the file order. Where the
// file lists points column by column (Ouster, Velodyne firing order) a block holds every ring
// at one moment, so the difference is the ring's offset; where it lists ring after ring, a
// block is one ring and the correction is zero. Blocks across the scan's seam are skipped.
std::vector<double> ring_time_corrections_ns(const std::vector<common::LidarPoint>& points,
                                             const std::vector<std::vector<std::size_t>>& rings,
                                             double period_ns) {
  const std::size_t block = block_size(rings.size());
  std::vector<double> block_median((points.size() + block - 1) / block, 0.0);
  std::vector<bool> usable(block_median.size(), false);
  std::vector<double> times;
  for (std::size_t b = 0; b < block_median.size(); ++b) {
    times.clear();
    for (std::size_t i = b * block; i < std::min(points.size(), (b + 1) * block); ++i)
      times.push_back(points[i].time_offset_ns);
    const auto [lo, hi] = std::minmax_element(times.begin(), times.end());
    usable[b] = *hi - *lo < 0.25 * period_ns;
    block_median[b] = median_of(times);
  }
  std::vector<double> corrections(rings.size(), 0.0);
  for (std::size_t r = 0; r < rings.size(); ++r) {
    std::vector<double> d;
    for (std::size_t i : rings[r])
      if (usable[i / block]) d.push_back(points[i].time_offset_ns - block_median[i / block]);
    if (d.size() >= 8) corrections[r] = median_of(d);
  }
  return corrections;
}

}  // namespace

void assign_rings_from_elevation(std::vector<common::LidarPoint>& points, const common::LidarParams& lidar) {
  const std::vector<double> elevations = lidar.ring_elevations_rad();
  for (auto& p : points) {
    const double e = std::atan2(double(p.z), std::hypot(double(p.x), double(p.y)));
    p.ring = static_cast<std::uint16_t>(common::LidarParams::nearest_ring(elevations, e));
  }
}

AzimuthTiming assign_times_from_azimuth(std::vector<common::LidarPoint>& points, double rate_hz) {
  AzimuthTiming out;
  if (points.empty()) return out;
  const auto rings = indices_by_ring(points);
  out.direction = rotation_direction(points, rings);
  out.start_azimuth_rad = start_azimuth(points, rings);
  const double period_ns = 1e9 / rate_hz;
  for (const auto& ring : rings)
    for (std::size_t k = 0; k < ring.size(); ++k) {
      auto& p = points[ring[k]];
      const double place = static_cast<double>(k) / static_cast<double>(ring.size());
      const double f = turn_fraction(azimuth(p), out.start_azimuth_rad, out.direction, place);
      p.time_offset_ns = static_cast<std::int32_t>(std::lround(f * period_ns));
    }
  const std::vector<double> corrections = ring_time_corrections_ns(points, rings, period_ns);
  // The corrections leave one shift common to all rings: the scan's first column is at 0. A
  // ring's first point is in it when that ring has a return there (most do; on the real OS0
  // frame rings without one start up to 5 ms late), so the anchor is a low decile of them.
  std::vector<double> firsts;
  for (std::size_t r = 0; r < rings.size(); ++r)
    if (!rings[r].empty()) firsts.push_back(points[rings[r].front()].time_offset_ns - corrections[r]);
  // Listed ring after ring, nothing corrected the beam offsets: their median is the start.
  const std::size_t at = column_major(points, rings.size()) ? firsts.size() / 10 : firsts.size() / 2;
  const auto anchor = firsts.begin() + static_cast<std::ptrdiff_t>(at);
  std::nth_element(firsts.begin(), anchor, firsts.end());
  const double shift = *anchor;
  std::size_t pairs = 0, in_order = 0;
  for (std::size_t r = 0; r < rings.size(); ++r)
    for (std::size_t k = 0; k < rings[r].size(); ++k) {
      auto& p = points[rings[r][k]];
      const double t = std::clamp(p.time_offset_ns - corrections[r] - shift, 0.0, period_ns);
      p.time_offset_ns = static_cast<std::int32_t>(std::lround(t));
      if (k == 0) continue;
      ++pairs;
      if (p.time_offset_ns >= points[rings[r][k - 1]].time_offset_ns) ++in_order;
    }
  out.in_order_fraction = pairs > 0 ? static_cast<double>(in_order) / static_cast<double>(pairs) : 1.0;
  if (out.in_order_fraction < kMinInOrder)
    throw std::runtime_error("the cloud has no per-point time and its points are not in firing order (" +
                             std::to_string(static_cast<int>(100 * out.in_order_fraction)) +
                             " % of consecutive points of a ring follow each other): times cannot be derived");
  return out;
}

}  // namespace emvlio::io
