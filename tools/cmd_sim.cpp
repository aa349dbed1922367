// emvlio sim: a simulated multi-camera + LiDAR + IMU sequence with ground truth, written as a
// sequence folder or a ROS1 bag through the io writers (so it reads back like recorded data).
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"
#include "estimator/io/sequence_writer.hpp"
#include "render/png.hpp"
#include "sim/preview.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {
namespace {

namespace fs = std::filesystem;

struct SimArgs {
  std::string scenario, out, format = "folder", cameras = "all", preview;
  std::string rig = default_config_dir() + "/rigs/sim_default.yaml";
  int seed = -1;
  double preview_at_s = -1.0;
  std::vector<std::string> sets;
};

void write_png(const std::string& path, const render::Image& img) {
  const auto bytes = render::encode_png(img);
  io::write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

// Top view and one frame per camera as PNGs (README pictures, a quick look at a scenario).
void write_previews(const sim::Simulation& sim, const std::string& dir, double at_s) {
  fs::create_directories(dir);
  const std::string stem = dir + "/sim_" + sim.scenario().name;
  write_png(stem + "_top.png", sim::top_view(sim));
  const auto frames = sim::camera_frames(sim, common::from_seconds(at_s));
  for (std::size_t i = 0; i < frames.size(); ++i)
    write_png(stem + "_" + sim.rig().cameras[i].id + ".png", frames[i]);
  std::cerr << "emvlio sim: previews written to " << stem << "_*.png\n";
}

// Writes on a second thread, so encoding and disk I/O overlap the simulation. One queue in
// order: the files never depend on timing. A writer error is rethrown by push() or finish().
class WriterThread {
 public:
  explicit WriterThread(io::SequenceWriter& writer) : writer_(writer), thread_([this] { loop(); }) {}
  ~WriterThread() {
    if (thread_.joinable()) {
      stop();
      thread_.join();
    }
  }
  void push(io::Measurement m) {
    std::unique_lock<std::mutex> lock(mutex_);
    not_full_.wait(lock, [&] { return queue_.size() < kMaxQueued || error_; });
    if (error_) std::rethrow_exception(error_);
    queue_.push_back(std::move(m));
    not_empty_.notify_one();
  }
  void finish() {
    stop();
    thread_.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  static constexpr std::size_t kMaxQueued = 64;
  void stop() {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
    not_empty_.notify_one();
  }
  void loop() {
    for (;;) {
      std::unique_lock<std::mutex> lock(mutex_);
      not_empty_.wait(lock, [&] { return !queue_.empty() || done_; });
      if (queue_.empty()) return;
      io::Measurement m = std::move(queue_.front());
      queue_.pop_front();
      not_full_.notify_one();
      lock.unlock();
      try {
        writer_.write(m);
      } catch (...) {
        lock.lock();
        error_ = std::current_exception();
        not_full_.notify_all();
        return;
      }
    }
  }
  io::SequenceWriter& writer_;
  std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<io::Measurement> queue_;
  bool done_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

std::unique_ptr<io::SequenceWriter> make_writer(const SimArgs& a, const std::string& name,
                                                const common::RigParams& rig) {
  if (a.format == "folder") return io::create_folder_writer(a.out, rig);
  fs::create_directories(a.out);
  io::write_file_atomically(a.out + "/rig.yaml", io::params_to_yaml(rig));
  return io::create_bag_writer(a.out + "/" + name + ".bag", rig);
}

// Every frame and scan is a 0.4-3 MB buffer that lives for one trip through the writer queue.
// glibc serves such blocks with fresh mmaps (and trims freed heap top) by default, so each one
// page-faults its memory in again: ~0.2 s of kernel time per simulated second. Keeping them in
// the heap reuses the pages (measured: sys time 1.66 s -> 0.60 s for 5 s of ci_quad).
void keep_large_buffers_in_the_heap() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace

int run_sim(const Args& args) {
  SimArgs a;
  ArgParser p("sim", "Simulates a scenario (config/scenarios/NAME.yaml or a YAML file) for a rig and\n"
                     "writes it with groundtruth.tum (the rig's ground-truth frame, T_imu_groundtruth;\n"
                     "200 Hz) and the rig yaml: as a\n"
                     "sequence folder in --out, or as --out/NAME.bag (+ NAME.groundtruth.tum, rig.yaml).");
  p.option("--scenario", a.scenario, "scenario name or YAML file", "NAME|FILE")
      .option("--out", a.out, "output directory", "DIR")
      .option("--format", a.format, "folder | bag", "FORMAT")
      .option("--seed", a.seed, "sensor noise seed (default: the scenario's)")
      .option("--cameras", a.cameras, "cameras to render: all | none | id,id,...", "LIST")
      .option("--rig", a.rig, "sensor rig YAML or a shipped rig's name (ncd_multi)", "FILE")
      .repeated("--set", a.sets, "override a scenario key (rig keys as rig.a.b=v)", "KEY=VALUE")
      .option("--preview", a.preview, "also write a top view and camera frames (PNG) here", "DIR")
      .option("--preview-at", a.preview_at_s, "time of the preview frames [s] (default: mid-run)");
  if (!p.parse(args)) return 0;
  if (a.scenario.empty()) throw UsageError("--scenario is required");
  if (a.out.empty() && a.preview.empty()) throw UsageError("--out (or --preview) is required");
  if (a.format != "folder" && a.format != "bag") throw UsageError("--format must be folder or bag");
  std::vector<io::ConfigOverride> scenario_sets, rig_sets;
  for (const auto& s : a.sets) {
    io::ConfigOverride o = io::parse_override(s);
    if (o.key_path.rfind("rig.", 0) == 0) o.key_path = o.key_path.substr(4), rig_sets.push_back(o);
    else scenario_sets.push_back(o);
  }
  const auto rig = io::load_params_file<common::RigParams>(rig_path(a.rig), rig_sets);
  const sim::ScenarioParams scenario = sim::load_scenario(a.scenario, scenario_sets);
  const auto sim = std::make_shared<const sim::Simulation>(scenario, rig);
  if (!a.preview.empty()) write_previews(*sim, a.preview, a.preview_at_s >= 0 ? a.preview_at_s : 0.5 * scenario.duration_s);
  if (a.out.empty()) return 0;

  keep_large_buffers_in_the_heap();
  const auto t0 = std::chrono::steady_clock::now();
  sim::SimOptions options;
  options.cameras = a.cameras;
  if (a.seed >= 0) options.seed = static_cast<std::uint64_t>(a.seed);
  auto source = sim::make_sim_source(sim, options);
  auto writer = make_writer(a, scenario.name, source->rig());
  {
    WriterThread pipe(*writer);
    while (auto m = source->next()) pipe.push(std::move(*m));
    pipe.finish();
  }
  io::Trajectory gt = sim->ground_truth(200.0);
  for (auto& pose : gt) pose.T_world_imu = pose.T_world_imu * rig.T_imu_groundtruth;
  writer->write_groundtruth(gt);
  writer->close();
  io::write_file_atomically(a.out + "/scenario.yaml", io::params_to_yaml(scenario));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const io::SourceStats st = source->stats();
  std::fprintf(stderr, "emvlio sim: %s -> %s (%s): %lld IMU, %lld scans, %lld images in %.2f s "
               "(%.2fx real time)\n", scenario.name.c_str(), a.out.c_str(), a.format.c_str(),
               static_cast<long long>(st.imu_samples), static_cast<long long>(st.lidar_scans),
               static_cast<long long>(st.camera_images), wall, scenario.duration_s / wall);
  for (const auto& [reason, n] : st.dropped)
    std::fprintf(stderr, "  dropped by fault: %s %lld\n", reason.c_str(), static_cast<long long>(n));
  return 0;
}

}  // namespace emvlio::tools
