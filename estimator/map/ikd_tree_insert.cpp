// ikd-Tree insertion: on-tree downsampling (voxel index or box search), in-place replacement
// of a voxel's point, and the batch insert of a scan's new points (one partitioned descent,
// balance checked once per batch). Deletes and rebuilds: ikd_tree.cpp, ikd_tree_rebuild.cpp.
#include <algorithm>
#include <array>

#include "estimator/map/ikd_tree.hpp"
#include "estimator/map/voxel.hpp"

namespace emvlio::map {

using detail::Node;

namespace {
// Spreads the low 21 bits of v to every third bit (Morton / Z-order code).
std::uint64_t spread_bits(std::int64_t v) {
  std::uint64_t x = static_cast<std::uint64_t>(v) & 0x1fffffu;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}
// Stable LSD radix sort by code, one byte per pass; passes where every code has the same byte
// are skipped (a scan spans few high bits). Same order as std::sort on (code, index).
template <class T>
void radix_sort_by_code(std::vector<T>& a, std::vector<T>& scratch) {
  scratch.resize(a.size());
  for (int shift = 0; shift < 64 && a.size() > 1; shift += 8) {
    std::array<std::size_t, 257> start{};
    for (const T& e : a) ++start[((e.code >> shift) & 255u) + 1];
    if (start[((a[0].code >> shift) & 255u) + 1] == a.size()) continue;
    for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
    for (const T& e : a) scratch[start[(e.code >> shift) & 255u]++] = e;
    a.swap(scratch);
  }
}
}  // namespace

// Visits the batch in Z-order of its voxels: consecutive searches then share their paths
// through the tree (cache hits), and the points of one voxel come one after the other
// (voxel keys that the index can hold have distinct codes). The result does not depend on
// the order: each voxel keeps the point nearest its centre, a strict order on distinct points.
void IkdTree::order_batch(const PointVector& points) {
  const float cell = voxel_ > 0.f ? voxel_ : 0.5f;
  order_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const VoxelKey k = voxel_key(points[i], cell);
    const auto packed = voxel_ > 0.f ? detail::VoxelIndex::pack(k) : std::nullopt;
    order_[i] = {spread_bits(k.x) | spread_bits(k.y) << 1 | spread_bits(k.z) << 2,
                 packed ? *packed : kUnpacked, static_cast<std::uint32_t>(i)};
  }
  radix_sort_by_code(order_, order_scratch_);
}

// Three phases: each point is decided by the voxel index (kept, replacing, or new); the
// replacements are then done in place with interleaved descents; the new voxels (and any
// replacement that could not be done in place) are inserted as one batch.
void IkdTree::insert(const PointVector& points) {
  detail::check_finite(points, "insert");
  poll_background();
  order_batch(points);
  batch_.clear();
  batch_keys_.clear();
  replacements_.clear();
  const bool indexed = voxel_ > 0.f && params_.voxel_index;
  constexpr std::size_t kAhead = 8;  // probes in flight while one point is decided
  for (std::size_t i = 0; i < order_.size(); ++i) {
    if (indexed && i + kAhead < order_.size() && order_[i + kAhead].packed != kUnpacked)
      index_.prefetch(order_[i + kAhead].packed);
    const Point& p = points[order_[i].index];
    if (voxel_ <= 0.f)
      batch_.push_back(p);
    else if (!indexed || !insert_indexed(p, order_[i].packed))
      insert_downsampled(p);
  }
  replace_batch();
  insert_batch();
}

// The downsampling decision from the voxel index: one probe; the tree is descended only to
// replace. Returns false for voxels the index cannot hold (then the box search runs).
bool IkdTree::insert_indexed(const Point& p, std::uint64_t key) {
  if (key == kUnpacked) return false;
  const std::uint64_t* packed = &key;
  const Point c = voxel_center(voxel_key(p, voxel_), voxel_);
  if (!batch_keys_.empty() && batch_keys_.back() == *packed) {  // new in this batch
    if (closer_to_center(p, batch_.back(), c)) {
      batch_.back() = p;
      index_.set(*packed, p);
    }
    return true;
  }
  const Point* old = index_.find(*packed);
  if (!old) {
    batch_.push_back(p);
    batch_keys_.push_back(*packed);
    index_.set(*packed, p);
    return true;
  }
  if (!closer_to_center(p, *old, c)) {
    ++stats_.downsample_kept;
    return true;
  }
  ++stats_.downsample_replaced;
  if (!replacements_.empty() && replacements_.back().key == *packed)
    replacements_.back().new_point = p;  // the voxel's point in the tree is still the first's
  else
    replacements_.push_back({*old, p, *packed});
  index_.set(*packed, p);
  return true;
}

