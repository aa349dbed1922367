#pragma once
// The map that scan-to-map matching searches. Two implementations (map_params.hpp): the
// incremental ikd-Tree and the static kd-tree rebuilt per scan that LIO-SAM uses.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "estimator/common/point.hpp"

namespace emvlio::map {

using common::Point;
using common::PointVector;

struct Neighbor {
  Point point;
  float squared_distance = 0.f;
};

// An axis-aligned box [min, max], bounds included. The default box is empty.
struct Box {
  Point min = Point::Constant(std::numeric_limits<float>::infinity());
  Point max = Point::Constant(-std::numeric_limits<float>::infinity());

  bool empty() const { return (min.array() > max.array()).any(); }
  bool contains(const Point& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
};

// The order every implementation returns neighbours in: by squared distance, ties broken by
// the point's coordinates (x, then y, then z), so results do not depend on the structure.
inline bool neighbor_less(const Neighbor& a, const Neighbor& b) {
  if (a.squared_distance != b.squared_distance) return a.squared_distance < b.squared_distance;
  if (a.point.x() != b.point.x()) return a.point.x() < b.point.x();
  if (a.point.y() != b.point.y()) return a.point.y() < b.point.y();
  return a.point.z() < b.point.z();
}

class NearestNeighborMap {
 public:
  virtual ~NearestNeighborMap() = default;

  // Adds points (world frame); an implementation may downsample on insertion.
  virtual void insert(const PointVector& points) = 0;
  // Replaces the whole map (the kd-tree baseline's per-scan rebuild from nearby keyframes).
  virtual void rebuild(const PointVector& points) = 0;
  // Removes every point inside the axis-aligned box [min, max].
  virtual void remove_box(const Point& min, const Point& max) = 0;

  // Up to k nearest neighbours within max_distance, nearest first. Appends nothing when the
  // map is empty. `out` is reused by the caller to avoid allocation per query.
  // (`out` is cleared first; a neighbour at exactly max_distance is included; ties are
  // ordered by neighbor_less.)
  virtual void knn(const Point& query, int k, float max_distance,
                   std::vector<Neighbor>& out) const = 0;

  // Every point within radius of query (bounds included), ordered by neighbor_less; `out` is
  // cleared first. The default scans points(); implementations override it.
  virtual void radius_search(const Point& query, float radius, std::vector<Neighbor>& out) const {
    out.clear();
    const float r2 = radius * radius;
    for (const Point& p : points()) {
      const float d2 = (p - query).squaredNorm();
      if (d2 <= r2) out.push_back({p, d2});
    }
    std::sort(out.begin(), out.end(), neighbor_less);
  }

  virtual std::size_t size() const = 0;
  virtual std::size_t memory_bytes() const = 0;
  // CPU time [ns] spent so far on threads of the map's own (the ikd-Tree's rebuild worker),
  // for the LIO's CPU accounting; 0 for a map that does all its work in the caller's thread.
  virtual std::int64_t background_cpu_ns() const { return 0; }
  // Every point currently in the map (for snapshots and map.pcd).
  virtual PointVector points() const = 0;
};

}  // namespace emvlio::map
