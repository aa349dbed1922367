// emvlio bench frontend: the visual frontend on simulator frames made here (ci_quad's walk from
// 3 s, the three 720x540 cameras with the scenario's pixel noise), no files needed.
//   frontend/track_one_camera     one image through one FeatureTracker (150 features), defaults
//   frontend/track_one_camera_klt_only  the same without the affine re-alignment
//   frontend/track_three_cameras  a frame set of three cameras through MultiCameraFrontend,
//                                 two workers: wall time per set
// The frames are played forward and back (ping-pong), so every step is a real track of the
// walk's motion and features live on as in a run.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "estimator/io/config.hpp"
#include "estimator/vision/multi_camera_frontend.hpp"
#include "sim/camera_synth.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "tools/bench/bench_suites.hpp"

namespace emvlio::tools {

namespace {

constexpr int kFrames = 21;  // one second at 20 Hz

struct FrontendFrames {
  std::vector<common::CameraParams> cameras;
  std::vector<std::vector<common::CameraImage>> images;  // [frame][camera]
};

const FrontendFrames& frames() {
  static const FrontendFrames f = [] {
    FrontendFrames out;
    const auto rig = io::load_params_file<common::RigParams>(std::string(EMVLIO_CONFIG_DIR) +
                                                             "/rigs/sim_default.yaml");
    const sim::Simulation sim(sim::load_scenario("ci_quad"), rig);
    out.cameras = rig.cameras;
    sim::CameraSynthesizer synth(sim.world(), rig.cameras);
    std::vector<sim::CameraDegrader> noise;
    for (std::size_t c = 0; c < rig.cameras.size(); ++c)
      noise.emplace_back(sim.scenario().noise.camera_pixel_noise, 7 + c);
    for (int k = 0; k < kFrames; ++k) {
      const common::Timestamp t = common::from_seconds(3.0 + 0.05 * k);
      auto& set = out.images.emplace_back();
      for (std::size_t c = 0; c < rig.cameras.size(); ++c) {
        render::Image grey;
        synth.render_grey(c, sim.state_at(t).T_world_imu * rig.cameras[c].T_imu_cam, grey);
        common::CameraImage img{rig.cameras[c].id, t, grey.width, grey.height, grey.pixels};
        noise[c].apply(nullptr, img);
        set.push_back(std::move(img));
      }
    }
    return out;
  }();
  return f;
}

// 0, 1, ..., 20, 19, ..., 1, 0, 1, ...; stamps keep increasing so velocities stay finite.
int ping_pong(std::int64_t step) {
  const int period = 2 * (kFrames - 1);
  const int k = static_cast<int>(step % period);
  return k < kFrames ? k : period - k;
}

void track_one_camera(benchmark::State& state, const vision::FeatureTrackerParams& params) {
  const FrontendFrames& f = frames();
  vision::FeatureTracker tracker(f.cameras[0], 0, params);
  std::int64_t step = 0;
  double features = 0.0;
  for (auto _ : state) {
    state.PauseTiming();  // the copy is the bench's, not the tracker's
    common::CameraImage img = f.images[static_cast<std::size_t>(ping_pong(step))][0];
    img.stamp = common::from_seconds(0.05 * static_cast<double>(step++));
    state.ResumeTiming();
    const vision::TrackResult r = tracker.track(img);
    features += static_cast<double>(r.features.size());
  }
  state.counters["features"] = features / static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
}

void BM_TrackOneCamera(benchmark::State& state) { track_one_camera(state, vision::FeatureTrackerParams{}); }

// KLT alone, without the (default) affine re-alignment to each track's first patch.
void BM_TrackOneCameraKltOnly(benchmark::State& state) {
  vision::FeatureTrackerParams params;
  params.affine_refinement = false;
  track_one_camera(state, params);
}

void BM_TrackThreeCameras(benchmark::State& state) {
  const FrontendFrames& f = frames();
  vision::VisionParams params;
  params.workers = 2;
  vision::MultiCameraFrontend frontend(f.cameras, params);
  std::int64_t step = 0;
  for (auto _ : state) {
    state.PauseTiming();
    vision::FrameSet set{common::from_seconds(0.05 * static_cast<double>(step)), {}};
    for (const auto& img : f.images[static_cast<std::size_t>(ping_pong(step))]) {
      set.images.emplace_back(img);
      set.images.back()->stamp = set.stamp;
    }
    ++step;
    state.ResumeTiming();
    benchmark::DoNotOptimize(frontend.process(set));
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace

BENCHMARK(BM_TrackOneCamera)->Name("frontend/track_one_camera")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackOneCameraKltOnly)->Name("frontend/track_one_camera_klt_only")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrackThreeCameras)
    ->Name("frontend/track_three_cameras")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

int run_bench_frontend(const Args& args) { return run_google_benchmarks("frontend", args); }

}  // namespace emvlio::tools