// The replacements' descents are memory-bound (a cache miss per level below the hot top of
// the tree), so kLanes of them advance together, one level per turn, each prefetching its
// next node while the others work. A descent follows the split planes only; a tie with a
// plane (the point could be on either side) and any replacement that cannot stay in place
// are finished one by one afterwards (recursive search; delete + batch insert).
void IkdTree::replace_batch() {
  constexpr std::size_t kLanes = 16;
  struct Lane {
    std::size_t job = 0;
    Node* node = nullptr;
    bool active = false;
  };
  std::array<Lane, kLanes> lanes;
  lane_paths_.resize(kLanes);
  replace_failed_.clear();
  std::size_t next = 0, active = 0;
  auto start = [&](std::size_t i) {
    lanes[i].active = next < replacements_.size();
    if (!lanes[i].active) return;
    lanes[i].job = next++;
    lanes[i].node = root_;
    lane_paths_[i].clear();
    ++active;
  };
  for (std::size_t i = 0; i < kLanes; ++i) start(i);
  while (active > 0) {
    for (std::size_t i = 0; i < kLanes; ++i) {
      Lane& l = lanes[i];
      if (!l.active) continue;
      const Replacement& r = replacements_[l.job];
      Node* n = l.node;
      bool done = true;
      if (!n || r.old_point[n->axis] == n->split) {
        replace_failed_.push_back(l.job);
      } else if (!n->deleted && n->point == r.old_point) {
        if (!replace_found(n, lane_paths_[i], r.old_point, r.new_point))
          replace_failed_.push_back(l.job);
      } else {
        lane_paths_[i].push_back(n);
        l.node = r.old_point[n->axis] < n->split ? n->left : n->right;
        __builtin_prefetch(l.node);
        done = false;
      }
      if (done) {
        --active;
        start(i);
      }
    }
  }
  for (std::size_t job : replace_failed_) {
    const Replacement& r = replacements_[job];
    if (replace_in_place(r.old_point, r.new_point)) continue;
    path_.clear();
    inside_target_ = false;
    erase_point(&root_, r.old_point);
    rebuild_candidate();
    batch_.push_back(r.new_point);
  }
}

// Writes p into n (found at the end of path, root first) if p lies on the same side of
// every plane on the path; the boxes on the path only grow (they stay containing).
bool IkdTree::replace_found(Node* n, const std::vector<Node*>& path, const Point& old_point,
                            const Point& p) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Node* a = path[i];
    const Node* child = i + 1 < path.size() ? path[i + 1] : n;
    if (child == a->left ? p[a->axis] > a->split : p[a->axis] < a->split) return false;
  }
  if (pending_ && (n == pending_->old_root ||
                   std::find(path.begin(), path.end(), pending_->old_root) != path.end()))
    pending_->log.push_back({OpKind::kReplace, old_point, p});
  n->point = p;
  n->box_min = n->box_min.cwiseMin(p);
  n->box_max = n->box_max.cwiseMax(p);
  for (Node* a : path) {
    a->box_min = a->box_min.cwiseMin(p);
    a->box_max = a->box_max.cwiseMax(p);
  }
  if (!in_replay_) ++stats_.replaced_in_place;  // replays repeat a replacement already counted
  return true;
}

