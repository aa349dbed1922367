// ikd-Tree updates: insert (with on-tree downsampling), point and box deletes with lazy
// labels, re-balancing and the double-buffered background rebuild. Searches: ikd_tree_search.cpp.
#include "estimator/map/ikd_tree.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "estimator/map/ikd_rebuild_worker.hpp"
#include "estimator/map/voxel.hpp"

namespace emvlio::map {

using detail::Node;

namespace {
bool box_overlaps(const Box& b, const Node* n) {
  return (b.min.array() <= n->box_max.array()).all() && (n->box_min.array() <= b.max.array()).all();
}
bool box_covers(const Box& b, const Node* n) {
  return (b.min.array() <= n->box_min.array()).all() && (n->box_max.array() <= b.max.array()).all();
}
}  // namespace

IkdTree::IkdTree(const IkdTreeParams& params, double voxel_size_m)
    : params_(params),
      voxel_(static_cast<float>(voxel_size_m)),
      worker_(std::make_unique<detail::RebuildWorker>()) {
  if (!(voxel_size_m >= 0.0)) throw std::invalid_argument("IkdTree: voxel_size_m must be >= 0");
  if (!(params.balance_alpha > 0.5 && params.balance_alpha < 1.0))
    throw std::invalid_argument("IkdTree: ikd_tree.balance_alpha must be in (0.5, 1)");
  if (!(params.delete_alpha > 0.0 && params.delete_alpha < 1.0))
    throw std::invalid_argument("IkdTree: ikd_tree.delete_alpha must be in (0, 1)");
}

IkdTree::~IkdTree() {
  // The worker may be writing into slots of pool_: wait before anything is freed.
  if (worker_->busy()) pool_.adopt(std::move(worker_->take().pool));
}

void IkdTree::build(const PointVector& points) {
  detail::check_finite(points, "build");
  if (worker_->busy()) {  // the result is obsolete: recycle its nodes
    auto r = worker_->take();
    pool_.adopt(std::move(r.pool));
    pool_.release_subtree(r.root, stack_);
    pending_.reset();
  }
  candidate_.slot = nullptr;
  pool_.release_subtree(root_, stack_);
  pool_.sort_free_for_locality();
  scratch_points_ = points;
  downsample(scratch_points_);
  index_.clear();
  if (params_.voxel_index && voxel_ > 0.f)
    for (const Point& p : scratch_points_)
      if (const auto packed = detail::VoxelIndex::pack(voxel_key(p, voxel_)))
        index_.set(*packed, p);
  root_ = detail::build_balanced(scratch_points_.data(),
                                 scratch_points_.data() + scratch_points_.size(), pool_, voxel_);
}

void IkdTree::downsample(PointVector& points) const {
  if (voxel_ <= 0.f || points.empty()) return;
  std::vector<std::pair<VoxelKey, std::size_t>> keyed(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) keyed[i] = {voxel_key(points[i], voxel_), i};
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    if (a.first.x != b.first.x) return a.first.x < b.first.x;
    if (a.first.y != b.first.y) return a.first.y < b.first.y;
    if (a.first.z != b.first.z) return a.first.z < b.first.z;
    return a.second < b.second;
  });
  PointVector kept;
  kept.reserve(keyed.size());
  for (std::size_t i = 0; i < keyed.size();) {
    const Point c = voxel_center(keyed[i].first, voxel_);
    std::size_t best = keyed[i].second, j = i + 1;
    for (; j < keyed.size() && keyed[j].first == keyed[i].first; ++j)
      if (closer_to_center(points[keyed[j].second], points[best], c)) best = keyed[j].second;
    kept.push_back(points[best]);
    i = j;
  }
  points.swap(kept);
}

void IkdTree::note_entry(Node* n, OpKind kind, const Point& a, const Point& b) {
  if (!pending_ || n != pending_->old_root) return;
  pending_->log.push_back({kind, a, b});
  inside_target_ = true;
}

