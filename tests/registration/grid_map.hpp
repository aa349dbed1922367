#pragma once
// An exact, simple NearestNeighborMap for tests: a hash grid whose k-NN scans every cell that
// can hold a point within max_distance. Independent of the map module's trees, so registration
// tests do not depend on them.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "estimator/map/nearest_neighbor_map.hpp"

namespace emvlio::registration::testing {

class GridMap : public map::NearestNeighborMap {
 public:
  explicit GridMap(float cell = 1.0f) : cell_(cell) {}

  void insert(const common::PointVector& points) override {
    for (const auto& p : points) {
      cells_[key(cell_of(p))].push_back(p);
      ++size_;
    }
  }
  void rebuild(const common::PointVector& points) override {
    cells_.clear();
    size_ = 0;
    insert(points);
  }
  void remove_box(const common::Point& min, const common::Point& max) override {
    for (auto& [k, pts] : cells_) {
      const auto before = pts.size();
      pts.erase(std::remove_if(pts.begin(), pts.end(),
                               [&](const common::Point& p) {
                                 return (p.array() >= min.array()).all() &&
                                        (p.array() <= max.array()).all();
                               }),
                pts.end());
      size_ -= before - pts.size();
    }
  }
  void knn(const common::Point& q, int k, float max_distance,
           std::vector<map::Neighbor>& out) const override {
    out.clear();
    const Eigen::Vector3i c = cell_of(q);
    const int reach = static_cast<int>(std::ceil(max_distance / cell_));
    const float max_sq = max_distance * max_distance;
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dz = -reach; dz <= reach; ++dz) {
          const auto it = cells_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells_.end()) continue;
          for (const auto& p : it->second) {
            const float d = (p - q).squaredNorm();
            if (d <= max_sq) out.push_back({p, d});
          }
        }
    auto less = [](const map::Neighbor& a, const map::Neighbor& b) {
      if (a.squared_distance != b.squared_distance) return a.squared_distance < b.squared_distance;
      if (a.point.x() != b.point.x()) return a.point.x() < b.point.x();
      if (a.point.y() != b.point.y()) return a.point.y() < b.point.y();
      return a.point.z() < b.point.z();
    };
    const auto n = std::min<std::size_t>(static_cast<std::size_t>(k), out.size());
    std::partial_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n), out.end(), less);
    out.resize(n);
  }
  std::size_t size() const override { return size_; }
  std::size_t memory_bytes() const override { return size_ * sizeof(common::Point); }
  common::PointVector points() const override {
    common::PointVector all;
    for (const auto& [k, pts] : cells_) all.insert(all.end(), pts.begin(), pts.end());
    return all;
  }

 private:
  Eigen::Vector3i cell_of(const common::Point& p) const {
    return (p / cell_).array().floor().cast<int>();
  }
  static std::int64_t key(const Eigen::Vector3i& c) {
    return (static_cast<std::int64_t>(c.x() + (1 << 20)) << 42) |
           (static_cast<std::int64_t>(c.y() + (1 << 20)) << 21) |
           static_cast<std::int64_t>(c.z() + (1 << 20));
  }
  float cell_;
  std::unordered_map<std::int64_t, common::PointVector> cells_;
  std::size_t size_ = 0;
};

}  // namespace emvlio::registration::testing
