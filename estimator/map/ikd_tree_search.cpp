// ikd-Tree searches. Subtree bounding boxes prune (paper Sec. III-E): a subtree is visited
// only if its box is within the current k-th distance (kNN), the radius, or overlaps the box.
// No allocation once `out` has grown to k (the neighbour list is the bounded heap itself).
#include <algorithm>
#include <limits>

#include "estimator/map/ikd_tree.hpp"

namespace emvlio::map {

using detail::Node;

namespace {


inline bool alive(const Node* n) { return n && n->invalid < n->size; }

// Searches are bound by memory latency: ask for both children while this node is examined.
inline void prefetch_children(const Node* n) {
  __builtin_prefetch(n->left);
  __builtin_prefetch(n->right);
}

// Squared distance from q to the subtree's box (0 inside).
inline float box_distance2(const Node* n, const Point& q) {
  const Point d = (n->box_min - q).cwiseMax(q - n->box_max).cwiseMax(Point::Zero());
  return d.squaredNorm();
}

struct KnnSearch {
  Point query;
  std::size_t k;
  float max2;
  std::vector<Neighbor>& out;

  float bound() const { return out.size() == k ? std::min(out.back().squared_distance, max2) : max2; }

  // Keeps out sorted by neighbor_less and at most k long (insertion into a k-array).
  void offer(const Point& p) {
    const float d2 = (p - query).squaredNorm();
    if (d2 > max2) return;
    const Neighbor nb{p, d2};
    if (out.size() == k) {
      if (!neighbor_less(nb, out.back())) return;
      out.pop_back();
    }
    out.push_back(nb);
    std::size_t i = out.size() - 1;
    for (; i > 0 && neighbor_less(nb, out[i - 1]); --i) out[i] = out[i - 1];
    out[i] = nb;
  }

  // Visits the nearer child first. Pruning keeps boxes at exactly the bound: they may hold a
  // point tied in distance that wins on coordinates.
  //
  // Before a child is touched (a likely cache miss), the split plane, already in cache,
  // bounds its distance: left points have coordinate <= split, right points >= split.
  void visit(const Node* n) {
    prefetch_children(n);
    if (!n->deleted) offer(n->point);
    const float gap = query[n->axis] - n->split;
    const float plane2 = gap * gap;
    const Node* near = gap < 0.f ? n->left : n->right;
    const Node* far = gap < 0.f ? n->right : n->left;
    if (alive(near) && box_distance2(near, query) <= bound()) visit(near);
    if (!far || plane2 > bound() || !alive(far)) return;
    if (box_distance2(far, query) <= bound()) visit(far);
  }
};

void collect_all(const Node* n, PointVector& out) {
  if (!alive(n)) return;
  if (!n->deleted) out.push_back(n->point);
  collect_all(n->left, out);
  collect_all(n->right, out);
}

void box_visit(const Node* n, const Box& box, PointVector& out) {
  if (!alive(n)) return;
  if (!(box.min.array() <= n->box_max.array()).all() ||
      !(n->box_min.array() <= box.max.array()).all())
    return;
  if ((box.min.array() <= n->box_min.array()).all() &&
      (n->box_max.array() <= box.max.array()).all()) {
    collect_all(n, out);
    return;
  }
  prefetch_children(n);
  if (!n->deleted && box.contains(n->point)) out.push_back(n->point);
  const float split = n->split;
  if (box.min[n->axis] <= split) box_visit(n->left, box, out);  // left: coordinate <= split
  if (box.max[n->axis] >= split) box_visit(n->right, box, out);
}

void radius_visit(const Node* n, const Point& q, float r2, std::vector<Neighbor>& out) {
  if (!alive(n) || box_distance2(n, q) > r2) return;
  if (!n->deleted) {
    const float d2 = (n->point - q).squaredNorm();
    if (d2 <= r2) out.push_back({n->point, d2});
  }
  radius_visit(n->left, q, r2, out);
  radius_visit(n->right, q, r2, out);
}

}  // namespace

void IkdTree::knn(const Point& query, int k, float max_distance,
                  std::vector<Neighbor>& out) const {
  out.clear();
  if (k <= 0 || !alive(root_) || !(max_distance >= 0.f)) return;
  const auto kk = static_cast<std::size_t>(k);
  if (out.capacity() < kk) out.reserve(kk);
  KnnSearch search{query, kk, max_distance * max_distance, out};
  if (box_distance2(root_, query) <= search.max2) search.visit(root_);
}

void IkdTree::radius_search(const Point& query, float radius, std::vector<Neighbor>& out) const {
  out.clear();
  if (!(radius >= 0.f)) return;
  radius_visit(root_, query, radius * radius, out);
  std::sort(out.begin(), out.end(), neighbor_less);
}

void IkdTree::box_search(const Box& box, PointVector& out) const {
  if (box.empty()) return;
  box_visit(root_, box, out);
}

PointVector IkdTree::points() const {
  PointVector out;
  out.reserve(size());
  flatten(root_, out);
  std::sort(out.begin(), out.end(), [](const Point& a, const Point& b) {
    return neighbor_less({a, 0.f}, {b, 0.f});
  });
  return out;
}

}  // namespace emvlio::map
