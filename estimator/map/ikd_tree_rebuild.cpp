// ikd-Tree re-balancing (paper Sec. III-D): the criteria, synchronous partial rebuilds, and
// the double-buffered rebuild of large subtrees on the worker thread.
#include <algorithm>
#include <utility>

#include "estimator/map/ikd_rebuild_worker.hpp"
#include "estimator/map/ikd_tree.hpp"

namespace emvlio::map {

using detail::Node;

// Balance criterion: neither child holds more than alpha_bal of the subtree's other nodes;
// delete criterion: at most alpha_del of the subtree's nodes are lazily deleted.
bool IkdTree::unbalanced(const Node* n) const {
  if (n->size < static_cast<std::uint32_t>(params_.min_unbalanced_size)) return false;
  const double limit = params_.balance_alpha * static_cast<double>(n->size - 1);
  if (detail::size_of(n->left) > limit || detail::size_of(n->right) > limit) return true;
  return static_cast<double>(n->invalid) > params_.delete_alpha * static_cast<double>(n->size);
}

bool IkdTree::unbalanced_sizes(const Node* n, std::uint32_t child_size) const {
  if (n->size < static_cast<std::uint32_t>(params_.min_unbalanced_size)) return false;
  const std::uint32_t other = n->size - 1 - child_size;
  const double limit = params_.balance_alpha * static_cast<double>(n->size - 1);
  if (child_size > limit || other > limit) return true;
  return static_cast<double>(n->invalid) > params_.delete_alpha * static_cast<double>(n->size);
}

bool IkdTree::is_pending_ancestor(const Node* n) const {
  return pending_ && std::find(pending_->ancestors.begin(), pending_->ancestors.end(), n) !=
                         pending_->ancestors.end();
}

// Called bottom-up while a recursive update unwinds, so the last call names the highest
// unbalanced subtree. Subtrees inside or above the one being rebuilt in the background are
// left alone until it is swapped in.
void IkdTree::consider_rebuild(Node** slot, const std::vector<Node*>& ancestors, bool inside) {
  if (in_replay_ || inside || !unbalanced(*slot) || is_pending_ancestor(*slot)) return;
  candidate_.slot = slot;
  candidate_.ancestors = ancestors;
}

void IkdTree::rebuild_candidate() {
  if (!candidate_.slot) return;
  Node** slot = candidate_.slot;
  candidate_.slot = nullptr;
  rebuild_now(slot, candidate_.ancestors);
}

// Large subtrees go to the worker (or wait for it, found again by a later update); others are
// rebuilt here. The reclaimed deleted nodes are subtracted from the ancestors' counts (their
// boxes still contain every point, so the siblings need not be read).
void IkdTree::rebuild_now(Node** slot, const std::vector<Node*>& ancestors) {
  const std::uint32_t valid = (*slot)->size - (*slot)->invalid;
  if (params_.background_rebuild &&
      valid >= static_cast<std::uint32_t>(params_.background_min_points)) {
    if (worker_->busy())
      ++stats_.deferred_rebuilds;
    else
      dispatch_background(slot, ancestors);
    return;
  }
  const std::uint32_t reclaimed = (*slot)->invalid;
  rebuild_sync(slot);
  for (Node* a : ancestors) {
    a->size -= reclaimed;
    a->invalid -= reclaimed;
  }
  trim_pool();
}

// Gives whole free chunks back when the free list has grown by half the live nodes since the
// last attempt (double buffering and local-map deletes leave many slots free at once).
void IkdTree::trim_pool() {
  const std::size_t free = pool_.free_count();
  if (free < last_trim_free_ + std::max<std::size_t>(8192, detail::size_of(root_) / 2)) {
    last_trim_free_ = std::min(last_trim_free_, free);
    return;
  }
  pool_.release_free_chunks();
  last_trim_free_ = pool_.free_count();
}

// Breadth-first, each node prefetched when queued (see NodePool::release_subtree); subtrees
// with no valid point (possibly only labelled so) are skipped.
void IkdTree::flatten(const Node* n, PointVector& out) const {
  std::vector<const Node*> queue;
  if (n) queue.push_back(n);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Node* m = queue[head];
    if (m->invalid == m->size) continue;
    if (!m->deleted) out.push_back(m->point);
    for (const Node* c : {m->left, m->right})
      if (c) {
        __builtin_prefetch(c);
        queue.push_back(c);
      }
  }
}

