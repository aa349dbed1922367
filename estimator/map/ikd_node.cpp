#include "estimator/map/ikd_node.hpp"

#include <algorithm>
#include <array>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace emvlio::map::detail {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

// Moves the points with coordinate < value on axis to the front; returns the end of them.
// Branch-free Lomuto partition: the comparison only moves the write position, so random
// coordinates cost no mispredicted branch (std::partition's branch is a coin flip here).
Point* partition_below(Point* first, Point* last, int axis, float value) {
  Point* store = first;
  for (Point* p = first; p != last; ++p) {
    const Point v = *p;
    const bool below = v[axis] < value;
    *p = *store;
    *store = v;
    store += below;
  }
  return store;
}

// Puts the k-th smallest coordinate on axis at first + k, smaller-or-equal ones before it and
// greater-or-equal ones after (as std::nth_element). Quickselect with a median-of-3 pivot over
// partition_below; std::nth_element finishes small or tie-heavy ranges.
void select_kth(Point* first, Point* last, std::ptrdiff_t k, int axis) {
  auto less = [axis](const Point& a, const Point& b) { return a[axis] < b[axis]; };
  for (int round = 0; last - first > 8 && round < 64; ++round) {
    const float a = first->coeff(axis), b = first[(last - first) / 2][axis], c = last[-1][axis];
    const float pivot = std::max(std::min(a, b), std::min(std::max(a, b), c));
    Point* below = partition_below(first, last, axis, pivot);  // [first, below) < pivot
    const std::ptrdiff_t n_below = below - first;
    if (k < n_below) {
      last = below;
      continue;
    }
    if (n_below > 0) {
      k -= n_below;
      first = below;
      continue;
    }
    // Nothing below: the pivot is the minimum. Its ties go to the front and are done.
    Point* above = first;
    for (Point* p = first; p != last; ++p)
      if (!((*p)[axis] > pivot)) std::iter_swap(p, above++);
    if (k < above - first) return;
    k -= above - first;
    first = above;
  }
  if (last - first <= 16) {  // insertion sort: cheaper than introselect's setup here
    for (Point* p = first + 1; p < last; ++p)
      for (Point* q = p; q > first && less(*q, q[-1]); --q) std::iter_swap(q, q - 1);
    return;
  }
  std::nth_element(first, first + k, last, less);
}

// Accepts a split leaving `left` of the n - 1 other points on the left when neither side
// exceeds 60 % of them (plus one, so that tiny subtrees can split at a voxel face).
bool acceptable(std::ptrdiff_t left, std::ptrdiff_t n) {
  const double limit = 0.6 * static_cast<double>(n - 1) + 1.0;
  return static_cast<double>(std::max(left, n - 1 - left)) <= limit;
}

// Large ranges (beyond the caches) are bound by passes over memory: the median is estimated
// from an evenly strided sample (the points come from a tree walk, so the sample spreads over
// the subtree; deterministic), snapped to a voxel face, and the range is partitioned once.
// Nullptr when the estimate does not split within acceptable() (then the exact path runs).
constexpr std::ptrdiff_t kSampledFrom = 4096;
Point* split_sampled(Point* first, Point* last, int axis, float voxel, float& split) {
  const std::ptrdiff_t n = last - first;
  constexpr std::ptrdiff_t kSamples = 511;
  std::array<float, kSamples> sample;
  const std::ptrdiff_t stride = n / kSamples;
  for (std::ptrdiff_t i = 0; i < kSamples; ++i)
    sample[static_cast<std::size_t>(i)] = first[i * stride][axis];
  std::nth_element(sample.begin(), sample.begin() + kSamples / 2, sample.end());
  const float median = sample[kSamples / 2];
  const float lower = voxel > 0.f ? std::floor(median / voxel) * voxel : median;
  for (const float plane : {lower, lower + voxel}) {
    Point* p = partition_below(first, last, axis, plane);  // [first, p) < plane <= [p, last)
    if (p != last && acceptable(p - first, n)) {
      split = plane;
      return p;
    }
    if (voxel <= 0.f) break;
  }
  return nullptr;
}

// Splits [first, last) at the median on axis: returns the node's element, with [first, node)
// <= split <= (node, last). With a voxel, the plane then moves to the lower (or upper) face of
// the median's voxel if balance allows (returns nullptr if neither face does).
Point* split_range(Point* first, Point* last, int axis, float voxel, float& split) {
  if (last - first >= kSampledFrom)
    if (Point* node = split_sampled(first, last, axis, voxel, split)) return node;
  Point* mid = first + (last - first) / 2;
  select_kth(first, last, mid - first, axis);
  split = (*mid)[axis];
  if (voxel <= 0.f) return mid;
  const std::ptrdiff_t n = last - first;
  // Lower face: move the left part's points at or above it next to the median. (min():
  // rounding must never put the median itself below its plane.)
  const float lower = std::min(std::floor(split / voxel) * voxel, split);
  Point* p = partition_below(first, mid, axis, lower);
  if (acceptable(p - first, n)) {
    split = lower;
    return p;  // [first, p) < lower <= [p, last)
  }
  // Upper face: move the right part's points below it next to the median; the last of them
  // (or the median) is the node.
  const float upper = std::floor(split / voxel) * voxel + voxel;
  if (!(upper > split)) return nullptr;
  Point* q = partition_below(mid + 1, last, axis, upper);
  if (acceptable(q - 1 - first, n)) {
    split = upper;
    return q - 1;  // [first, q - 1) < upper <= [q, last)
  }
  return nullptr;
}

