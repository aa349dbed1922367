// NeighborCache against its oracle: every answer must equal the map's own k-NN answer (same
// points, same order, same squared distances), whatever the query moves and wherever ties lie.
#include "estimator/registration/neighbor_cache.hpp"

#include <memory>
#include <optional>
#include <random>

#include <gtest/gtest.h>

#include "estimator/map/map_factory.hpp"
#include "tests/registration/grid_map.hpp"

namespace emvlio::registration {
namespace {

using map::Neighbor;

// Noisy planes and a random cloud, with exact duplicates: ties in distance are common.
common::PointVector clustered_cloud(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-10.f, 10.f), n(-0.02f, 0.02f);
  common::PointVector pts;
  for (int i = 0; i < 6000; ++i) pts.emplace_back(u(rng), u(rng), n(rng));           // floor
  for (int i = 0; i < 3000; ++i) pts.emplace_back(u(rng), 10.f + n(rng), 0.15f * u(rng) + 1.5f);
  for (int i = 0; i < 2000; ++i) pts.emplace_back(u(rng), u(rng), 0.3f * u(rng) + 3.f);
  for (int i = 0; i < 500; ++i) pts.push_back(pts[static_cast<std::size_t>(i) * 7]);  // duplicates
  return pts;
}

// A lattice: many neighbours at exactly equal distances, decided by neighbor_less alone.
common::PointVector lattice() {
  common::PointVector pts;
  for (int x = -20; x <= 20; ++x)
    for (int y = -20; y <= 20; ++y)
      for (int z = -2; z <= 2; ++z) pts.emplace_back(0.25f * x, 0.25f * y, 0.25f * z);
  return pts;
}

bool same_answer(const std::vector<Neighbor>& a, const std::vector<Neighbor>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].point != b[i].point || a[i].squared_distance != b[i].squared_distance) return false;
  return true;
}

bool same_points(const std::vector<Neighbor>& a, const std::vector<Neighbor>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].point != b[i].point) return false;
  return true;
}

struct Tally {
  int mismatches = 0, wrong_same_flag = 0;
  std::int64_t searches = 0, reuses = 0;
};

// Queries wander over `steps` iterations with shrinking moves (one in ten jumps far), as scan
// points do over the iterations of a match.
Tally wander(const map::NearestNeighborMap& m, const std::vector<common::Point>& starts, int k,
             float max_d, std::mt19937& rng) {
  std::normal_distribution<float> g(0.f, 1.f);
  std::uniform_int_distribution<int> jump(0, 9);
  NeighborCache cache;
  cache.reset(starts.size(), k, max_d, NeighborCacheParams{});
  std::vector<common::Point> q = starts;
  std::vector<std::optional<std::vector<Neighbor>>> previous(starts.size());
  std::vector<Neighbor> got, expected;
  Tally t;
  for (const float step : {0.f, 0.08f, 0.03f, 0.01f, 0.003f, 0.f}) {
    for (std::size_t i = 0; i < q.size(); ++i) {
      const float s = jump(rng) == 0 ? 1.5f : step;
      q[i] += s * common::Point(g(rng), g(rng), g(rng));
      const bool same = cache.nearest(i, m, q[i], got);
      m.knn(q[i], k, max_d, expected);
      t.mismatches += !same_answer(got, expected);
      t.wrong_same_flag += same != (previous[i] && same_points(got, *previous[i]));
      previous[i] = got;
    }
  }
  t.searches = cache.map_searches();
  t.reuses = cache.reuses();
  return t;
}

std::vector<common::Point> random_queries(std::mt19937& rng, int n, float extent) {
  std::uniform_real_distribution<float> u(-extent, extent);
  std::vector<common::Point> q;
  for (int i = 0; i < n; ++i) q.emplace_back(u(rng), u(rng), 0.5f * u(rng));
  return q;
}

TEST(NeighborCache, AnswersExactlyAsTheMapOnEveryStructure) {
  std::mt19937 rng(7);
  const common::PointVector cloud = clustered_cloud(rng);
  std::vector<std::unique_ptr<map::NearestNeighborMap>> maps;
  maps.push_back(std::make_unique<testing::GridMap>(1.0f));
  maps.push_back(map::make_nearest_neighbor_map(map::MapStructure::kIkdTree, map::MapParams{}));
  maps.push_back(map::make_nearest_neighbor_map(map::MapStructure::kKdTree, map::MapParams{}));
  for (auto& m : maps) {
    m->rebuild(cloud);
    for (const int k : {1, 5, 8}) {
      const Tally t = wander(*m, random_queries(rng, 400, 11.f), k, 1.0f, rng);
      EXPECT_EQ(t.mismatches, 0) << "k " << k;
      EXPECT_EQ(t.wrong_same_flag, 0) << "k " << k;
      // Small moves are answered from the candidates; the first query and jumps search.
      EXPECT_GT(t.reuses, t.searches) << "k " << k;
    }
  }
}

TEST(NeighborCache, TiesOnALatticeFollowTheMapsOrder) {
  std::mt19937 rng(11);
  testing::GridMap m(0.5f);
  m.rebuild(lattice());
  std::vector<common::Point> starts;  // on lattice points, cell centres and midpoints
  for (int i = 0; i < 200; ++i) {
    std::uniform_int_distribution<int> c(-16, 16), h(0, 2);
    starts.emplace_back(0.25f * c(rng) + 0.125f * h(rng), 0.25f * c(rng) + 0.125f * h(rng), 0.125f * h(rng));
  }
  for (const int k : {4, 6}) {
    const Tally t = wander(m, starts, k, 0.6f, rng);
    EXPECT_EQ(t.mismatches, 0) << "k " << k;
    EXPECT_EQ(t.wrong_same_flag, 0) << "k " << k;
  }
}

TEST(NeighborCache, SparseMapsAndEmptyAnswersStayExact) {
  std::mt19937 rng(3);
  testing::GridMap m(1.0f);
  common::PointVector sparse;
  std::uniform_real_distribution<float> u(-5.f, 5.f);
  for (int i = 0; i < 60; ++i) sparse.emplace_back(u(rng), u(rng), u(rng));
  m.rebuild(sparse);  // most queries find fewer than k within max_distance, many none
  const Tally t = wander(m, random_queries(rng, 300, 6.f), 5, 1.0f, rng);
  EXPECT_EQ(t.mismatches, 0);
  EXPECT_EQ(t.wrong_same_flag, 0);
  EXPECT_GT(t.reuses, 0);
}

}  // namespace
}  // namespace emvlio::registration
