#pragma once
// An incremental kd-tree after the ikd-Tree of FAST-LIO2 (Cai, Xu, Zhang, "ikd-Tree: An
// Incremental K-D Tree for Robotic Applications", 2021), written from the paper: one point
// per node, subtree bounding boxes for pruning, lazy deletion labels, on-tree voxel
// downsampling, re-balancing by alpha_bal / alpha_del with partial re-building of the
// offending subtree, and large rebuilds on a second thread (double buffering: searches go on
// in the original while the copy is built; updates made meanwhile are logged and replayed on
// the copy before it is swapped in). See README.md for the math.
//
// Thread model: one owner thread calls every member; the tree's own worker thread only ever
// sees copies. Results never depend on the worker's timing: the point set is the same, and
// neighbours are ordered by neighbor_less (ties by coordinates).
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "estimator/map/ikd_node.hpp"
#include "estimator/map/voxel_index.hpp"
#include "estimator/map/map_params.hpp"
#include "estimator/map/nearest_neighbor_map.hpp"

namespace emvlio::map {

namespace detail {
class RebuildWorker;
}

struct IkdTreeStats {
  std::int64_t sync_rebuilds = 0;
  std::int64_t background_rebuilds = 0;
  std::int64_t rebuilt_points = 0;      // points re-inserted by all rebuilds
  std::int64_t background_ns = 0;       // worker time of the rebuilds swapped in so far
  std::int64_t deferred_rebuilds = 0;   // offending subtrees left alone while the worker was busy
  std::int64_t downsample_kept = 0;     // inserted points already beaten by their voxel's point
  std::int64_t downsample_replaced = 0; // inserted points that replaced their voxel's point
  std::int64_t replaced_in_place = 0;   // ... of which without a delete and an insert
};

class IkdTree final : public NearestNeighborMap {
 public:
  // voxel_size_m > 0 turns on-tree downsampling on (keep the point nearest each voxel centre).
  explicit IkdTree(const IkdTreeParams& params = {}, double voxel_size_m = 0.0);
  ~IkdTree() override;
  IkdTree(const IkdTree&) = delete;
  IkdTree& operator=(const IkdTree&) = delete;

  // Replaces the content by a balanced tree over points (downsampled when the voxel is set).
  void build(const PointVector& points);
  void rebuild(const PointVector& points) override { build(points); }
  // Incremental insert; with a voxel, a point is kept only if it is nearer its voxel's centre
  // than the point already there (which is then deleted).
  void insert(const PointVector& points) override;
  // Deletes every point equal to one of points (exact coordinates); returns how many.
  std::size_t remove_points(const PointVector& points);
  // Deletes every point in the box (bounds included); returns how many.
  std::size_t remove_box(const Box& box);
  void remove_box(const Point& min, const Point& max) override { remove_box(Box{min, max}); }

  void knn(const Point& query, int k, float max_distance,
           std::vector<Neighbor>& out) const override;
  void radius_search(const Point& query, float radius, std::vector<Neighbor>& out) const override;
  // Every point in the box, in no particular order (appended to out).
  void box_search(const Box& box, PointVector& out) const;

  std::size_t size() const override;
  std::size_t memory_bytes() const override;
  std::int64_t background_cpu_ns() const override { return stats_.background_ns; }
  // Sorted by coordinates, so identical maps give identical bytes.
  PointVector points() const override;
  // Contains every valid point: exact after a build, deletes and rebuilds, up to a voxel
  // larger after in-place replacements (boxes only grow there); empty when the tree is.
  Box bounding_box() const;

  // Waits for a background rebuild in flight and swaps it in (tests, shutdown, timing).
  void wait_for_background();
  bool background_in_flight() const;
  const IkdTreeStats& stats() const { return stats_; }
  // "" when the structure is sound, else what is wrong (tests): subtree sizes and deleted
  // counts, boxes containing the valid points, left <= split <= right, and the voxel index
  // holding exactly the tree's valid points.
  std::string check_invariants() const;
  // Height of the tree (tests of balance).
  int height() const;
  // Nodes in the tree (deleted ones included) and free node slots in the pool.
  std::size_t node_count() const { return detail::size_of(root_); }
  std::size_t free_node_count() const { return pool_.free_count(); }

