// emvlio bench sim: what the simulator costs per sensor and per simulated second (the
// real-time factor of `emvlio sim` is 1 s divided by the sim/second/* wall times). CPU is the
// whole process (the LiDAR worker and helper threads and llvmpipe's raster threads included).
#include <benchmark/benchmark.h>

#include <memory>

#include "estimator/io/config.hpp"
#include "sim/camera_synth.hpp"
#include "sim/imu_synth.hpp"
#include "sim/lidar_synth.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "tools/bench/bench_suites.hpp"

namespace emvlio::tools {
namespace {

common::RigParams bench_rig() {
  return io::load_params_file<common::RigParams>(default_config_dir() + "/rigs/sim_default.yaml");
}

// ci_quad walking from the first instant, built once.
std::shared_ptr<const sim::Simulation> quad(double duration_s) {
  sim::ScenarioParams s = sim::load_scenario("ci_quad");
  s.trajectory.still_start_s = 0.0;
  s.duration_s = duration_s;
  return std::make_shared<const sim::Simulation>(s, bench_rig());
}

void lidar_scan(benchmark::State& state) {
  const auto sim = quad(3.0);
  sim::LidarSynthesizer lidar(sim->trajectory(), sim->caster(), sim->rig().lidar, sim->scenario().noise, 1);
  std::int64_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(lidar.scan(common::from_seconds(0.1 * (k++ % 20))));
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * 65536.0, benchmark::Counter::kIsRate);
}

// Arg 0: what the streams carry (grey only, the scenario default mipmap_nearest); 1: grey
// only, trilinear; 2: grey + depth, trilinear (render(): previews, tests; the old stream path).
void camera_frame(benchmark::State& state) {
  const auto sim = quad(3.0);
  const auto filter = state.range(0) == 0 ? sim::CameraTextureFilter::kMipmapNearest : sim::CameraTextureFilter::kTrilinear;
  sim::CameraSynthesizer cams(sim->world(), sim->rig().cameras, filter);
  std::int64_t k = 0;
  render::Image grey;
  for (auto _ : state) {
    const auto T = sim->state_at(common::from_seconds(0.05 * (k++ % 40))).T_world_imu * sim->rig().cameras[0].T_imu_cam;
    if (state.range(0) < 2) {
      cams.render_grey(0, T, grey);
      benchmark::DoNotOptimize(grey.pixels.data());
    } else {
      benchmark::DoNotOptimize(cams.render(0, T));
    }
  }
}

void camera_noise(benchmark::State& state) {
  sim::CameraDegrader degrader(2.0, 1);
  common::CameraImage img;
  img.width = 720, img.height = 540;
  img.pixels.assign(720 * 540, 100);
  for (auto _ : state) benchmark::DoNotOptimize(degrader.apply(nullptr, img));
}

void imu_second(benchmark::State& state) {
  const auto sim = quad(3.0);
  sim::ImuSynthesizer imu(sim->trajectory(), sim->rig().imu, sim->scenario().noise, 1);
  std::int64_t k = 0;
  for (auto _ : state)
    for (int i = 0; i < 200; ++i) benchmark::DoNotOptimize(imu.sample(5'000'000 * k++));
}

// One simulated second of everything (IMU, 10 scans, state.range(0) cameras at 20 Hz), the
// LiDAR cast ahead on its worker thread (state.range(1) = 1) or inline (0): the worker
// lowers the wall time, not the CPU.
void second(benchmark::State& state) {
  const auto sim = quad(1.0);
  sim::SimOptions o;
  o.cameras = state.range(0) == 0 ? "none" : state.range(0) == 1 ? "front" : "all";
  o.prefetch_lidar = state.range(1) == 1;
  for (auto _ : state) {
    auto src = sim::make_sim_source(sim, o);
    std::size_t n = 0;
    while (auto m = src->next()) n += 1;
    benchmark::DoNotOptimize(n);
  }
}

BENCHMARK(lidar_scan)->Name("sim/lidar_scan_64x1024")->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(camera_frame)->Name("sim/camera_frame_720x540")->ArgName("mode")->Arg(0)->Arg(1)->Arg(2)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(camera_noise)->Name("sim/camera_noise_720x540")->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK(imu_second)->Name("sim/imu_200_samples")->MeasureProcessCPUTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(second)->Name("sim/second")->ArgNames({"cameras", "prefetch"})->Args({0, 1})->Args({1, 1})->Args({3, 0})->Args({3, 1})->Unit(benchmark::kMillisecond)->Iterations(3)->MeasureProcessCPUTime()->UseRealTime();

}  // namespace

int run_bench_sim(const Args& args) { return run_google_benchmarks("sim", args); }

}  // namespace emvlio::tools