// The same, releasing the subtree's nodes to the pool on the way (one walk instead of two).
// Below an all-deleted node (possibly only labelled so) nothing is valid.
void IkdTree::flatten_and_release(Node* n, PointVector& out) {
  release_queue_.clear();
  if (n) release_queue_.push_back({n, false});
  for (std::size_t head = 0; head < release_queue_.size(); ++head) {
    const auto [m, dead_above] = release_queue_[head];
    const bool dead = dead_above || m->invalid == m->size;
    if (!dead && !m->deleted) out.push_back(m->point);
    for (Node* c : {m->left, m->right})
      if (c) {
        __builtin_prefetch(c);
        release_queue_.push_back({c, dead});
      }
    pool_.release(m);
  }
}

void IkdTree::rebuild_sync(Node** slot) {
  scratch_points_.clear();
  flatten_and_release(*slot, scratch_points_);
  *slot = detail::build_balanced(scratch_points_.data(),
                                 scratch_points_.data() + scratch_points_.size(), pool_, voxel_);
  ++stats_.sync_rebuilds;
  stats_.rebuilt_points += static_cast<std::int64_t>(scratch_points_.size());
}

void IkdTree::dispatch_background(Node** slot, const std::vector<Node*>& ancestors) {
  pending_ = std::make_unique<Pending>();
  pending_->slot = slot;
  pending_->old_root = *slot;
  pending_->ancestors = ancestors;
  detail::RebuildWorker::Job job;
  flatten(*slot, job.points);
  job.slots = pool_.take_free(job.points.size());
  job.voxel = voxel_;
  stats_.rebuilt_points += static_cast<std::int64_t>(job.points.size());
  worker_->submit(std::move(job));
}

void IkdTree::poll_background() {
  if (worker_->ready()) splice_background();
}

void IkdTree::wait_for_background() {
  if (worker_->busy()) splice_background();
}

bool IkdTree::background_in_flight() const { return worker_->busy(); }

// Swap the worker's copy in: replay the updates logged since the copy was taken, free the
// original, refresh the ancestors' counts.
void IkdTree::splice_background() {
  detail::RebuildWorker::Result r = worker_->take();
  std::unique_ptr<Pending> pending = std::move(pending_);
  pool_.adopt(std::move(r.pool));
  *pending->slot = r.root;
  in_replay_ = true;
  // Runs of inserts are replayed as one batch (one partitioned descent).
  replay_points_.clear();
  auto flush_inserts = [&] {
    if (replay_points_.empty()) return;
    path_.clear();
    insert_range(pending->slot, replay_points_.data(),
                 replay_points_.data() + replay_points_.size(), false);
    replay_points_.clear();
  };
  for (const LoggedOp& op : pending->log) {
    if (op.kind == OpKind::kInsert) {
      replay_points_.push_back(op.a);
      continue;
    }
    flush_inserts();
    path_.clear();
    switch (op.kind) {
      case OpKind::kInsert: break;
      case OpKind::kErasePoint: erase_point(pending->slot, op.a); break;
      case OpKind::kEraseBox: erase_box(pending->slot, Box{op.a, op.b}); break;
      case OpKind::kReplace:
        if (!replace_in_place(op.a, op.b)) {
          path_.clear();
          erase_point(pending->slot, op.a);
          insert_point(op.b, pending->slot);
        }
        break;
    }
  }
  flush_inserts();
  in_replay_ = false;
  pool_.release_subtree(pending->old_root, stack_);
  for (auto it = pending->ancestors.rbegin(); it != pending->ancestors.rend(); ++it)
    detail::pull_up(*it);
  ++stats_.background_rebuilds;
  stats_.background_ns += r.build_ns;
  trim_pool();
}

std::size_t IkdTree::size() const { return root_ ? root_->size - root_->invalid : 0; }

Box IkdTree::bounding_box() const {
  if (!root_ || root_->invalid == root_->size) return Box{};
  return Box{root_->box_min, root_->box_max};
}

std::size_t IkdTree::memory_bytes() const {
  std::size_t bytes = sizeof(*this) + pool_.memory_bytes() + index_.memory_bytes() +
                      (path_.capacity() + stack_.capacity()) * sizeof(Node*) +
                      (scratch_points_.capacity() + voxel_points_.capacity()) * sizeof(Point) +
                      candidate_.ancestors.capacity() * sizeof(Node*);
  if (pending_)
    bytes += sizeof(Pending) + pending_->log.capacity() * sizeof(LoggedOp) +
             pending_->ancestors.capacity() * sizeof(Node*);
  return bytes;
}

int IkdTree::height() const {
  int best = 0;
  std::vector<std::pair<const Node*, int>> stack;
  if (root_) stack.push_back({root_, 1});
  while (!stack.empty()) {
    auto [n, d] = stack.back();
    stack.pop_back();
    best = std::max(best, d);
    if (n->tree_deleted) continue;  // children not counted: labelled deleted
    if (n->left) stack.push_back({n->left, d + 1});
    if (n->right) stack.push_back({n->right, d + 1});
  }
  return best;
}

}  // namespace emvlio::map