 private:
  using Node = detail::Node;
  enum class OpKind { kInsert, kErasePoint, kEraseBox, kReplace };
  struct LoggedOp {
    OpKind kind;
    Point a, b;
  };
  // A subtree the worker is rebuilding: where it hangs, its ancestors and the updates since.
  struct Pending {
    Node** slot = nullptr;
    Node* old_root = nullptr;
    std::vector<Node*> ancestors;  // root first
    std::vector<LoggedOp> log;
  };
  // The highest subtree an update left unbalanced.
  struct Candidate {
    Node** slot = nullptr;
    std::vector<Node*> ancestors;
  };

  void order_batch(const PointVector& points);
  void insert_downsampled(const Point& p);
  bool insert_indexed(const Point& p, std::uint64_t packed);
  void insert_point(const Point& p, Node** start);
  void insert_batch();
  void insert_range(Node** slot, Point* first, Point* last, bool check);
  Node* find_with_path(Node* n, const Point& q);
  bool replace_in_place(const Point& old_point, const Point& p);
  bool replace_found(Node* n, const std::vector<Node*>& path, const Point& old_point,
                     const Point& p);
  void replace_batch();
  std::size_t erase_point(Node** slot, const Point& p);
  std::size_t erase_box(Node** slot, const Box& box);
  void note_entry(Node* n, OpKind kind, const Point& a, const Point& b);
  bool unbalanced(const Node* n) const;
  // The same from n's counts and one child's size (the other child is not read: no cache miss).
  bool unbalanced_sizes(const Node* n, std::uint32_t child_size) const;
  void consider_rebuild(Node** slot, const std::vector<Node*>& ancestors_and_self, bool inside);
  bool is_pending_ancestor(const Node* n) const;
  void rebuild_candidate();
  void rebuild_now(Node** slot, const std::vector<Node*>& ancestors);
  void rebuild_sync(Node** slot);
  void dispatch_background(Node** slot, const std::vector<Node*>& ancestors);
  void poll_background();
  void trim_pool();
  void splice_background();
  void flatten(const Node* n, PointVector& out) const;
  void flatten_and_release(Node* n, PointVector& out);
  void downsample(PointVector& points) const;

  IkdTreeParams params_;
  float voxel_ = 0.f;
  Node* root_ = nullptr;
  detail::NodePool pool_;
  detail::VoxelIndex index_;  // voxel -> its point, when params_.voxel_index
  std::unique_ptr<detail::RebuildWorker> worker_;
  std::unique_ptr<Pending> pending_;
  Candidate candidate_;
  bool in_replay_ = false;
  std::size_t last_trim_free_ = 0;  // free slots left by the last trim_pool()
  bool inside_target_ = false;  // the current update passed through pending_->old_root
  IkdTreeStats stats_;
  // Scratch reused across calls (no allocation per update in steady state).
  std::vector<Node*> path_;
  std::vector<Node*> stack_;
  std::vector<std::pair<Node*, bool>> release_queue_;  // node, inside an all-deleted subtree
  PointVector scratch_points_;
  PointVector voxel_points_;
  struct Ordered {
    std::uint64_t code;    // Z-order of the point's voxel
    std::uint64_t packed;  // its VoxelIndex key, or kUnpacked
    std::uint32_t index;   // in the caller's batch
  };
  static constexpr std::uint64_t kUnpacked = ~std::uint64_t{0};
  std::vector<Ordered> order_, order_scratch_;  // batch in Z-order
  PointVector batch_;                       // points of new voxels, inserted together
  PointVector replay_points_;               // a run of logged inserts, replayed together
  std::vector<std::uint64_t> batch_keys_;   // their packed voxel keys (index path)
  std::vector<Candidate> batch_candidates_; // subtrees the batch left unbalanced
  struct Replacement {
    Point old_point, new_point;
    std::uint64_t key;
  };
  std::vector<Replacement> replacements_;   // voxels whose point gets nearer its centre
  std::vector<std::size_t> replace_failed_; // ... that the interleaved descents left over
  std::vector<std::vector<Node*>> lane_paths_;
};

}  // namespace emvlio::map
