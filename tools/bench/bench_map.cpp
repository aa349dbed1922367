// emvlio bench map: the ikd-Tree against the static kd-tree baseline (pcl::KdTreeFLANN) on a
// LiDAR-like stream. The stream is a ray-cast synthetic drive generated here (a street of
// buildings, parked cars and poles over a ground plane; 32 rings x 240 azimuths, 0.4 m
// voxels, ~5.3k points per scan as in issue 6's "~5k"; 300 azimuths gave 6.2k), so the suite
// needs neither the simulator nor data files.
// Figures at map sizes of 100k / 250k / 500k points (issue 6): incremental update per scan
// (main thread, and the worker's rebuild time per scan), 5k 5-NN queries, the baseline's
// whole-map and 50 m local-map rebuilds, and heap use measured with mallinfo2().
#include <malloc.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "estimator/map/ikd_tree.hpp"
#include "estimator/map/kd_tree_map.hpp"
#include "estimator/map/voxel.hpp"
#include "tools/args.hpp"
#include "tools/bench/bench_suites.hpp"

namespace emvlio::tools {

namespace {

using map::Box;
using common::Point;
using common::PointVector;

constexpr float kVoxel = 0.4f;
constexpr int kRings = 32, kAzimuths = 240;
constexpr float kMaxRange = 80.f, kSensorHeight = 1.8f, kStepM = 2.0f;
constexpr std::size_t kSizes[] = {100000, 250000, 500000};
constexpr int kUpdateScans = 30;  // scans timed per update benchmark

struct Drive {
  std::vector<Box> boxes;
  std::vector<Point> sensors;
  std::vector<PointVector> scans;     // world frame, voxel-downsampled
  std::vector<std::size_t> map_size;  // distinct voxels after inserting scans [0, i]
};

// Buildings on both sides of a street along x, cars at the kerbs, poles on the pavement.
std::vector<Box> make_street(float length, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<Box> boxes;
  for (float side : {-1.f, 1.f}) {
    for (float x = -60.f; x < length;) {
      const float len = 8.f + 30.f * u(rng), depth = 10.f + 15.f * u(rng);
      const float y0 = side * (12.f + 4.f * u(rng)), y1 = y0 + side * depth;
      boxes.push_back({Point(x, std::min(y0, y1), 0.f),
                       Point(x + len, std::max(y0, y1), 5.f + 20.f * u(rng))});
      x += len + 2.f + 10.f * u(rng);
    }
    for (float x = -60.f; x < length; x += 6.f + 20.f * u(rng)) {
      const float y = side * (6.f + 0.5f * u(rng));
      boxes.push_back({Point(x, y - 0.9f, 0.f), Point(x + 4.3f, y + 0.9f, 1.5f)});
    }
    for (float x = -60.f; x < length; x += 15.f + 10.f * u(rng)) {
      const float y = side * 9.5f;
      boxes.push_back({Point(x, y - 0.15f, 0.f), Point(x + 0.3f, y + 0.15f, 6.f)});
    }
  }
  return boxes;
}

// Nearest hit of the ray o + t d (t in (0, t_max]) with the ground z = 0 and the boxes.
float cast(const Point& o, const Point& d, const std::vector<const Box*>& boxes) {
  float best = kMaxRange;
  if (d.z() < 0.f) best = std::min(best, -o.z() / d.z());
  for (const Box* b : boxes) {
    float t0 = 0.f, t1 = best;
    for (int a = 0; a < 3 && t0 <= t1; ++a) {
      const float inv = 1.f / d[a];
      float ta = (b->min[a] - o[a]) * inv, tb = (b->max[a] - o[a]) * inv;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 <= t1 && t0 > 0.f) best = t0;
  }
  return best;
}

PointVector downsample(const PointVector& pts) {
  std::unordered_map<map::VoxelKey, Point, map::VoxelKeyHash> cells;
  PointVector order;  // first-seen order of voxels keeps the ring order of the scan
  for (const Point& p : pts) {
    const auto key = map::voxel_key(p, kVoxel);
    auto [it, fresh] = cells.try_emplace(key, p);
    if (fresh)
      order.push_back(p);
    else if (map::closer_to_center(p, it->second, map::voxel_center(key, kVoxel)))
      it->second = p;
  }
  for (Point& p : order) p = cells.at(map::voxel_key(p, kVoxel));
  return order;
}

PointVector scan_at(const Point& sensor, const std::vector<Box>& world, std::mt19937& rng) {
  std::vector<const Box*> near;
  for (const Box& b : world)
    if (b.max.x() > sensor.x() - kMaxRange && b.min.x() < sensor.x() + kMaxRange)
      near.push_back(&b);
  std::normal_distribution<float> noise(0.f, 0.02f);
  PointVector pts;
  pts.reserve(kRings * kAzimuths);
  for (int r = 0; r < kRings; ++r) {
    const float el = (-25.f + 40.f * static_cast<float>(r) / (kRings - 1)) * 3.14159265f / 180.f;
    for (int a = 0; a < kAzimuths; ++a) {
      const float az = 2.f * 3.14159265f * static_cast<float>(a) / kAzimuths;
      const Point d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const float t = cast(sensor, d, near);
      if (t < kMaxRange && t > 1.f) pts.push_back(sensor + d * (t + noise(rng)));
    }
  }
  return downsample(pts);
}

// Drives until the map (one point per voxel) exceeds the largest size by 15%.
const Drive& drive() {
  static const Drive d = [] {
    Drive out;
    std::mt19937 rng(42);
    out.boxes = make_street(1500.f, rng);
    std::unordered_set<map::VoxelKey, map::VoxelKeyHash> seen;
    for (int i = 0; seen.size() < kSizes[2] * 115 / 100 && i < 1200; ++i) {
      const float x = kStepM * static_cast<float>(i);
      const Point sensor(x, 2.f * std::sin(x / 40.f), kSensorHeight);
      out.sensors.push_back(sensor);
      out.scans.push_back(scan_at(sensor, out.boxes, rng));
      for (const Point& p : out.scans.back()) seen.insert(map::voxel_key(p, kVoxel));
      out.map_size.push_back(seen.size());
    }
    std::size_t total = 0;
    for (const auto& s : out.scans) total += s.size();
    std::fprintf(stderr, "map bench: %zu scans, %.0f points per scan, map %zu points\n",
                 out.scans.size(), static_cast<double>(total) / out.scans.size(),
                 out.map_size.back());
    return out;
  }();
  return d;
}

// The first scan whose insertion finds the map at >= n points.
std::size_t scan_index_at(std::size_t n) {
  const Drive& d = drive();
  for (std::size_t i = 0; i < d.map_size.size(); ++i)
    if (d.map_size[i] >= n) return i + 1;
  return d.map_size.size() - 1;
}

std::size_t heap_bytes() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

// The tree's tuning for this run: the defaults, or --ikd.<key>=<value> from the command line.
map::IkdTreeParams& tuned_params() {
  static map::IkdTreeParams p;
  return p;
}

enum class Variant { kDefault, kSync, kBoxSearch };

map::IkdTreeParams ikd_params(Variant v = Variant::kDefault) {
  map::IkdTreeParams p = tuned_params();
  if (v == Variant::kSync) p.background_rebuild = false;
  if (v == Variant::kBoxSearch) p.voxel_index = false;  // the paper's on-tree search only
  return p;
}

// Takes the --ikd.* options out of args (the rest goes to Google Benchmark).
Args parse_tuning(const Args& args) {
  Args rest;
  map::IkdTreeParams& p = tuned_params();
  for (const std::string& a : args) {
    const auto eq = a.find('=');
    if (a.rfind("--ikd.", 0) != 0 || eq == std::string::npos) {
      rest.push_back(a);
      continue;
    }
    const std::string key = a.substr(6, eq - 6), value = a.substr(eq + 1);
    if (key == "balance_alpha") p.balance_alpha = std::stod(value);
    else if (key == "delete_alpha") p.delete_alpha = std::stod(value);
    else if (key == "min_unbalanced_size") p.min_unbalanced_size = std::stoi(value);
    else if (key == "background_min_points") p.background_min_points = std::stoi(value);
    else throw UsageError("unknown option " + a);
  }
  return rest;
}

// The ikd-Tree after inserting the stream up to map size n (cached: searches do not change it).
struct GrownTree {
  std::unique_ptr<map::IkdTree> tree;
  std::size_t next_scan = 0;
  std::size_t heap = 0;  // bytes the tree holds, by mallinfo2
};

const GrownTree& grown_tree(std::size_t n) {
  static std::map<std::size_t, GrownTree> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  GrownTree g;
  drive();  // built before the heap is measured
  const std::size_t before = heap_bytes();
  g.tree = std::make_unique<map::IkdTree>(ikd_params(), kVoxel);
  g.next_scan = scan_index_at(n);
  for (std::size_t i = 0; i < g.next_scan; ++i) g.tree->insert(drive().scans[i]);
  g.tree->wait_for_background();
  g.heap = heap_bytes() - before;
  return cache.emplace(n, std::move(g)).first->second;
}

void set_map_counters(benchmark::State& state, std::size_t map_points) {
  state.counters["map_points"] = static_cast<double>(map_points);
}

void bm_ikd_update(benchmark::State& state, std::size_t n, Variant variant) {
  const Drive& d = drive();
  map::IkdTree tree(ikd_params(variant), kVoxel);
  const std::size_t first = scan_index_at(n);
  for (std::size_t i = 0; i < first; ++i) tree.insert(d.scans[i]);
  tree.wait_for_background();
  const map::IkdTreeStats s0 = tree.stats();
  const std::int64_t bg0 = s0.background_ns;
  const std::size_t size0 = tree.size();
  std::size_t i = first, points = 0;
  for (auto _ : state) {
    tree.insert(d.scans[i]);
    points += d.scans[i].size();
    i = std::min(i + 1, d.scans.size() - 1);
  }
  tree.wait_for_background();  // after the timed loop: the worker's share is counted, not waited for
  const double scans = static_cast<double>(state.iterations());
  state.counters["bg_ms_per_scan"] =
      static_cast<double>(tree.stats().background_ns - bg0) / 1e6 / scans;
  state.counters["points_per_scan"] = static_cast<double>(points) / scans;
  state.counters["map_growth"] = static_cast<double>(tree.size() - size0);
  const map::IkdTreeStats& s1 = tree.stats();
  state.counters["replaced_per_scan"] =
      static_cast<double>(s1.downsample_replaced - s0.downsample_replaced) / scans;
  state.counters["in_place_per_scan"] =
      static_cast<double>(s1.replaced_in_place - s0.replaced_in_place) / scans;
  state.counters["rebuilt_pts_per_scan"] =
      static_cast<double>(s1.rebuilt_points - s0.rebuilt_points) / scans;
  set_map_counters(state, size0);
}

constexpr float kNoLimit = std::numeric_limits<float>::infinity();

void bm_ikd_knn(benchmark::State& state, std::size_t n) {
  const GrownTree& g = grown_tree(n);
  const PointVector& queries = drive().scans[g.next_scan];
  std::vector<map::Neighbor> out;
  for (auto _ : state)
    for (const Point& q : queries) {
      g.tree->knn(q, 5, kNoLimit, out);
      benchmark::DoNotOptimize(out.data());
    }
  state.counters["queries"] = static_cast<double>(queries.size());
  state.counters["heap_MB"] = static_cast<double>(g.heap) / 1e6;
  state.counters["reported_MB"] = static_cast<double>(g.tree->memory_bytes()) / 1e6;
  state.counters["nodes"] = static_cast<double>(g.tree->node_count());
  state.counters["free_nodes"] = static_cast<double>(g.tree->free_node_count());
  set_map_counters(state, g.tree->size());
}

// The map's points, or those within radius of the sensor (LIO-SAM's local map).
PointVector map_points(const GrownTree& g, float radius) {
  PointVector pts = g.tree->points();
  if (radius > 0.f) {
    const Point s = drive().sensors[g.next_scan];
    pts.erase(std::remove_if(pts.begin(), pts.end(),
                             [&](const Point& p) { return (p - s).norm() > radius; }),
              pts.end());
  }
  return pts;
}

void bm_kd_knn(benchmark::State& state, std::size_t n, float radius) {
  const GrownTree& g = grown_tree(n);
  const PointVector pts = map_points(g, radius);
  const std::size_t before = heap_bytes();
  map::KdTreeMap kd(0.0);
  kd.rebuild(pts);
  const std::size_t heap = heap_bytes() - before;
  const PointVector& queries = drive().scans[g.next_scan];
  std::vector<map::Neighbor> out;
  for (auto _ : state)
    for (const Point& q : queries) {
      kd.knn(q, 5, kNoLimit, out);
      benchmark::DoNotOptimize(out.data());
    }
  state.counters["queries"] = static_cast<double>(queries.size());
  state.counters["heap_MB"] = static_cast<double>(heap) / 1e6;
  set_map_counters(state, kd.size());
}

void bm_kd_rebuild(benchmark::State& state, std::size_t n, float radius) {
  const PointVector pts = map_points(grown_tree(n), radius);
  map::KdTreeMap kd(0.0);
  for (auto _ : state) kd.rebuild(pts);
  set_map_counters(state, pts.size());
}

void register_benchmarks() {
  auto ms = [](benchmark::internal::Benchmark* b) { return b->Unit(benchmark::kMillisecond); };
  for (std::size_t n : kSizes) {
    const std::string k = std::to_string(n / 1000) + "k";
    for (auto [name, v] : {std::pair{"ikd_update", Variant::kDefault},
                           std::pair{"ikd_update_sync", Variant::kSync},
                           std::pair{"ikd_update_boxsearch", Variant::kBoxSearch}})
      ms(benchmark::RegisterBenchmark(("map/" + std::string(name) + "/" + k).c_str(),
                                      bm_ikd_update, n, v))
          ->Iterations(kUpdateScans);
    ms(benchmark::RegisterBenchmark(("map/ikd_knn5/" + k).c_str(), bm_ikd_knn, n));
    ms(benchmark::RegisterBenchmark(("map/kd_knn5/" + k).c_str(), bm_kd_knn, n, 0.f));
    ms(benchmark::RegisterBenchmark(("map/kd_knn5_local50m/" + k).c_str(), bm_kd_knn, n, 50.f));
    ms(benchmark::RegisterBenchmark(("map/kd_rebuild_whole/" + k).c_str(), bm_kd_rebuild, n, 0.f));
    ms(benchmark::RegisterBenchmark(("map/kd_rebuild_local50m/" + k).c_str(), bm_kd_rebuild, n, 50.f));
  }
}

}  // namespace

int run_bench_map(const Args& args) {
  const Args rest = parse_tuning(args);
  static const bool registered = (register_benchmarks(), true);
  (void)registered;
  return run_google_benchmarks("map", rest);
}

}  // namespace emvlio::tools