void IkdTree::insert_point(const Point& p, Node** start) {
  path_.clear();
  inside_target_ = false;
  Node** slot = start;
  while (Node* n = *slot) {
    push_down(n);
    path_.push_back(n);
    note_entry(n, OpKind::kInsert, p, p);
    slot = p[n->axis] < n->split ? &n->left : &n->right;
  }
  Node* leaf = pool_.allocate();
  *leaf = Node{};
  leaf->point = leaf->box_min = leaf->box_max = p;
  if (!path_.empty()) leaf->axis = (path_.back()->axis + 1) % 3;
  leaf->split = detail::leaf_split(p, static_cast<int>(leaf->axis), voxel_);
  *slot = leaf;
  for (Node* n : path_) {
    ++n->size;
    n->box_min = n->box_min.cwiseMin(p);
    n->box_max = n->box_max.cwiseMax(p);
  }
  if (in_replay_) return;
  // The highest unbalanced subtree on the path that may be rebuilt now.
  bool inside = false;
  for (std::size_t i = 0; i < path_.size(); ++i) {
    Node* n = path_[i];
    inside = inside || (pending_ && n == pending_->old_root);
    if (inside) return;  // the worker's copy will be balanced; leave its original alone
    const Node* child = i + 1 < path_.size() ? path_[i + 1] : leaf;
    if (!unbalanced_sizes(n, detail::size_of(child))) continue;
    if (is_pending_ancestor(n)) continue;
    Node** s = i == 0 ? start : (path_[i - 1]->left == n ? &path_[i - 1]->left : &path_[i - 1]->right);
    candidate_.slot = s;
    candidate_.ancestors.assign(path_.begin(), path_.begin() + static_cast<std::ptrdiff_t>(i));
    return;
  }
}

std::size_t IkdTree::erase_point(Node** slot, const Point& p) {
  Node* n = *slot;
  if (!n || n->invalid == n->size || !box_has_point(n, p)) return 0;
  push_down(n);
  note_entry(n, OpKind::kErasePoint, p, p);
  const bool is_target = pending_ && n == pending_->old_root;
  path_.push_back(n);
  std::size_t removed = 0;
  if (!n->deleted && n->point == p) {
    n->deleted = true;
    removed = 1;
  }
  removed += erase_point(&n->left, p);
  removed += erase_point(&n->right, p);
  path_.pop_back();
  if (removed) {
    pull_up(n);
    consider_rebuild(slot, path_, inside_target_);
  }
  if (is_target) inside_target_ = false;
  return removed;
}

std::size_t IkdTree::erase_box(Node** slot, const Box& box) {
  Node* n = *slot;
  if (!n || n->invalid == n->size || !box_overlaps(box, n)) return 0;
  note_entry(n, OpKind::kEraseBox, box.min, box.max);
  const bool is_target = pending_ && n == pending_->old_root;
  std::size_t removed = 0;
  if (box_covers(box, n) && !is_pending_ancestor(n)) {
    removed = n->size - n->invalid;
    mark_tree_deleted(n);  // lazy: the children learn it when an update passes through
  } else {
    push_down(n);
    path_.push_back(n);
    if (!n->deleted && box.contains(n->point)) {
      n->deleted = true;
      removed = 1;
    }
    removed += erase_box(&n->left, box);
    removed += erase_box(&n->right, box);
    path_.pop_back();
    if (removed) pull_up(n);
  }
  if (removed) consider_rebuild(slot, path_, inside_target_);
  if (is_target) inside_target_ = false;
  return removed;
}

std::size_t IkdTree::remove_points(const PointVector& points) {
  detail::check_finite(points, "remove_points");
  poll_background();
  std::size_t removed = 0;
  for (const Point& p : points) {
    path_.clear();
    inside_target_ = false;
    const std::size_t n = erase_point(&root_, p);
    removed += n;
    rebuild_candidate();
    if (n > 0 && params_.voxel_index && voxel_ > 0.f)
      if (const auto packed = detail::VoxelIndex::pack(voxel_key(p, voxel_))) index_.erase(*packed);
  }
  return removed;
}

std::size_t IkdTree::remove_box(const Box& box) {
  poll_background();
  if (box.empty()) return 0;
  path_.clear();
  inside_target_ = false;
  const std::size_t removed = erase_box(&root_, box);
  rebuild_candidate();
  if (removed > 0 && index_.size() > 0) index_.erase_in_box(box);
  return removed;
}

}  // namespace emvlio::map
