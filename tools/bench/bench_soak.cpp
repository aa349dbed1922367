// emvlio bench soak: a long run of a repeated walk (a looping scenario with its duration
// raised), in this process as a server job runs it, to show that nothing grows with run
// length: at fixed sensor-time checkpoints it builds a snapshot (Odometry::snapshot, what the
// server publishes) and times it, and reads the process's resident memory. Prints the
// checkpoints and the ratios between the window around --early and the last window, and the
// LIO's own cost per scan (estimator thread CPU plus the map worker's) in the first and the
// last --cpu-window seconds of sensor time (issue #19: time per scan flat over an hour).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <malloc.h>
#include <string>
#include <vector>

#include "estimator/common/time.hpp"
#include "estimator/eval/evaluation.hpp"
#include "runner/run_config.hpp"
#include "runner/run_input.hpp"
#include "runner/run_loop.hpp"
#include "tools/args.hpp"
#include "tools/bench/bench_suites.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {
namespace {

double rss_mb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0.0;
}

struct Checkpoint {
  double sensor_s = 0, snapshot_ms = 0, rss_mb = 0;
  double heap_mb = 0;  // allocated and in use (malloc's own count), against RSS
  std::size_t map_points = 0, trajectory_poses = 0, keyframes = 0;
  odometry::MemoryFootprint footprint;
};

double heap_in_use_mb() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd) / (1024.0 * 1024.0);
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// One batch of scans as the run loop delivered it: their stamps and estimator-thread CPU, and
// the map worker's cumulative CPU after them (its rebuilds are not attributable to one scan).
struct ScanBatch {
  std::vector<double> stamp_s, cpu_ms;
  double map_worker_cpu_ms = 0;
};

class SoakObserver : public runner::RunObserver {
 public:
  explicit SoakObserver(double every_s) : every_s_(every_s) {}
  void on_scans(const std::vector<odometry::ScanReport>& reports, const odometry::Odometry& odo,
                const runner::RunProgress& p) override {
    record_scans(reports, odo);
    if (p.sensor_time_s < next_s_) return;
    next_s_ += every_s_;
    Checkpoint c;
    c.sensor_s = p.sensor_time_s;
    // The median of five builds: one build is tens of microseconds, less than a scheduler tick.
    std::vector<double> ms;
    std::shared_ptr<const odometry::OdometrySnapshot> snap;
    for (int i = 0; i < 5; ++i) {
      snap.reset();
      const auto t0 = std::chrono::steady_clock::now();
      snap = odo.snapshot();
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    c.snapshot_ms = median_of(ms);
    c.rss_mb = rss_mb();
    c.heap_mb = heap_in_use_mb();
    c.footprint = odo.footprint();
    c.map_points = snap->map_points.size();
    c.trajectory_poses = snap->trajectory.size();
    c.keyframes = snap->keyframes.size();
    checkpoints.push_back(c);
    std::fprintf(stderr,
                 "bench soak: t %7.0f s  snapshot %7.3f ms  RSS %7.1f MB  heap %7.1f MB  sample %zu  poses %zu"
                 "  keyframes %zu  map %zu pts %.1f MB  loops %zu  loop closure CPU %.1f s, backlog %zu  health %s\n",
                 c.sensor_s, c.snapshot_ms, c.rss_mb, c.heap_mb, c.map_points, c.trajectory_poses, c.keyframes,
                 c.footprint.map_points, c.footprint.map_bytes / 1048576.0, snap->loops.size(),
                 1e-3 * odo.loop_closure_cpu_ms(), odo.loop_closure_backlog(), odometry::health_name(p.health));
  }
  std::vector<Checkpoint> checkpoints;
  std::vector<ScanBatch> batches;

 private:
  void record_scans(const std::vector<odometry::ScanReport>& reports, const odometry::Odometry& odo) {
    if (reports.empty()) return;
    ScanBatch b;
    for (const auto& r : reports) {
      b.stamp_s.push_back(common::to_seconds(r.stamp));
      b.cpu_ms.push_back(r.total_cpu_ms);
    }
    b.map_worker_cpu_ms = odo.map_worker_cpu_ms();
    batches.push_back(std::move(b));
  }
  double every_s_;
  double next_s_ = 0.0;
};

// Median snapshot time and RSS over the checkpoints within [from, to] s.
std::pair<double, double> window(const std::vector<Checkpoint>& cs, double from, double to) {
  std::vector<double> ms, rss;
  for (const auto& c : cs)
    if (c.sensor_s >= from && c.sensor_s <= to) ms.push_back(c.snapshot_ms), rss.push_back(c.rss_mb);
  return {median_of(ms), median_of(rss)};
}

// The LIO's cost in the scans stamped within [from, to): the median estimator-thread CPU per
// scan, and the map worker's CPU in that span spread over its scans.
struct CpuWindow {
  std::size_t scans = 0;
  double median_cpu_ms = 0, worker_cpu_ms_per_scan = 0;
};

CpuWindow cpu_window(const std::vector<ScanBatch>& batches, double from, double to) {
  std::vector<double> cpu;
  double worker_before = -1, worker_after = 0;
  for (std::size_t i = 0; i < batches.size(); ++i) {
    const ScanBatch& b = batches[i];
    bool any = false;
    for (std::size_t k = 0; k < b.stamp_s.size(); ++k)
      if (b.stamp_s[k] >= from && b.stamp_s[k] < to) cpu.push_back(b.cpu_ms[k]), any = true;
    if (!any) continue;
    if (worker_before < 0) worker_before = i > 0 ? batches[i - 1].map_worker_cpu_ms : 0.0;
    worker_after = b.map_worker_cpu_ms;
  }
  CpuWindow w;
  w.scans = cpu.size();
  w.median_cpu_ms = median_of(cpu);
  if (w.scans > 0) w.worker_cpu_ms_per_scan = (worker_after - worker_before) / static_cast<double>(w.scans);
  return w;
}

void print_cpu_windows(const std::vector<ScanBatch>& batches, double window_s) {
  if (batches.empty() || batches.front().stamp_s.empty()) return;
  const double t0 = batches.front().stamp_s.front(), t1 = batches.back().stamp_s.back();
  const CpuWindow first = cpu_window(batches, t0, t0 + window_s);
  const CpuWindow last = cpu_window(batches, t1 - window_s, t1 + 1.0);
  std::printf("| LIO cost per scan | scans | estimator thread CPU ms (median) | map worker CPU ms/scan |\n"
              "|---|---|---|---|\n");
  std::printf("| first %.0f s | %zu | %.2f | %.2f |\n", window_s, first.scans, first.median_cpu_ms,
              first.worker_cpu_ms_per_scan);
  std::printf("| last %.0f s | %zu | %.2f | %.2f |\n", window_s, last.scans, last.median_cpu_ms,
              last.worker_cpu_ms_per_scan);
  std::printf("| ratio last/first | | %.3f | |\n\n",
              first.median_cpu_ms > 0 ? last.median_cpu_ms / first.median_cpu_ms : 0.0);
}

}  // namespace

