#pragma once
// Exact k-nearest neighbours across the iterations of one scan match, with far fewer map
// searches. Between two iterations a scan point moves by a few centimetres, and its k nearest
// map points rarely change. Each point keeps the candidates of its last real search: the
// k + extra nearest within max_distance + margin of the position c it was searched at. No map
// point outside that list is nearer to c than R (the last candidate's distance, or
// max_distance + margin when fewer were found), so none is nearer to a new position q than
// R - |q - c| (triangle inequality). When the k-th nearest candidate at q is nearer than that
// (or, with fewer than k, max_distance is), the candidates hold the answer and the map is not
// searched: the result is the very list map.knn would give (same points, same order, same
// squared distances, both computed as (p - q).squaredNorm() in float). Otherwise the point is
// searched again. The cache also tells whether a point's neighbours are the ones of its
// previous query, so the matcher can keep that point's line or plane fit.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "estimator/map/nearest_neighbor_map.hpp"

namespace emvlio::registration {

struct NeighborCacheParams {
  int extra = 3;         // candidates kept beyond k
  float margin_m = 0.1f;  // candidate radius beyond max_distance
};

class NeighborCache {
 public:
  // Starts a match of `points` query points, each wanting k neighbours within max_distance.
  void reset(std::size_t points, int k, float max_distance, NeighborCacheParams params);

  // Exactly map.knn(q, k, max_distance, out) for query point i. Returns true when `out` equals
  // what the previous call for point i returned (false on the first call).
  bool nearest(std::size_t i, const map::NearestNeighborMap& map, const map::Point& q,
               std::vector<map::Neighbor>& out);

  std::int64_t map_searches() const { return map_searches_; }  // since reset
  std::int64_t reuses() const { return reuses_; }              // answered from candidates

 private:
  struct Entry {
    map::Point center = map::Point::Zero();
    float radius = -1.f;  // < 0: never searched
    std::uint32_t candidates = 0;
    std::uint32_t previous = 0;  // size of the previous answer + 1; 0 before the first
  };

  bool answer_from_candidates(const Entry& e, const map::Point& q, std::size_t i,
                              std::vector<map::Neighbor>& out);
  void search(Entry& e, std::size_t i, const map::NearestNeighborMap& map, const map::Point& q);
  bool same_as_previous(Entry& e, std::size_t i, const std::vector<map::Neighbor>& out);

  std::size_t k_ = 0, stride_ = 0;
  float max_distance_ = 0.f, max2_ = 0.f, search_radius_ = 0.f;
  std::vector<Entry> entries_;
  std::vector<map::Point> candidates_;  // stride_ per point
  std::vector<map::Point> previous_;    // k_ per point: the last answer
  std::vector<map::Neighbor> scratch_;
  std::int64_t map_searches_ = 0, reuses_ = 0;
};

}  // namespace emvlio::registration
