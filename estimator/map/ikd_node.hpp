#pragma once
// Internals of the ikd-Tree shared by the tree and its rebuild worker: the node, the pool
// that owns nodes in chunks (stable addresses, free list), and the balanced batch build.
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "estimator/map/nearest_neighbor_map.hpp"

namespace emvlio::map::detail {

// One point per node, as in the paper. 64 bytes, aligned: a visit touches one cache line.
// The split plane is stored apart from the point (coordinate `split` on `axis`; left subtree
// <= split <= right subtree): with downsampling the planes lie on voxel faces where balance
// allows, so the point of a voxel can be replaced in place by a nearer one without crossing
// any plane. Flags share words with the counts (at most 2^30 nodes per tree).
struct alignas(64) Node {
  Point point = Point::Zero();
  Point box_min = Point::Zero();  // a box containing the subtree's valid (non-deleted) points
  Point box_max = Point::Zero();  // (tight after a rebuild); empty (min > max) when none is left
  float split = 0.f;              // the plane on axis separating left from right
  std::uint32_t size : 30;        // nodes in the subtree, deleted ones included
  std::uint32_t axis : 2;         // split axis
  std::uint32_t invalid : 30;     // deleted nodes in the subtree
  std::uint32_t deleted : 1;      // this node's point was removed
  std::uint32_t tree_deleted : 1; // lazy label: the whole subtree was removed, children unaware
  Node* left = nullptr;
  Node* right = nullptr;
  Node() : size(1), axis(0), invalid(0), deleted(0), tree_deleted(0) {}
};

static_assert(sizeof(Node) == 64, "a node should fill exactly one cache line");

inline std::uint32_t size_of(const Node* n) { return n ? n->size : 0u; }

inline bool box_has_point(const Node* n, const Point& p) {
  return (p.array() >= n->box_min.array()).all() && (p.array() <= n->box_max.array()).all();
}

// Throws std::invalid_argument naming the first non-finite point ("IkdTree::<what>: ...").
void check_finite(const PointVector& points, const char* what);

// Recomputes size, invalid count and bounding box from the children (never on a node whose
// tree_deleted label has not been pushed down).
void pull_up(Node* n);
// Marks the whole subtree deleted lazily (O(1)); push_down() hands the label to the children.
void mark_tree_deleted(Node* n);
void push_down(Node* n);

class NodePool {
 public:
  Node* allocate();
  void release(Node* n) { free_.push_back(n); }
  // Releases every node of the subtree (iteratively: subtrees can be deep; queue is scratch).
  void release_subtree(Node* root, std::vector<Node*>& queue);
  // Hands out up to n free slots (for the rebuild worker) and takes slots back.
  std::vector<Node*> take_free(std::size_t n);
  void add_free(const std::vector<Node*>& slots) { free_.insert(free_.end(), slots.begin(), slots.end()); }
  // Moves other's chunks and free slots into this pool.
  void adopt(NodePool&& other);
  // Sorts the free list so that allocate() hands out ascending addresses (locality).
  void sort_free_for_locality();
  std::size_t free_count() const { return free_.size(); }
  // Frees every chunk all of whose slots are free (after a large subtree was replaced, or
  // deleted by the local map). O(free slots x log chunks).
  void release_free_chunks();
  std::size_t memory_bytes() const;

 private:
  static constexpr std::size_t kChunkNodes = 4096;
  std::vector<std::unique_ptr<Node[]>> chunks_;
  std::size_t used_in_last_ = kChunkNodes;
  std::vector<Node*> free_;
};

// Builds a balanced subtree over points[first, last) (reordered in place): median split on the
// axis of largest extent, as the paper's Build. With voxel > 0 the plane is moved to a face of
// the median's voxel when that keeps both sides within 60 % (see ikd_node.cpp). Returns
// nullptr for an empty range.
Node* build_balanced(Point* first, Point* last, NodePool& pool, float voxel = 0.f);

// The plane of a leaf holding p, on axis: the lower face of p's voxel (p's own coordinate
// without a voxel).
inline float leaf_split(const Point& p, int axis, float voxel) {
  return voxel > 0.f ? std::floor(p[axis] / voxel) * voxel : p[axis];
}

}  // namespace emvlio::map::detail
