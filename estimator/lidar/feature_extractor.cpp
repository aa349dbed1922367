#include "estimator/lidar/feature_extractor.hpp"

#include <algorithm>
#include <cmath>

namespace emvlio::lidar {
namespace {
constexpr std::size_t kHalfWindow = 5;  // LOAM's +-5 neighbours
}

void FeatureExtractor::gather(const RangeImage& image, const NoiseRemoval& kept) {
  points_.clear();
  range_.clear();
  column_.clear();
  ring_begin_.clear();
  ring_end_.clear();
  for (int r = 0; r < image.rows(); ++r) {
    ring_begin_.push_back(points_.size());
    for (int c = 0; c < image.cols(); ++c) {
      const int px = image.pixel(r, c);
      if (!image.valid(px) || !kept.kept(px)) continue;
      points_.push_back(image.point(px));
      range_.push_back(image.range(px));
      column_.push_back(c);
    }
    ring_end_.push_back(points_.size());
  }
}

// The curvature compares a point with its +-5 neighbours along the ring, which is only a
// surface property when they are neighbouring beams. Across a gap of missing returns (grazing
// dropouts, removed noise) the window spans a wide arc and the "curvature" measures the gap:
// such edges move with the sensor (in a corridor they sit where the walls turn grazing) and
// hold scan matching back along the corridor, so they are not candidates.
bool FeatureExtractor::window_is_contiguous(std::size_t i) const {
  const int span = column_[i + kHalfWindow] - column_[i - kHalfWindow];  // columns rise along a ring
  return span <= static_cast<int>(2 * kHalfWindow) + params_.occlusion_max_column_gap;
}

void FeatureExtractor::compute_curvature() {
  const std::size_t n = points_.size();
  curvature_.assign(n, 0.f);
  picked_.assign(n, 0);
  label_.assign(n, 0);
  for (std::size_t ring = 0; ring < ring_begin_.size(); ++ring) {
    const std::size_t b = ring_begin_[ring], e = ring_end_[ring];
    for (std::size_t i = b; i < e; ++i) {
      if (i < b + kHalfWindow || i + kHalfWindow >= e || !window_is_contiguous(i)) {
        picked_[i] = 1;  // no full window: never a feature candidate (still planar)
        continue;
      }
      float diff = -10.f * range_[i];
      for (std::size_t j = 1; j <= kHalfWindow; ++j) diff += range_[i - j] + range_[i + j];
      curvature_[i] = diff * diff;
    }
  }
}

void FeatureExtractor::mark_unreliable() {
  const float occlusion = static_cast<float>(params_.occlusion_depth_m);
  const float ratio = static_cast<float>(params_.parallel_beam_ratio);
  for (std::size_t ring = 0; ring < ring_begin_.size(); ++ring) {
    const std::size_t b = ring_begin_[ring], e = ring_end_[ring];
    if (e - b < 2 * kHalfWindow + 2) continue;
    for (std::size_t i = b + kHalfWindow; i + kHalfWindow + 1 < e; ++i) {
      // Occlusion: the farther side of a depth jump sees a surface that may be hidden next scan.
      if (std::abs(column_[i + 1] - column_[i]) < params_.occlusion_max_column_gap) {
        if (range_[i] - range_[i + 1] > occlusion) {
          for (std::size_t j = 0; j <= kHalfWindow; ++j) picked_[i - j] = 1;
        } else if (range_[i + 1] - range_[i] > occlusion) {
          for (std::size_t j = 1; j <= kHalfWindow + 1; ++j) picked_[i + j] = 1;
        }
      }
      // Parallel beam: the range changes a lot on both sides.
      const float d1 = std::abs(range_[i - 1] - range_[i]);
      const float d2 = std::abs(range_[i + 1] - range_[i]);
      if (d1 > ratio * range_[i] && d2 > ratio * range_[i]) picked_[i] = 1;
    }
  }
}

void FeatureExtractor::mark_neighbours(std::size_t i) {
  picked_[i] = 1;
  for (std::size_t l = 1; l <= kHalfWindow && i + l < points_.size(); ++l) {
    if (std::abs(column_[i + l] - column_[i + l - 1]) > params_.occlusion_max_column_gap) break;
    picked_[i + l] = 1;
  }
  for (std::size_t l = 1; l <= kHalfWindow && l <= i; ++l) {
    if (std::abs(column_[i - l] - column_[i - l + 1]) > params_.occlusion_max_column_gap) break;
    picked_[i - l] = 1;
  }
}

void FeatureExtractor::select_in_ring(std::size_t b, std::size_t e) {
  if (e - b < 2 * kHalfWindow + 1) return;
  const std::size_t sb = b + kHalfWindow, se = e - kHalfWindow;  // [sb, se) has full windows
  const std::size_t sectors = static_cast<std::size_t>(params_.sectors);
  for (std::size_t s = 0; s < sectors; ++s) {
    const std::size_t lo = sb + (se - sb) * s / sectors;
    const std::size_t hi = sb + (se - sb) * (s + 1) / sectors;
    order_.clear();  // only edge candidates: the rest can never be picked as edges
    for (std::size_t i = lo; i < hi; ++i)
      if (curvature_[i] > params_.edge_threshold && !picked_[i])
        order_.push_back(static_cast<std::uint32_t>(i));
    // Sharpest first; index breaks ties so the result never depends on the sort.
    std::sort(order_.begin(), order_.end(), [this](std::uint32_t a, std::uint32_t c) {
      return curvature_[a] != curvature_[c] ? curvature_[a] > curvature_[c] : a < c;
    });
    int edges = 0;
    for (std::uint32_t i : order_) {
      if (curvature_[i] <= params_.edge_threshold || edges >= params_.max_edges_per_sector) break;
      if (picked_[i]) continue;
      label_[i] = 1;
      ++edges;
      mark_neighbours(i);
    }
  }
}

void FeatureExtractor::extract(const RangeImage& image, const NoiseRemoval& kept,
                               const Eigen::Isometry3d& T_imu_lidar, FeatureCloud& out) {
  out.clear();
  gather(image, kept);
  edges_raw_.clear();
  planar_raw_.clear();
  const Eigen::Matrix3f R = T_imu_lidar.linear().cast<float>();
  const Eigen::Vector3f t = T_imu_lidar.translation().cast<float>();
  if (params_.mode == FeatureMode::kAllPlanar) {
    for (const auto& p : points_) planar_raw_.push_back(R * p + t);
  } else {
    compute_curvature();
    mark_unreliable();
    for (std::size_t ring = 0; ring < ring_begin_.size(); ++ring)
      select_in_ring(ring_begin_[ring], ring_end_[ring]);
    for (std::size_t i = 0; i < points_.size(); ++i)
      (label_[i] == 1 ? edges_raw_ : planar_raw_).push_back(R * points_[i] + t);
  }
  keep_displaced(image, R, t);
  voxel_.apply(edges_raw_, static_cast<float>(params_.edge_leaf_m), out.edges);
  downsample_planar(out);
}

// A point that lost its pixel to a nearer one is kept for matching (issue #16: KITTI's
// HDL-64E in a 2048-column image loses 8 % of its points so) when its pixel's point is kept and
// planar and the two ranges agree within displaced_max_range_ratio: then both lie on one
// surface. Behind an edge or across a depth jump it is dropped, as before.
void FeatureExtractor::keep_displaced(const RangeImage& image, const Eigen::Matrix3f& R,
                                      const Eigen::Vector3f& t) {
  displaced_kept_ = 0;
  if (params_.displaced_max_range_ratio <= 0.0 || image.displaced().empty()) return;
  // Where each kept pixel's point is in points_ (only scans with collisions pay for the map).
  point_of_pixel_.assign(static_cast<std::size_t>(image.rows()) * static_cast<std::size_t>(image.cols()), -1);
  for (std::size_t r = 0; r < ring_begin_.size(); ++r)
    for (std::size_t i = ring_begin_[r]; i < ring_end_[r]; ++i)
      point_of_pixel_[static_cast<std::size_t>(image.pixel(static_cast<int>(r), column_[i]))] =
          static_cast<std::int32_t>(i);
  const bool all_planar = params_.mode == FeatureMode::kAllPlanar;
  for (const auto& d : image.displaced()) {
    const std::int32_t i = point_of_pixel_[static_cast<std::size_t>(d.pixel)];
    if (i < 0 || (!all_planar && label_[static_cast<std::size_t>(i)] == 1)) continue;
    const float winner = range_[static_cast<std::size_t>(i)];
    if (std::abs(d.range - winner) > params_.displaced_max_range_ratio * winner) continue;
    planar_raw_.push_back(R * d.xyz + t);
    ++displaced_kept_;
  }
}

// The planar leaf, halved while the scene is too sparse for it (FeatureParams).
void FeatureExtractor::downsample_planar(FeatureCloud& out) {
  planar_leaf_used_ = params_.planar_leaf_m;
  voxel_.apply(planar_raw_, static_cast<float>(planar_leaf_used_), out.planar);
  const auto enough = static_cast<std::size_t>(params_.min_feature_points);
  for (int k = 0; k < params_.max_planar_leaf_halvings && planar_leaf_used_ > 0.0 &&
                  out.edges.size() + out.planar.size() < enough &&
                  out.planar.size() < planar_raw_.size();
       ++k) {
    planar_leaf_used_ *= 0.5;
    voxel_.apply(planar_raw_, static_cast<float>(planar_leaf_used_), out.planar);
  }
}

}  // namespace emvlio::lidar
