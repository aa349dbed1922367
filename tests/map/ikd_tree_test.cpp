// Property tests of the ikd-Tree against the brute-force oracle.
#include "estimator/map/ikd_tree.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "tests/map/brute_force_map.hpp"

namespace emvlio::map {
namespace {

using testing::BruteForceMap;
using testing::random_point;
using testing::same_neighbors;

constexpr float kExtent = 12.f;

Box random_box(std::mt19937& rng) {
  const Point a = random_point(rng, kExtent), b = random_point(rng, kExtent);
  Box box{a.cwiseMin(b), a.cwiseMax(b)};
  std::uniform_int_distribution<int> coin(0, 2);
  if (coin(rng) == 0) box.max = box.min + (box.max - box.min) * 0.3f;  // small boxes too
  return box;
}

void expect_same_queries(const IkdTree& tree, const BruteForceMap& oracle, std::mt19937& rng,
                         int n_queries) {
  std::uniform_int_distribution<int> kdist(1, 12);
  std::uniform_real_distribution<float> rdist(0.f, 3.f);
  std::vector<Neighbor> got;
  for (int i = 0; i < n_queries; ++i) {
    const Point q = random_point(rng, kExtent * 1.2f);
    const int k = kdist(rng);
    const float max_d = i % 3 == 0 ? std::numeric_limits<float>::infinity() : rdist(rng);
    tree.knn(q, k, max_d, got);
    ASSERT_TRUE(same_neighbors(got, oracle.knn(q, k, max_d)))
        << "knn k=" << k << " max_d=" << max_d << " got " << got.size();
    const float r = rdist(rng);
    tree.radius_search(q, r, got);
    ASSERT_TRUE(same_neighbors(got, oracle.radius(q, r))) << "radius " << r;
  }
}

// Thousands of random inserts, box deletes, point deletes and rebuilds, checked against the
// oracle after every step.
void run_random_ops(const IkdTreeParams& params, float voxel, unsigned seed, int n_ops) {
  std::mt19937 rng(seed);
  IkdTree tree(params, voxel);
  BruteForceMap oracle(voxel);
  std::uniform_int_distribution<int> op(0, 99), batch(1, 60);
  for (int step = 0; step < n_ops; ++step) {
    const int o = op(rng);
    if (o < 70) {
      PointVector ps(static_cast<std::size_t>(batch(rng)));
      for (auto& p : ps) p = random_point(rng, kExtent);
      tree.insert(ps);
      oracle.insert(ps);
    } else if (o < 82) {
      const Box b = random_box(rng);
      ASSERT_EQ(tree.remove_box(b), oracle.remove_box(b)) << "step " << step;
    } else if (o < 97) {
      PointVector ps;
      for (int i = 0; i < 5 && !oracle.points().empty(); ++i)
        ps.push_back(oracle.points()[rng() % oracle.points().size()]);
      ps.push_back(random_point(rng, kExtent));  // most likely absent
      std::size_t expected = 0;
      for (const Point& p : ps) expected += oracle.remove_point(p);
      ASSERT_EQ(tree.remove_points(ps), expected) << "step " << step;
    } else {
      PointVector ps(static_cast<std::size_t>(batch(rng)) * 20);
      for (auto& p : ps) p = random_point(rng, kExtent);
      tree.build(ps);
      oracle.build(ps);
    }
    ASSERT_EQ(tree.size(), oracle.points().size()) << "step " << step;
    if (step % 10 == 0) {
      ASSERT_EQ(tree.check_invariants(), "") << "step " << step;
      expect_same_queries(tree, oracle, rng, 20);
    }
  }
  tree.wait_for_background();
  expect_same_queries(tree, oracle, rng, 200);
  EXPECT_EQ(tree.points(), oracle.sorted_points());
  const IkdTreeStats& s = tree.stats();
  EXPECT_GT(s.sync_rebuilds + s.background_rebuilds, 0) << "the ops never re-balanced";
}

IkdTreeParams sync_params() {
  IkdTreeParams p;
  p.background_rebuild = false;
  return p;
}

TEST(IkdTree, RandomOpsMatchBruteForceWithoutVoxel) { run_random_ops(sync_params(), 0.f, 1, 1500); }

TEST(IkdTree, RandomOpsMatchBruteForceWithVoxel) { run_random_ops(sync_params(), 0.6f, 2, 1500); }

TEST(IkdTree, RandomOpsMatchBruteForceWithVoxelByBoxSearchOnly) {
  IkdTreeParams p = sync_params();
  p.voxel_index = false;  // the paper's on-tree downsampling, no hash
  run_random_ops(p, 0.6f, 12, 1500);
}

TEST(IkdTree, RandomOpsMatchBruteForceTightBalance) {
  IkdTreeParams p = sync_params();
  p.balance_alpha = 0.55;
  p.delete_alpha = 0.1;
  p.min_unbalanced_size = 2;
  run_random_ops(p, 0.4f, 3, 800);
}

// A scan-like stream: every batch revisits the same voxels with points nearer their centres.
// The split planes lie on voxel faces, so the replacements are done in place: (almost) no
// deleted node is left behind and the node count stays the voxel count. Batches that grow the
// map are inserted at once and stay balanced.
TEST(IkdTree, ReplacementsStayInPlaceAndBatchesStayBalanced) {
  const float voxel = 0.4f;
  IkdTree tree(sync_params(), voxel);
  std::mt19937 rng(21);
  std::uniform_real_distribution<float> jitter(-0.5f, 0.5f);
  for (int round = 0; round < 8; ++round) {
    PointVector ps;
    const float spread = 0.9f / static_cast<float>(round + 1);  // nearer the centres each round
    for (int i = 0; i < 60; ++i)
      for (int j = 0; j < 40; ++j)
        for (int k = 0; k < 3; ++k)
          ps.push_back(voxel * Point(i + 0.5f + spread * jitter(rng), j + 0.5f + spread * jitter(rng),
                                     k + 0.5f + spread * jitter(rng)));
    tree.insert(ps);
    ASSERT_EQ(tree.check_invariants(), "") << "round " << round;
  }
  // (A subtree no voxel face splits within 60 / 40 keeps a plane through a voxel, so a few
  // replacements may still need delete + insert.)
  const IkdTreeStats& s = tree.stats();
  EXPECT_GT(s.downsample_replaced, 20000);
  EXPECT_GE(s.replaced_in_place, s.downsample_replaced * 995 / 1000);
  EXPECT_EQ(tree.size(), 60u * 40u * 3u);
  EXPECT_LE(tree.node_count(), tree.size() + tree.size() / 200) << "deleted nodes pile up";
  EXPECT_LE(tree.height(), 2 * 13);  // log2(7200) ~ 12.8
}

TEST(IkdTree, EmptyTreeAnswersNothing) {
  IkdTree tree;
  std::vector<Neighbor> out{{Point::Zero(), 1.f}};
  tree.knn(Point::Zero(), 5, 10.f, out);
  EXPECT_TRUE(out.empty());
  tree.radius_search(Point::Zero(), 10.f, out);
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(tree.remove_box(Box{Point::Constant(-1), Point::Constant(1)}), 0u);
  EXPECT_EQ(tree.size(), 0u);
  EXPECT_TRUE(tree.bounding_box().empty());
  EXPECT_EQ(tree.height(), 0);
}

TEST(IkdTree, RejectsNonFinitePointsAndBadParams) {
  IkdTree tree;
  PointVector ps{Point(1, 2, 3), Point(std::nanf(""), 0, 0)};
  EXPECT_THROW(tree.insert(ps), std::invalid_argument);
  EXPECT_EQ(tree.size(), 0u) << "a rejected batch must leave the tree unchanged";
  IkdTreeParams bad;
  bad.balance_alpha = 0.4;
  EXPECT_THROW(IkdTree(bad, 0.1), std::invalid_argument);
  EXPECT_THROW(IkdTree({}, -1.0), std::invalid_argument);
}

class IkdTreeDownsampling : public ::testing::TestWithParam<bool> {};

TEST_P(IkdTreeDownsampling, KeepsOnePointPerVoxelNearestItsCentre) {
  const float voxel = 0.5f;
  std::mt19937 rng(7);
  IkdTreeParams params = sync_params();
  params.voxel_index = GetParam();
  IkdTree tree(params, voxel);
  std::map<std::tuple<std::int64_t, std::int64_t, std::int64_t>, Point> best;
  for (int batch = 0; batch < 40; ++batch) {
    PointVector ps(250);
    for (auto& p : ps) {
      p = random_point(rng, 6.f);
      const VoxelKey k = voxel_key(p, voxel);
      auto [it, fresh] = best.try_emplace({k.x, k.y, k.z}, p);
      if (!fresh && closer_to_center(p, it->second, voxel_center(k, voxel))) it->second = p;
    }
    tree.insert(ps);
  }
  const PointVector kept = tree.points();
  ASSERT_EQ(kept.size(), best.size());
  for (const Point& p : kept) {
    const VoxelKey k = voxel_key(p, voxel);
    EXPECT_EQ(best.at({k.x, k.y, k.z}), p);
  }
}

INSTANTIATE_TEST_SUITE_P(IndexOnAndOff, IkdTreeDownsampling, ::testing::Bool());

TEST(IkdTree, BuildIsBalancedAndSequentialInsertsStayBalanced) {
  PointVector ps;
  for (int i = 0; i < 4095; ++i) ps.emplace_back(static_cast<float>(i), 0.f, 0.f);
  IkdTree tree(sync_params());
  tree.build(ps);
  EXPECT_EQ(tree.height(), 12);  // a perfect tree of 2^12 - 1 nodes
  // Monotone inserts would make a plain kd-tree a list; re-balancing keeps the height
  // logarithmic: <= log_{1/alpha}(n) plus the unchecked small subtrees.
  IkdTree grown(sync_params());
  for (int i = 0; i < 20000; ++i) grown.insert({Point(static_cast<float>(i), 0.f, 0.f)});
  const double bound = std::log(20000.0) / std::log(1.0 / 0.8) + 16;
  EXPECT_LE(grown.height(), bound);
  EXPECT_GT(grown.stats().sync_rebuilds, 0);
}

TEST(IkdTree, DeletedNodesAreReclaimedSoMemoryStaysBounded) {
  std::mt19937 rng(11);
  IkdTree tree(sync_params(), 0.25);
  std::size_t first_cycle_bytes = 0;
  for (int cycle = 0; cycle < 12; ++cycle) {
    PointVector ps(5000);
    for (auto& p : ps) p = random_point(rng, 20.f);
    for (std::size_t i = 0; i < ps.size(); i += 500)
      tree.insert(PointVector(ps.begin() + static_cast<std::ptrdiff_t>(i),
                              ps.begin() + static_cast<std::ptrdiff_t>(i + 500)));
    tree.remove_box(Box{Point::Constant(-100), Point::Constant(100)});
    EXPECT_EQ(tree.size(), 0u);
    if (cycle == 0) first_cycle_bytes = tree.memory_bytes();
  }
  EXPECT_LE(tree.memory_bytes(), first_cycle_bytes * 3 / 2);
  // The empty tree's structure was pruned by the delete criterion, not kept as dead nodes.
  EXPECT_LE(tree.height(), 1);
}

TEST(IkdTree, BoundingBoxCoversExactlyTheValidPoints) {
  IkdTree tree(sync_params());
  tree.build({Point(0, 0, 0), Point(1, 2, 3), Point(-1, 5, 0), Point(4, -2, 1)});
  Box b = tree.bounding_box();
  EXPECT_EQ(b.min, Point(-1, -2, 0));
  EXPECT_EQ(b.max, Point(4, 5, 3));
  tree.remove_points({Point(-1, 5, 0)});
  b = tree.bounding_box();
  EXPECT_EQ(b.min, Point(0, -2, 0));
  EXPECT_EQ(b.max, Point(4, 2, 3));
}

}  // namespace
}  // namespace emvlio::map
