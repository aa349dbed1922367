// emvlio bench render: snapshots of 100k and 1M points at 1280x720 (full render, with the
// prepare / upload / draw / readback split as counters), PNG encoding of the 1M image, and a
// 720x540 radtan camera frame of a textured mesh world (the simulator's cameras).
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <map>
#include <memory>

#include "render/demo_scene.hpp"
#include "render/mesh_renderer.hpp"
#include "render/png.hpp"
#include "render/snapshot_renderer.hpp"
#include "sim/camera_synth.hpp"
#include "tools/bench/bench_suites.hpp"

namespace emvlio::tools {

namespace {

double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

// One context for the suite, made on the benchmark thread (contexts are thread-bound).
render::OffscreenContext& context() {
  static render::OffscreenContext ctx;
  return ctx;
}

const render::Scene& scene_of(std::size_t points) {
  static std::map<std::size_t, std::unique_ptr<render::Scene>> cache;
  auto& s = cache[points];
  if (!s) s = std::make_unique<render::Scene>(render::make_demo_scene(points));
  return *s;
}

render::View bench_view() {
  render::View v;
  v.mode = render::ViewMode::kOrbit;
  v.width = 1280;
  v.height = 720;
  return v;
}

void snapshot(benchmark::State& state) {
  const render::Scene& scene = scene_of(static_cast<std::size_t>(state.range(0)));
  render::SnapshotRenderer renderer(context());
  renderer.render(scene, bench_view());  // warm-up: shader JIT on first draw
  render::SnapshotStats sum;
  const double cpu0 = process_cpu_ms();
  for (auto _ : state) {
    const render::SnapshotResult r = renderer.render(scene, bench_view());
    benchmark::DoNotOptimize(r.image.pixels.data());
    sum.prepare_ms += r.stats.prepare_ms;
    sum.upload_ms += r.stats.upload_ms;
    sum.draw_ms += r.stats.draw_ms;
    sum.splat_ms += r.stats.splat_ms;
    sum.readback_ms += r.stats.readback_ms;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["prepare_ms"] = sum.prepare_ms / n;
  state.counters["upload_ms"] = sum.upload_ms / n;
  state.counters["draw_ms"] = sum.draw_ms / n;
  state.counters["splat_ms"] = sum.splat_ms / n;
  // CPU of all threads (llvmpipe's too): what the wall time is on an otherwise idle machine
  // with enough cores; the shared 2-core machine's wall times include waiting for others.
  state.counters["process_cpu_ms"] = (process_cpu_ms() - cpu0) / n;
  state.counters["readback_ms"] = sum.readback_ms / n;
}

void png_encode(benchmark::State& state) {
  render::SnapshotRenderer renderer(context());
  const render::Image image = renderer.render(scene_of(1000000), bench_view()).image;
  render::PngOptions options;
  options.compression_level = static_cast<int>(state.range(0));
  std::size_t bytes = 0;
  for (auto _ : state) bytes = render::encode_png(image, options).size();
  state.counters["kB"] = static_cast<double>(bytes) / 1024.0;
}

render::MeshWorld bench_world() {
  render::MeshWorld w;
  render::GreyTexture t;
  t.width = t.height = 512;
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 512; ++x)
      t.pixels.push_back(static_cast<std::uint8_t>(128 + 100 * std::sin(x * 0.11) * std::cos(y * 0.07)));
  w.textures.push_back(t);
  render::TexturedMesh m;  // a ground plane and 200 boxes' worth of wall quads
  m.vertices = {{-100.f, -100.f, 0.f}, {100.f, -100.f, 0.f}, {100.f, 100.f, 0.f}, {-100.f, 100.f, 0.f}};
  m.uvs = {{0.f, 0.f}, {40.f, 0.f}, {40.f, 40.f}, {0.f, 40.f}};
  m.indices = {0, 1, 2, 0, 2, 3};
  for (int i = 0; i < 200; ++i) {
    const float x = -90.f + 9.f * (i % 20), y = -90.f + 18.f * (i / 20);
    const auto base = static_cast<std::uint32_t>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), {{x, y, 0.f}, {x + 4.f, y, 0.f}, {x + 4.f, y, 6.f}, {x, y, 6.f}});
    m.uvs.insert(m.uvs.end(), {{0.f, 0.f}, {1.f, 0.f}, {1.f, 1.f}, {0.f, 1.f}});
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  w.meshes.push_back(m);
  return w;
}

void mesh_camera(benchmark::State& state) {
  render::MeshRenderer renderer(context(), bench_world());
  common::CameraParams front;  // the simulator's default front camera
  front.intrinsics << 360.0, 360.0, 360.0, 270.0;
  front.distortion << -0.05, 0.01, 0.0, 0.0;
  render::PinholeCamera cam = sim::to_pinhole(front);  // its radtan lens table
  if (state.range(0) == 0) cam.lens = nullptr;         // or an ideal pinhole
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // looking along +x, z up
  T.translation() = Eigen::Vector3d(-80.0, 0.0, 1.5);
  renderer.render(cam, T);  // warm-up and the remap table
  const double cpu0 = process_cpu_ms();
  for (auto _ : state) {
    T.translation().x() += 0.05;
    benchmark::DoNotOptimize(renderer.render(cam, T).grey.pixels.data());
  }
  state.counters["process_cpu_ms"] = (process_cpu_ms() - cpu0) / static_cast<double>(state.iterations());
}

}  // namespace

BENCHMARK(snapshot)->Name("render/snapshot_1280x720")->Arg(100000)->Arg(1000000)
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(png_encode)->Name("render/png_encode_1280x720")->Arg(1)->Arg(3)->Arg(6)
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(mesh_camera)->Name("render/mesh_camera_720x540")->Arg(0)->Arg(1)
    ->Unit(benchmark::kMillisecond)->UseRealTime();

// Medians of 5 repetitions unless the caller asks otherwise.
int run_bench_render(const Args& args) {
  Args all = {"--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true"};
  all.insert(all.end(), args.begin(), args.end());
  return run_google_benchmarks("render", all);
}

}  // namespace emvlio::tools