// The axes by decreasing extent of the points themselves (not of the parent's cell: a wall
// can fill a long cell but only one slab of voxels on its axis).
std::array<int, 3> axes_by_extent(const Point* first, const Point* last) {
  Point lo = *first, hi = *first;
  for (const Point* p = first; p != last; ++p) {
    lo = lo.cwiseMin(*p);
    hi = hi.cwiseMax(*p);
  }
  const Point e = hi - lo;
  std::array<int, 3> axes{0, 1, 2};  // three compare-and-swaps, widest first
  if (e[axes[1]] > e[axes[0]]) std::swap(axes[0], axes[1]);
  if (e[axes[2]] > e[axes[1]]) std::swap(axes[1], axes[2]);
  if (e[axes[1]] > e[axes[0]]) std::swap(axes[0], axes[1]);
  return axes;
}

// The widest axis whose median voxel face splits in balance; if none does (a wall across a
// ground, ...), the widest axis at the median's own coordinate: balance comes first.
Node* build_range(Point* first, Point* last, NodePool& pool, float voxel, int parent_axis) {
  if (first == last) return nullptr;
  Node* n = pool.allocate();
  *n = Node{};
  if (last - first == 1) {  // half the nodes are leaves: no extent, no selection
    n->point = n->box_min = n->box_max = *first;
    n->axis = static_cast<std::uint32_t>((parent_axis + 1) % 3);
    n->split = leaf_split(*first, static_cast<int>(n->axis), voxel);
    return n;
  }
  const std::array<int, 3> axes = axes_by_extent(first, last);
  float split = 0.f;
  int axis = axes[0];
  Point* mid = nullptr;
  for (int i = 0; i < (voxel > 0.f ? 3 : 1) && !mid; ++i)
    mid = split_range(first, last, axis = axes[static_cast<std::size_t>(i)], voxel, split);
  if (!mid) {
    axis = axes[0];
    mid = split_range(first, last, axis, 0.f, split);
  }
  n->point = *mid;
  n->axis = static_cast<std::uint32_t>(axis);
  n->split = split;
  n->left = build_range(first, mid, pool, voxel, axis);
  n->right = build_range(mid + 1, last, pool, voxel, axis);
  pull_up(n);
  return n;
}
}  // namespace

void check_finite(const PointVector& points, const char* what) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw std::invalid_argument(std::string("IkdTree::") + what + ": point " +
                                  std::to_string(i) + " is not finite");
}

void pull_up(Node* n) {
  n->size = 1;
  n->invalid = n->deleted ? 1u : 0u;
  if (n->deleted) {
    n->box_min.setConstant(kInf);
    n->box_max.setConstant(-kInf);
  } else {
    n->box_min = n->point;
    n->box_max = n->point;
  }
  for (const Node* c : {n->left, n->right}) {
    if (!c) continue;
    n->size += c->size;
    n->invalid += c->invalid;
    n->box_min = n->box_min.cwiseMin(c->box_min);
    n->box_max = n->box_max.cwiseMax(c->box_max);
  }
}

void mark_tree_deleted(Node* n) {
  n->tree_deleted = true;
  n->deleted = true;
  n->invalid = n->size;
  n->box_min.setConstant(kInf);
  n->box_max.setConstant(-kInf);
}

void push_down(Node* n) {
  if (!n->tree_deleted) return;
  if (n->left) mark_tree_deleted(n->left);
  if (n->right) mark_tree_deleted(n->right);
  n->tree_deleted = false;
}

// Free slots are scattered and cold, and a build writes every node it allocates: the slot
// handed out 8 allocations later is requested for writing now, so its miss overlaps the work.
Node* NodePool::allocate() {
  if (!free_.empty()) {
    Node* n = free_.back();
    free_.pop_back();
    if (free_.size() >= 8) __builtin_prefetch(free_[free_.size() - 8], 1);
    return n;
  }
  if (used_in_last_ == kChunkNodes) {
    chunks_.push_back(std::make_unique<Node[]>(kChunkNodes));
    used_in_last_ = 0;
  }
  return &chunks_.back()[used_in_last_++];
}

