// ikd-Tree self-check for tests: counts, boxes, split planes and the voxel index against the
// nodes. O(n log n); never called by the tree itself.
#include <sstream>
#include <string>

#include "estimator/map/ikd_tree.hpp"
#include "estimator/map/voxel.hpp"

namespace emvlio::map {

using detail::Node;

namespace {

struct Checker {
  std::ostringstream error;
  std::size_t valid = 0;

  bool fail(const char* what, const Node* n) {
    if (error.tellp() == 0)
      error << what << " at node (" << n->point.transpose() << "), size " << n->size;
    return false;
  }

  // Checks n's subtree; the valid points seen are appended to out. bound: every valid point
  // must satisfy it (the planes of the ancestors); labelled-deleted subtrees hold none.
  bool visit(const Node* n, PointVector& out) {
    if (!n) return true;
    if (n->tree_deleted) {
      if (n->invalid != n->size) return fail("tree_deleted subtree with valid nodes", n);
      return true;  // the children have not been told yet
    }
    const std::size_t first = out.size();
    if (!n->deleted) out.push_back(n->point);
    const std::size_t left_begin = out.size();
    if (!visit(n->left, out)) return false;
    const std::size_t right_begin = out.size();
    if (!visit(n->right, out)) return false;
    const std::uint32_t size = 1 + detail::size_of(n->left) + detail::size_of(n->right);
    const std::uint32_t invalid = (n->deleted ? 1u : 0u) + (n->left ? n->left->invalid : 0u) +
                                  (n->right ? n->right->invalid : 0u);
    if (n->size != size) return fail("size is not 1 + the children's", n);
    if (n->invalid != invalid) return fail("invalid count is not the subtree's", n);
    for (std::size_t i = first; i < out.size(); ++i)
      if (!detail::box_has_point(n, out[i])) return fail("box misses a valid point", n);
    for (std::size_t i = left_begin; i < right_begin; ++i)
      if (out[i][n->axis] > n->split) return fail("left point above the split plane", n);
    for (std::size_t i = right_begin; i < out.size(); ++i)
      if (out[i][n->axis] < n->split) return fail("right point below the split plane", n);
    return true;
  }
};

}  // namespace

std::string IkdTree::check_invariants() const {
  Checker c;
  PointVector valid;
  if (!c.visit(root_, valid)) return c.error.str();
  if (valid.size() != size()) return "size() differs from the valid points";
  if (!params_.voxel_index || voxel_ <= 0.f) return "";
  std::size_t indexed = 0;
  for (const Point& p : valid) {
    const auto packed = detail::VoxelIndex::pack(voxel_key(p, voxel_));
    if (!packed) continue;
    ++indexed;
    const Point* q = index_.find(*packed);
    if (!q || *q != p) {
      std::ostringstream e;
      e << "voxel index does not hold point (" << p.transpose() << ")";
      return e.str();
    }
  }
  if (indexed != index_.size()) return "voxel index holds points the tree does not";
  return "";
}

}  // namespace emvlio::map
