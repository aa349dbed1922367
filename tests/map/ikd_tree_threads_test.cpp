// The background rebuild (second thread, double buffering). Run under ThreadSanitizer as
// documented in estimator/map/README.md; here it must also give exactly the oracle's answers,
// whatever the worker's timing.
#include <random>

#include <gtest/gtest.h>

#include "estimator/map/ikd_tree.hpp"
#include "tests/map/brute_force_map.hpp"

namespace emvlio::map {
namespace {

using testing::BruteForceMap;
using testing::random_point;
using testing::same_neighbors;

IkdTreeParams background_params() {
  IkdTreeParams p;
  p.background_rebuild = true;
  p.background_min_points = 64;  // almost every rebuild goes to the worker
  return p;
}

TEST(IkdTreeThreads, BackgroundRebuildsMatchBruteForceAndNeverBlockSearches) {
  std::mt19937 rng(5);
  IkdTree tree(background_params(), 0.3);
  BruteForceMap oracle(0.3f);
  std::vector<Neighbor> got;
  int searches_during_rebuild = 0;
  for (int step = 0; step < 600; ++step) {
    PointVector ps(80);
    // A drifting cloud: the tree grows on one side, the other side gets box-deleted.
    const Point shift(static_cast<float>(step) * 0.05f, 0.f, 0.f);
    for (auto& p : ps) p = random_point(rng, 8.f) + shift;
    tree.insert(ps);
    oracle.insert(ps);
    if (step % 7 == 0) {
      const Box old{Point::Constant(-100.f), Point(shift.x() - 3.f, 100.f, 100.f)};
      ASSERT_EQ(tree.remove_box(old), oracle.remove_box(old));
    }
    if (step % 5 == 0 && !oracle.points().empty()) {
      const Point victim = oracle.points()[rng() % oracle.points().size()];
      ASSERT_EQ(tree.remove_points({victim}), oracle.remove_point(victim));
    }
    ASSERT_EQ(tree.size(), oracle.points().size());
    if (step % 20 == 0) {
      ASSERT_EQ(tree.check_invariants(), "") << "step " << step;
    }
    for (int i = 0; i < 5; ++i) {
      if (tree.background_in_flight()) ++searches_during_rebuild;
      const Point q = random_point(rng, 8.f) + shift;
      tree.knn(q, 5, 2.f, got);
      ASSERT_TRUE(same_neighbors(got, oracle.knn(q, 5, 2.f))) << "step " << step;
    }
  }
  tree.wait_for_background();
  EXPECT_FALSE(tree.background_in_flight());
  EXPECT_EQ(tree.points(), oracle.sorted_points());
  EXPECT_GT(tree.stats().background_rebuilds, 0);
  EXPECT_GT(searches_during_rebuild, 0) << "no search ran while the worker was rebuilding";
}

TEST(IkdTreeThreads, SameResultWithAndWithoutTheWorker) {
  IkdTreeParams sync = background_params();
  sync.background_rebuild = false;
  sync.voxel_index = false;  // and with the box-search downsampling
  IkdTree a(background_params(), 0.25), b(sync, 0.25);
  std::mt19937 rng(9);
  for (int step = 0; step < 200; ++step) {
    PointVector ps(100);
    for (auto& p : ps) p = random_point(rng, 10.f);
    a.insert(ps);
    b.insert(ps);
    if (step % 20 == 19) {
      const Box box{Point::Constant(-2.f), Point::Constant(3.f)};
      EXPECT_EQ(a.remove_box(box), b.remove_box(box));
    }
  }
  EXPECT_EQ(a.points(), b.points());
  std::vector<Neighbor> na, nb;
  for (int i = 0; i < 200; ++i) {
    const Point q = random_point(rng, 10.f);
    a.knn(q, 5, 1e9f, na);
    b.knn(q, 5, 1e9f, nb);
    ASSERT_TRUE(same_neighbors(na, nb));
  }
}

TEST(IkdTreeThreads, DestroyingWithARebuildInFlightIsSafe) {
  std::mt19937 rng(3);
  for (int round = 0; round < 6; ++round) {
    IkdTree tree(background_params(), 0.0);
    PointVector ps(3000);
    for (auto& p : ps) p = Point(static_cast<float>(rng() % 1000), 0.f, 0.f);
    tree.insert(ps);  // monotone-ish growth triggers rebuilds; destroyed right away
    EXPECT_EQ(tree.size(), ps.size());
  }
}

}  // namespace
}  // namespace emvlio::map
