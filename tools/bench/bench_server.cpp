// emvlio bench server: a bounded loopback load check. The same estimator job (quad_medium
// without cameras: ~20 s of wall time) runs twice in a server built as `emvlio serve` builds
// it (each job in an `emvlio worker` process), first alone, then under 200 status requests/s
// plus 5 snapshot requests/s (open-loop pacing, keep-alive clients); reports the status
// latency percentiles and the job's real-time factor with and without load, side by side.
#include <Eigen/Core>  // before httplib: <resolv.h> defines _res, which Eigen's headers use
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "server/estimator_job_runner.hpp"
#include "server/job_exports.hpp"
#include "server/process_job_runner.hpp"
#include "server/server_app.hpp"
#include "server/snapshot_scene.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {

namespace {

using Clock = std::chrono::steady_clock;

struct LoadStats {
  std::vector<double> latencies_ms;
  int errors = 0;
};

// Sends GET `path` every 1/rate s until `stop`, recording each latency.
void paced_loop(const std::string& base, const std::string& path, double rate,
                const std::atomic<bool>& stop, LoadStats& out) {
  httplib::Client cli(base);
  cli.set_keep_alive(true);
  cli.set_tcp_nodelay(true);
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
  auto next = Clock::now();
  while (!stop) {
    std::this_thread::sleep_until(next);
    next += period;
    const auto t0 = Clock::now();
    auto r = cli.Get(path.c_str());
    out.latencies_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    if (!r || (r->status != 200 && r->status != 404)) ++out.errors;  // 404: no snapshot yet
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

struct JobRun {
  double rtf = 0.0;
  double wall_s = 0.0;
  std::string state;
  LoadStats status, snapshot;
};

JobRun run_job(server::ServerApp& app, const std::string& scenario, const std::string& cameras,
             double status_rps, double snapshot_rps) {
  const auto job = app.submit_json(R"({"input": {"scenario": ")" + scenario + R"("}, "cameras": ")" + cameras + R"("})");
  JobRun out;
  std::atomic<bool> stop{false};
  std::vector<std::thread> threads;
  const std::string base = app.base_url();
  // Two status clients at half the rate each, so one slow reply does not starve the schedule.
  LoadStats status_a, status_b;
  if (status_rps > 0) {
    threads.emplace_back([&] { paced_loop(base, "/api/jobs/" + job.id, status_rps / 2, stop, status_a); });
    threads.emplace_back([&] { paced_loop(base, "/api/jobs/" + job.id, status_rps / 2, stop, status_b); });
  }
  if (snapshot_rps > 0)
    threads.emplace_back([&] {
      paced_loop(base, "/api/jobs/" + job.id + "/snapshot.png?view=top&width=960&height=540", snapshot_rps,
                 stop, out.snapshot);
    });
  const auto t0 = Clock::now();
  std::optional<server::JobInfo> info;
  for (;;) {
    info = app.job(job.id);
    if (!info || server::is_terminal(info->state)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  out.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  stop = true;
  for (auto& t : threads) t.join();
  out.status.latencies_ms = status_a.latencies_ms;
  out.status.latencies_ms.insert(out.status.latencies_ms.end(), status_b.latencies_ms.begin(),
                                 status_b.latencies_ms.end());
  out.status.errors = status_a.errors + status_b.errors;
  out.state = info ? server::job_state_name(info->state) : "missing";
  out.rtf = info ? info->progress.real_time_factor : 0.0;
  return out;
}

void print_row(const char* name, const JobRun& r, double seconds) {
  std::printf("%-9s %-10s %8.2f %8.1f %9zu %7.2f %7.2f %7.2f %9zu %7.1f %7.1f %6d\n", name,
              r.state.c_str(), r.rtf, r.wall_s, r.status.latencies_ms.size(),
              percentile(r.status.latencies_ms, 0.5), percentile(r.status.latencies_ms, 0.99),
              r.status.latencies_ms.empty() ? 0.0 : *std::max_element(r.status.latencies_ms.begin(), r.status.latencies_ms.end()),
              r.snapshot.latencies_ms.size(), percentile(r.snapshot.latencies_ms, 0.5),
              percentile(r.snapshot.latencies_ms, 0.99), r.status.errors + r.snapshot.errors);
  (void)seconds;
}

}  // namespace

int run_bench_server(const Args& args) {
  std::string scenario = "quad_medium", cameras = "none";
  double status_rps = 200.0, snapshot_rps = 5.0;
  int rounds = 1;
  ArgParser p("bench server", "Loopback load check: the same job alone and under status + snapshot load.");
  p.option("--scenario", scenario, "simulator scenario of the job", "NAME")
      .option("--cameras", cameras, "the job's cameras: none or all", "none|all")
      .option("--status-rps", status_rps, "GET /api/jobs/{id} per second during the job")
      .option("--snapshot-rps", snapshot_rps, "GET snapshot.png per second during the job")
      .option("--rounds", rounds, "alternating (alone, loaded) pairs");
  if (!p.parse(args)) return 0;
  if (rounds < 1 || rounds > 10 || status_rps < 0 || status_rps > 2000 || snapshot_rps < 0 || snapshot_rps > 50)
    throw UsageError("--rounds in [1, 10], --status-rps in [0, 2000], --snapshot-rps in [0, 50]");
  if (cameras != "none" && cameras != "all") throw UsageError("--cameras must be none or all");

  const std::string data = (std::filesystem::temp_directory_path() / "emvlio-bench-server").string();
  std::filesystem::remove_all(data);
  server::ServerParams params;
  params.port = 0;
  params.data_dir = data;
  server::ServerComponents c;
  // As `emvlio serve`: each job in a worker process.
  c.runner = std::make_unique<server::ProcessJobRunner>(
      server::worker_process_options(params, std::filesystem::read_symlink("/proc/self/exe").string(),
                                     default_config_dir()),
      std::make_unique<server::EstimatorJobRunner>(default_config_dir()));
  c.render_factory = server::make_snapshot_render_factory(params.render);
  c.write_exports = server::write_trajectory_exports;
  c.default_config_dir = default_config_dir();
  c.default_web_dir = (std::filesystem::path(default_config_dir()).parent_path() / "web").string();
  server::ServerApp app(params, std::move(c));
  app.start_background();

  std::printf("emvlio bench server: scenario %s (cameras %s) in worker processes, load %.0f status/s + "
              "%.0f snapshot/s, %d round(s)\n",
              scenario.c_str(), cameras.c_str(), status_rps, snapshot_rps, rounds);
  std::printf("%-9s %-10s %8s %8s %9s %7s %7s %7s %9s %7s %7s %6s\n", "run", "state", "rtf", "wall_s",
              "status_n", "p50_ms", "p99_ms", "max_ms", "snap_n", "p50_ms", "p99_ms", "errors");
  std::vector<double> alone_rtf, loaded_rtf, p99;
  for (int i = 0; i < rounds; ++i) {
    // Alternate the order so neither run always goes first (warm caches, neighbours' load).
    JobRun alone, loaded;
    if (i % 2 == 0) {
      alone = run_job(app, scenario, cameras, 0, 0);
      loaded = run_job(app, scenario, cameras, status_rps, snapshot_rps);
    } else {
      loaded = run_job(app, scenario, cameras, status_rps, snapshot_rps);
      alone = run_job(app, scenario, cameras, 0, 0);
    }
    print_row("alone", alone, 0);
    print_row("loaded", loaded, 0);
    alone_rtf.push_back(alone.rtf);
    loaded_rtf.push_back(loaded.rtf);
    p99.push_back(percentile(loaded.status.latencies_ms, 0.99));
  }
  const double a = median(alone_rtf), l = median(loaded_rtf), q = median(p99);
  const double drop = a > 0 ? 1.0 - l / a : 1.0;
  std::printf("median rtf alone %.2f, loaded %.2f: %.1f %% lower (limit 10 %%); median status p99 %.2f ms "
              "(limit 10 ms): %s\n",
              a, l, drop * 100.0, q, (drop <= 0.10 && q <= 10.0) ? "PASS" : "FAIL");
  app.stop();
  std::filesystem::remove_all(data);
  return (drop <= 0.10 && q <= 10.0) ? 0 : 1;
}

}  // namespace emvlio::tools
