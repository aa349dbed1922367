#include "estimator/registration/neighbor_cache.hpp"

#include <algorithm>
#include <cmath>

namespace emvlio::registration {
namespace {
// Float rounding of the distances (coordinates up to ~1 km) is far below this; the bound only
// has to be conservative, and a centimetre-scale gap decides in practice.
constexpr double kSlack_m = 1e-3;
}  // namespace

void NeighborCache::reset(std::size_t points, int k, float max_distance, NeighborCacheParams params) {
  k_ = static_cast<std::size_t>(std::max(k, 0));
  stride_ = k_ + static_cast<std::size_t>(std::max(params.extra, 0));
  max_distance_ = max_distance;
  max2_ = max_distance * max_distance;  // as the maps compute it
  search_radius_ = max_distance + std::max(params.margin_m, 0.f);
  entries_.assign(points, Entry{});
  candidates_.resize(points * stride_);
  previous_.resize(points * k_);
  map_searches_ = reuses_ = 0;
}

bool NeighborCache::nearest(std::size_t i, const map::NearestNeighborMap& map, const map::Point& q,
                            std::vector<map::Neighbor>& out) {
  Entry& e = entries_[i];
  if (e.radius >= 0.f && answer_from_candidates(e, q, i, out)) {
    ++reuses_;
  } else {
    search(e, i, map, q);
    out.clear();  // the map's own answer, cut to k within max_distance (a prefix: it is sorted)
    for (const auto& nb : scratch_) {
      if (out.size() == k_ || nb.squared_distance > max2_) break;
      out.push_back(nb);
    }
  }
  return same_as_previous(e, i, out);
}

bool NeighborCache::answer_from_candidates(const Entry& e, const map::Point& q, std::size_t i,
                                           std::vector<map::Neighbor>& out) {
  out.clear();
  const map::Point* c = &candidates_[i * stride_];
  for (std::uint32_t j = 0; j < e.candidates; ++j) {
    const float d2 = (c[j] - q).squaredNorm();
    if (d2 <= max2_) out.push_back({c[j], d2});
  }
  std::sort(out.begin(), out.end(), map::neighbor_less);
  if (out.size() > k_) out.resize(k_);
  // Every map point not among the candidates is at least this far from q.
  const double unseen = e.radius - (q - e.center).cast<double>().norm() - kSlack_m;
  const double needed = out.size() == k_ ? std::sqrt(static_cast<double>(out.back().squared_distance))
                                         : static_cast<double>(max_distance_);
  return needed < unseen;
}

void NeighborCache::search(Entry& e, std::size_t i, const map::NearestNeighborMap& map,
                           const map::Point& q) {
  map.knn(q, static_cast<int>(stride_), search_radius_, scratch_);
  ++map_searches_;
  map::Point* c = &candidates_[i * stride_];
  for (std::size_t j = 0; j < scratch_.size(); ++j) c[j] = scratch_[j].point;
  e.center = q;
  e.candidates = static_cast<std::uint32_t>(scratch_.size());
  // A full list: no other point is nearer than its last; a short one: none within the radius.
  e.radius = scratch_.size() == stride_ && stride_ > 0 ? std::sqrt(scratch_.back().squared_distance)
                                                       : search_radius_;
}

bool NeighborCache::same_as_previous(Entry& e, std::size_t i, const std::vector<map::Neighbor>& out) {
  map::Point* prev = &previous_[i * k_];
  bool same = e.previous == out.size() + 1;  // previous = size + 1 once answered
  for (std::size_t j = 0; same && j < out.size(); ++j) same = prev[j] == out[j].point;
  for (std::size_t j = 0; j < out.size(); ++j) prev[j] = out[j].point;
  e.previous = static_cast<std::uint32_t>(out.size() + 1);
  return same;
}

}  // namespace emvlio::registration