// Breadth-first: a node is prefetched when queued and read a whole frontier later, so the
// walk is not bound by one cache miss per node (the nodes of a subtree are scattered).
void NodePool::release_subtree(Node* root, std::vector<Node*>& queue) {
  queue.clear();
  if (root) queue.push_back(root);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    Node* n = queue[head];
    for (Node* c : {n->left, n->right})
      if (c) {
        __builtin_prefetch(c);
        queue.push_back(c);
      }
    free_.push_back(n);
  }
}

std::vector<Node*> NodePool::take_free(std::size_t n) {
  n = std::min(n, free_.size());
  std::vector<Node*> out(free_.end() - static_cast<std::ptrdiff_t>(n), free_.end());
  free_.resize(free_.size() - n);
  return out;
}

void NodePool::adopt(NodePool&& other) {
  // Keep our partly used last chunk last, so allocate() goes on filling it.
  if (!other.chunks_.empty()) {
    if (!chunks_.empty() && used_in_last_ < kChunkNodes) {
      // Our last chunk's unused tail becomes free slots before we append the other's chunks.
      for (std::size_t i = used_in_last_; i < kChunkNodes; ++i) free_.push_back(&chunks_.back()[i]);
    }
    for (auto& c : other.chunks_) chunks_.push_back(std::move(c));
    used_in_last_ = other.used_in_last_;
    other.chunks_.clear();
    other.used_in_last_ = kChunkNodes;
  }
  add_free(other.free_);
  other.free_.clear();
}

void NodePool::release_free_chunks() {
  if (chunks_.empty() || free_.size() < kChunkNodes) return;
  std::vector<std::pair<const Node*, std::size_t>> base(chunks_.size());
  for (std::size_t i = 0; i < chunks_.size(); ++i) base[i] = {chunks_[i].get(), i};
  std::sort(base.begin(), base.end());
  auto chunk_of = [&](const Node* n) {
    auto it = std::upper_bound(base.begin(), base.end(), std::make_pair(n, ~std::size_t{0}));
    return std::prev(it)->second;
  };
  std::vector<std::size_t> n_free(chunks_.size(), 0);
  for (const Node* n : free_) ++n_free[chunk_of(n)];
  const std::size_t last = chunks_.size() - 1;
  n_free[last] += kChunkNodes - used_in_last_;  // the never used tail
  std::vector<bool> drop(chunks_.size());
  bool any = false;
  for (std::size_t i = 0; i < chunks_.size(); ++i) any |= (drop[i] = n_free[i] == kChunkNodes);
  if (!any) return;
  free_.erase(std::remove_if(free_.begin(), free_.end(), [&](const Node* n) { return drop[chunk_of(n)]; }),
              free_.end());
  if (drop[last]) {
    used_in_last_ = kChunkNodes;  // the new last chunk is full (used or on the free list)
  } else if (used_in_last_ < kChunkNodes) {
    for (std::size_t i = used_in_last_; i < kChunkNodes; ++i) free_.push_back(&chunks_[last][i]);
    used_in_last_ = kChunkNodes;  // its tail is on the free list now, so the order may change
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < chunks_.size(); ++i)
    if (!drop[i]) chunks_[kept++] = std::move(chunks_[i]);
  chunks_.resize(kept);
}

// Descending addresses (allocate() pops from the back). Large lists by an LSD radix sort on
// the address bits above the 64-byte alignment, 11 bits per pass, skipping passes in which all
// addresses agree: a rebuild worker sorts as many slots as it builds nodes, and a comparison
// sort cost it a fifth of a large rebuild.
void NodePool::sort_free_for_locality() {
  if (free_.size() < 4096) {
    std::sort(free_.begin(), free_.end(), std::greater<Node*>());
    return;
  }
  std::vector<Node*> scratch(free_.size());
  auto key = [](const Node* n) { return ~(reinterpret_cast<std::uintptr_t>(n) >> 6); };
  constexpr int kBits = 11;  // 2048 buckets: the counters stay in L1
  constexpr std::uintptr_t kMask = (1u << kBits) - 1;
  std::vector<std::size_t> start;
  for (int shift = 0; shift < 64; shift += kBits) {
    start.assign(kMask + 2, 0);
    for (const Node* n : free_) ++start[((key(n) >> shift) & kMask) + 1];
    if (start[((key(free_[0]) >> shift) & kMask) + 1] == free_.size()) continue;
    for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
    for (Node* n : free_) scratch[start[(key(n) >> shift) & kMask]++] = n;
    free_.swap(scratch);
  }
}

std::size_t NodePool::memory_bytes() const {
  return chunks_.size() * kChunkNodes * sizeof(Node) + chunks_.capacity() * sizeof(void*) +
         free_.capacity() * sizeof(Node*);
}

Node* build_balanced(Point* first, Point* last, NodePool& pool, float voxel) {
  return build_range(first, last, pool, voxel, 2);
}
}  // namespace emvlio::map::detail
