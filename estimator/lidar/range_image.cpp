#include "estimator/lidar/range_image.hpp"

#include <algorithm>
#include <cmath>

namespace emvlio::lidar {
namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr double kPi = kTwoPi / 2;

// atan(t) / t as a polynomial in s = t^2 on t in [0, 1]: Chebyshev interpolation at seven
// nodes, written out in powers of s (computed for this project; error < 4.2e-7 rad after the
// factor t). Horner keeps the dependency chain short, which is what the time is.
double atan_ratio(double s) {
  static constexpr double c[] = {0.9999992255890994,  -0.33325678039737955, 0.1987204026837187,
                                 -0.13447864058730982, 0.08312645301807566, -0.036360430867554375,
                                 0.007648353930091746};
  double r = c[6];
  for (int j = 5; j >= 0; --j) r = r * s + c[j];
  return r;
}

// atan2(y, x) within 4.2e-7 rad for finite, not both zero, arguments: one division and a
// polynomial, several times cheaper than libm's correctly rounded atan2.
double approx_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double lo = std::min(ax, ay), hi = std::max(ax, ay);
  const double t = lo / hi;
  double a = t * atan_ratio(t * t);
  if (ay > ax) a = kPi / 2 - a;
  if (x < 0.0) a = kPi - a;
  return std::signbit(y) ? -a : a;
}

// The reference: the column of azimuth atan2(y, x) + pi in bins of 2 pi / cols.
int exact_column(double x, double y, int cols) {
  return static_cast<int>((std::atan2(y, x) + kTwoPi / 2) * cols / kTwoPi);
}

// Azimuths this close to a bin boundary are decided by exact_column: over twice the
// approximation's error.
constexpr double kAzimuthGuard_rad = 1e-6;
}  // namespace

int azimuth_column(float x, float y, int cols) {
  const double dx = x, dy = y;
  int c;
  const double hi = std::max(std::abs(dx), std::abs(dy));
  if (!(hi > 0.0) || !std::isfinite(hi)) {
    c = exact_column(dx, dy, cols);
  } else {
    const double per_rad = cols / kTwoPi;
    const double u = (approx_atan2(dy, dx) + kPi) * per_rad;
    const double frac = u - std::floor(u), guard = kAzimuthGuard_rad * per_rad;
    c = frac < guard || frac > 1.0 - guard ? exact_column(dx, dy, cols) : static_cast<int>(u);
  }
  return c >= cols ? c - cols : (c < 0 ? 0 : c);
}

void RangeImage::configure(const common::LidarParams& lidar) {
  rows_ = lidar.rings;
  cols_ = lidar.columns;
  min_range_ = static_cast<float>(lidar.min_range_m);
  max_range_ = static_cast<float>(lidar.max_range_m);
  elevations_ = lidar.ring_elevations_rad();
  const auto n = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
  range_.assign(n, 0.f);
  index_.assign(n, -1);
  xyz_.assign(n, Eigen::Vector3f::Zero());
}

int RangeImage::column_of(float x, float y) const { return azimuth_column(x, y, cols_); }

// Decides the ring order from the data: the mean elevation of the first ring against the last
// (sensors disagree: the simulator counts from the bottom, Ouster from the top).
bool RangeImage::ring_zero_is_top(const std::vector<common::LidarPoint>& points) const {
  double sum_first = 0.0, sum_last = 0.0;
  int n_first = 0, n_last = 0;
  const int last = rows_ - 1;
  for (const auto& p : points) {
    if (p.ring != 0 && p.ring != last) continue;
    const double r = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
    if (!(r > 0.0)) continue;
    if (p.ring == 0) {
      sum_first += p.z / r;
      ++n_first;
    } else {
      sum_last += p.z / r;
      ++n_last;
    }
  }
  if (n_first == 0 || n_last == 0) return false;  // also: no ring field (all zero)
  return sum_first / n_first > sum_last / n_last;
}

int RangeImage::row_of(const common::LidarPoint& p, bool ring_zero_is_top) const {
  if (use_ring_field_ && p.ring < rows_) return ring_zero_is_top ? rows_ - 1 - p.ring : p.ring;
  // No usable ring field: the nearest rig elevation.
  const double elevation = std::atan2(double(p.z), std::hypot(double(p.x), double(p.y)));
  return common::LidarParams::nearest_ring(elevations_, elevation);
}

void RangeImage::project(const std::vector<common::LidarPoint>& points) {
  std::fill(range_.begin(), range_.end(), 0.f);
  std::fill(index_.begin(), index_.end(), -1);
  displaced_.clear();
  valid_count_ = collisions_ = out_of_range_ = 0;
  if (rows_ == 0) return;
  // A scan without ring fields (all zero) is binned by elevation.
  use_ring_field_ = rows_ == 1 || std::any_of(points.begin(), points.end(),
                                              [](const common::LidarPoint& p) { return p.ring != 0; });
  const bool flip = use_ring_field_ && ring_zero_is_top(points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    const float r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    if (!std::isfinite(r) || r < min_range_ || r > max_range_) {
      ++out_of_range_;
      continue;
    }
    const int px = pixel(row_of(p, flip), column_of(p.x, p.y));
    const auto u = static_cast<std::size_t>(px);
    if (index_[u] >= 0) {
      ++collisions_;
      if (range_[u] <= r) {  // the nearer point wins; ties keep the earlier one
        displaced_.push_back({px, Eigen::Vector3f(p.x, p.y, p.z), r});
        continue;
      }
      displaced_.push_back({px, xyz_[u], range_[u]});
    } else {
      ++valid_count_;
    }
    range_[u] = r;
    index_[u] = static_cast<std::int32_t>(i);
    xyz_[u] = Eigen::Vector3f(p.x, p.y, p.z);
  }
}

}  // namespace emvlio::lidar
