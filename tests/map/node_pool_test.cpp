// The node pool and the balanced build the ikd-Tree and its worker share.
#include "estimator/map/ikd_node.hpp"

#include <algorithm>
#include <random>
#include <set>

#include <gtest/gtest.h>

namespace emvlio::map::detail {
namespace {

// Sorting the free list (radix sort above 4096 slots) keeps exactly the same slots and hands
// them out in ascending address order.
TEST(NodePool, SortForLocalityKeepsTheSlotsAndHandsThemOutAscending) {
  for (const std::size_t n : {100u, 20000u}) {
    NodePool pool;
    std::vector<Node*> nodes;
    for (std::size_t i = 0; i < n; ++i) nodes.push_back(pool.allocate());
    std::mt19937 rng(4);
    std::shuffle(nodes.begin(), nodes.end(), rng);
    for (Node* node : nodes) pool.release(node);
    pool.sort_free_for_locality();
    ASSERT_EQ(pool.free_count(), n);
    std::vector<Node*> got;
    for (std::size_t i = 0; i < n; ++i) got.push_back(pool.allocate());
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end())) << n;
    std::sort(nodes.begin(), nodes.end());
    EXPECT_EQ(got, nodes) << n;
  }
}

// The build puts planes on voxel faces where balance allows, and every point of a subtree on
// its side of the planes above it (checked for a range large enough for the sampled median).
TEST(BuildBalanced, PlanesOnVoxelFacesAndPointsOnTheirSides) {
  const float voxel = 0.5f;
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  PointVector pts;
  for (int i = 0; i < 150; ++i)
    for (int j = 0; j < 60; ++j)  // a ground patch and a wall: one voxel slab each
      pts.emplace_back(voxel * (i + u(rng)), voxel * (j + u(rng)), voxel * 0.5f * u(rng));
  for (int i = 0; i < 150; ++i)
    for (int k = 0; k < 20; ++k)
      pts.emplace_back(voxel * (i + u(rng)), voxel * 0.5f * u(rng), voxel * (k + 1 + u(rng)));
  NodePool pool;
  Node* root = build_balanced(pts.data(), pts.data() + pts.size(), pool, voxel);
  ASSERT_NE(root, nullptr);
  EXPECT_EQ(root->size, pts.size());
  std::size_t inner = 0, on_face = 0;
  // (node, lower bounds, upper bounds) from the planes above it
  struct Item {
    const Node* n;
    Point lo, hi;
  };
  std::vector<Item> stack{{root, Point::Constant(-1e9f), Point::Constant(1e9f)}};
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    for (int a = 0; a < 3; ++a) {
      ASSERT_GE(it.n->point[a], it.lo[a]);
      ASSERT_LE(it.n->point[a], it.hi[a]);
    }
    if (!it.n->left && !it.n->right) continue;
    ++inner;
    const float k = it.n->split / voxel;
    on_face += std::abs(k - std::round(k)) < 1e-4f;
    Point lhi = it.hi, rlo = it.lo;
    lhi[it.n->axis] = it.n->split;
    rlo[it.n->axis] = it.n->split;
    if (it.n->left) stack.push_back({it.n->left, it.lo, lhi});
    if (it.n->right) stack.push_back({it.n->right, rlo, it.hi});
  }
  EXPECT_GE(on_face, inner * 95 / 100) << "planes through voxels: " << inner - on_face;
}

}  // namespace
}  // namespace emvlio::map::detail