int run_bench_soak(const Args& args) {
  std::string scenario = "quad_medium", rig = default_config_dir() + "/rigs/sim_default.yaml";
  double duration_s = 3600.0, every_s = 10.0, early_s = 100.0, cpu_window_s = 300.0;
  std::vector<std::string> sets;
  ArgParser p("bench soak", "A long LIO run of a looping scenario: snapshot build time and RSS over time.");
  p.option("--scenario", scenario, "simulator scenario (a closed-loop walk repeats)", "NAME")
      .option("--duration", duration_s, "sensor seconds to run")
      .option("--every", every_s, "seconds of sensor time between checkpoints")
      .option("--early", early_s, "the early checkpoint compared with the end [s]")
      .option("--cpu-window", cpu_window_s, "the first and last sensor seconds whose per-scan CPU is compared")
      .option("--rig", rig, "sensor rig: a shipped rig's name or a YAML file", "NAME|FILE")
      .repeated("--set", sets, "override a config key (rig keys as rig.a.b=v)", "KEY=VALUE");
  if (!p.parse(args)) return 0;
  const runner::RunConfig cfg = runner::load_run_config(default_config_dir() + "/estimator.yaml", rig_path(rig), sets);
  runner::InputSpec spec;
  spec.input = scenario;
  spec.cameras = "none";
  spec.scenario_overrides = {{"duration_s", std::to_string(duration_s)}};
  runner::OpenedInput in = runner::open_input(spec, cfg);
  SoakObserver observer(every_s);
  const runner::RunResult r = runner::run_estimator(*in.source, cfg.estimator, {}, &observer, in.span);
  const auto early = window(observer.checkpoints, early_s - 4 * every_s, early_s + 4 * every_s);
  const auto late = window(observer.checkpoints, r.data_duration_s - 8 * every_s, r.data_duration_s + every_s);
  std::printf("\nsoak on %s, %.0f s of data, %lld scans, final health %s, CPU real-time factor %.2f\n",
              scenario.c_str(), r.data_duration_s, static_cast<long long>(r.counters.scans_processed),
              odometry::health_name(r.final_health), r.cpu_real_time_factor);
  if (in.ground_truth.size() >= 3 && r.trajectory.size() >= 3) {
    // The scan-matching map grows where the estimate drifts: the drift says how much it may.
    const eval::EvaluationResult e = eval::evaluate(in.ground_truth, r.trajectory);
    std::printf("APE RMSE %.3f m, max %.3f m over the run (SE(3)-aligned)\n", e.ape.rmse, e.ape.max);
  }
  if (!observer.checkpoints.empty()) {
    const odometry::MemoryFootprint& f = observer.checkpoints.back().footprint;
    std::printf("at the end: scan-matching map %zu points (%.1f MB), %zu keyframes, map sample %zu points\n",
                f.map_points, f.map_bytes / 1048576.0, f.keyframes, f.map_sample_points);
  }
  print_cpu_windows(observer.batches, cpu_window_s);
  std::printf("| window | snapshot build ms (median) | RSS MB (median) |\n|---|---|---|\n");
  std::printf("| around %.0f s | %.3f | %.1f |\n", early_s, early.first, early.second);
  std::printf("| last %.0f s | %.3f | %.1f |\n", 8 * every_s, late.first, late.second);
  std::printf("| ratio last/early | %.2f | %.3f |\n", early.first > 0 ? late.first / early.first : 0.0,
              early.second > 0 ? late.second / early.second : 0.0);
  return 0;
}

}  // namespace emvlio::tools