// On-tree downsampling (paper Sec. III-C): search the voxel's box, keep only the point
// nearest the voxel centre.
void IkdTree::insert_downsampled(const Point& p) {
  const VoxelKey key = voxel_key(p, voxel_);
  const Point c = voxel_center(key, voxel_);
  scratch_points_.clear();
  box_search(voxel_search_box(key, voxel_), scratch_points_);
  std::size_t n_same = 0;
  const Point* best = nullptr;
  for (const Point& q : scratch_points_) {
    if (!(voxel_key(q, voxel_) == key)) continue;
    scratch_points_[n_same++] = q;  // compact in place: same-voxel points first
    best = &scratch_points_[n_same - 1];
  }
  for (std::size_t i = 0; i < n_same; ++i)
    if (closer_to_center(scratch_points_[i], *best, c)) best = &scratch_points_[i];
  const bool take_new = n_same == 0 || closer_to_center(p, *best, c);
  if (n_same > 0) ++(take_new ? stats_.downsample_replaced : stats_.downsample_kept);
  if (n_same == 1 && take_new && replace_in_place(*best, p)) return;
  if (n_same > 1 || (n_same == 1 && take_new)) {
    const Point keep = take_new ? p : *best;
    // Rebuilds below reuse scratch_points_: work from a copy.
    voxel_points_.assign(scratch_points_.begin(), scratch_points_.begin() + n_same);
    for (const Point& q : voxel_points_) {
      if (q == keep) continue;
      path_.clear();
      inside_target_ = false;
      erase_point(&root_, q);
      rebuild_candidate();
    }
  }
  if (take_new) {
    insert_point(p, &root_);
    rebuild_candidate();
  }
}

IkdTree::Node* IkdTree::find_with_path(Node* n, const Point& q) {
  if (!n || n->invalid == n->size || !box_has_point(n, q)) return nullptr;
  path_.push_back(n);
  if (!n->deleted && n->point == q) return n;
  const float split = n->split;
  if (q[n->axis] <= split)
    if (Node* f = find_with_path(n->left, q)) return f;
  if (q[n->axis] >= split)
    if (Node* f = find_with_path(n->right, q)) return f;
  path_.pop_back();
  return nullptr;
}

// The common downsampling case, a voxel's point replaced by one nearer the centre, done in
// place when the new point lies on the same side of every ancestor's plane as the old one
// (always, when the planes lie on voxel faces): no deleted node is left behind, so no
// delete-criterion rebuild follows. The boxes on the path only grow (they stay containing).
bool IkdTree::replace_in_place(const Point& old_point, const Point& p) {
  path_.clear();
  Node* n = find_with_path(root_, old_point);
  if (!n) return false;
  path_.pop_back();  // n itself
  return replace_found(n, path_, old_point, p);
}

// Inserts batch_ in one descent: the points are partitioned by each node's plane, counts and
// boxes are updated once per node, and a run of points reaching an empty slot becomes a
// balanced subtree there. The criteria of Sec. III-D are checked top-down on the counts after
// the batch; the highest unbalanced subtree on each path is rebuilt once, after the batch.
void IkdTree::insert_batch() {
  if (batch_.empty()) return;
  path_.clear();
  batch_candidates_.clear();
  insert_range(&root_, batch_.data(), batch_.data() + batch_.size(), !in_replay_);
  for (const Candidate& c : batch_candidates_) rebuild_now(c.slot, c.ancestors);
  batch_candidates_.clear();
}

void IkdTree::insert_range(Node** slot, Point* first, Point* last, bool check) {
  Node* n = *slot;
  if (!n) {
    *slot = detail::build_balanced(first, last, pool_, voxel_);
    return;
  }
  detail::push_down(n);
  if (pending_ && n == pending_->old_root) {  // the worker's copy gets them by replay
    for (const Point* p = first; p != last; ++p) pending_->log.push_back({OpKind::kInsert, *p, *p});
    check = false;
  }
  const auto m = static_cast<std::uint32_t>(last - first);
  for (const Point* p = first; p != last; ++p) {
    n->box_min = n->box_min.cwiseMin(*p);
    n->box_max = n->box_max.cwiseMax(*p);
  }
  const int axis = static_cast<int>(n->axis);
  const float split = n->split;
  Point* mid = std::partition(first, last, [&](const Point& p) { return p[axis] < split; });
  const auto to_left = static_cast<std::uint32_t>(mid - first);
  // New child sizes, reading only a child the batch enters (it is visited next anyway).
  const std::uint32_t new_size = n->size + m;
  const std::uint32_t left_size = to_left > 0 ? detail::size_of(n->left) + to_left
                                              : new_size - 1 - (detail::size_of(n->right) + m);
  n->size = new_size;
  if (check && unbalanced_sizes(n, left_size) && !is_pending_ancestor(n)) {
    batch_candidates_.push_back({slot, path_});
    check = false;  // the subtree is rebuilt whole: nothing below needs a check
  }
  path_.push_back(n);
  if (to_left > 0) insert_range(&n->left, first, mid, check);
  if (mid != last) insert_range(&n->right, mid, last, check);
  path_.pop_back();
}

}  // namespace emvlio::map
