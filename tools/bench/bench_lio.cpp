// emvlio bench lio: the paper's ablation (Table III) on one simulator scenario, LIO only.
//   A: noise removal off, NNS skip off, kd_tree  (LVI-SAM's LIO)
//   B: A + noise removal
//   C: B + NNS condition
//   D: C + ikd-Tree
// All four run in this process on the same data (the simulator is deterministic and is re-run
// for each method; its time is not counted). Per method: the Table III columns (points after
// prehandle, prehandle, NNS, keyframe extraction, optimization [ms, median per scan]) plus map
// update, iterations and NNS calls per scan, ATE RMSE (SE(3)-aligned) and real-time factor.
#include <cstdio>
#include <string>
#include <vector>

#include "estimator/eval/evaluation.hpp"
#include "runner/run_loop.hpp"
#include "tools/bench/bench_scenario.hpp"
#include "tools/bench/bench_suites.hpp"

namespace emvlio::tools {
namespace {

struct Method {
  char name;
  bool noise_removal;
  bool nns_skip;
  map::MapStructure map;
};

constexpr Method kMethods[] = {{'A', false, false, map::MapStructure::kKdTree},
                               {'B', true, false, map::MapStructure::kKdTree},
                               {'C', true, true, map::MapStructure::kKdTree},
                               {'D', true, true, map::MapStructure::kIkdTree}};

struct MethodResult {
  Method method;
  double points = 0, prehandle = 0, nns = 0, keyframe = 0, optimization = 0, map_update = 0;
  double optimization_cpu = 0, total_cpu = 0;
  double prehandle_cpu_percent = 0, optimization_cpu_percent = 0;  // Table III's CPU%
  double total = 0, iterations = 0, nns_calls = 0, ate = 0, rtf = 0, cpu_rtf = 0;
  std::int64_t reinit = 0;
};

double median(const runner::RunResult& r, const char* stage) {
  const auto it = r.stages.find(stage);
  return it == r.stages.end() ? 0.0 : it->second.median_ms;
}

// Table III's CPU%: the share of one core a stage keeps busy when the data plays at its own
// rate (a ROS node's CPU% under `top`), i.e. its CPU time summed over the run per data time.
double cpu_percent(const runner::RunResult& r, const char* stage) {
  const auto it = r.stages.find(stage);
  if (it == r.stages.end() || r.data_duration_s <= 0.0) return 0.0;
  const double cpu_ms = it->second.mean_ms * static_cast<double>(it->second.count);
  return 100.0 * cpu_ms / (1e3 * r.data_duration_s);
}

MethodResult run_method(const Method& m, const runner::RunConfig& base,
                        std::shared_ptr<const sim::Simulation> sim) {
  odometry::EstimatorParams params = base.estimator;
  params.lidar.noise_removal.enabled = m.noise_removal;
  params.lio.nns_skip.enabled = m.nns_skip;
  params.lio.map_structure = m.map;
  sim::SimOptions options;
  options.cameras = "none";
  // The simulator runs inline, so its LiDAR worker does not compete with the estimator for the
  // second core (the ikd-Tree's rebuild thread runs there).
  options.prefetch_lidar = false;
  auto source = sim::make_sim_source(sim, options);
  const runner::RunResult r = runner::run_estimator(*source, params, {});
  MethodResult out;
  out.method = m;
  out.points = r.per_scan.mean("matched.features");
  out.iterations = r.per_scan.mean("iterations");
  out.nns_calls = r.per_scan.mean("nns_calls");
  out.prehandle = median(r, "prehandle");
  out.nns = median(r, "nns");
  out.keyframe = median(r, "keyframe_extraction");
  out.optimization = median(r, "optimization");
  out.map_update = median(r, "map_update");
  out.total = median(r, "total");
  out.optimization_cpu = median(r, "optimization_cpu");
  out.total_cpu = median(r, "total_cpu");
  out.prehandle_cpu_percent = cpu_percent(r, "prehandle_cpu");
  out.optimization_cpu_percent = cpu_percent(r, "mapping_cpu");
  out.rtf = r.real_time_factor;
  out.cpu_rtf = r.cpu_real_time_factor;
  out.reinit = r.counters.reinitializations;
  out.ate = r.trajectory.empty() ? -1.0 : eval::evaluate(sim->ground_truth(200.0), r.trajectory).ape.rmse;
  return out;
}

void print_table(const std::string& scenario, const std::vector<MethodResult>& rows) {
  std::printf("\nLIO ablation on %s (LIO only; ms = median per scan, points = mean; CPU%% = CPU time per"
              " data time, the ikd-Tree's rebuild thread included in optimization CPU%%)\n",
              scenario.c_str());
  std::printf("| method | points after prehandle | prehandle ms | prehandle CPU%% | NNS ms |"
              " keyframe extraction ms | optimization ms | optimization CPU%% |\n"
              "|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : rows)
    std::printf("| %c | %.1f | %.2f | %.1f | %.2f | %.2f | %.2f | %.1f |\n", r.method.name, r.points,
                r.prehandle, r.prehandle_cpu_percent, r.nns, r.keyframe, r.optimization,
                r.optimization_cpu_percent);
  std::printf("\n| method | optimization CPU ms | map update ms | total ms | total CPU ms | iterations |"
              " NNS calls | ATE RMSE m | real-time factor | CPU real-time factor | reinit |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : rows)
    std::printf("| %c | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.4f | %.2f | %.2f | %lld |\n",
                r.method.name, r.optimization_cpu, r.map_update, r.total, r.total_cpu, r.iterations,
                r.nns_calls, r.ate, r.rtf, r.cpu_rtf, static_cast<long long>(r.reinit));
  const MethodResult* a = nullptr;
  const MethodResult* d = nullptr;
  for (const auto& r : rows) {
    if (r.method.name == 'A') a = &r;
    if (r.method.name == 'D') d = &r;
  }
  if (a && d && d->optimization > 0)
    std::printf("\nA/D: optimization %.2fx (CPU %.2fx), total per scan %.2fx (CPU %.2fx), "
                "real-time factor D/A %.2fx\n",
                a->optimization / d->optimization, a->optimization_cpu / d->optimization_cpu,
                a->total / d->total, a->total_cpu / d->total_cpu, d->rtf / a->rtf);
}

}  // namespace

int run_bench_lio(const Args& args) {
  BenchScenarioOptions opts;
  std::string methods = "ABCD";
  ArgParser p("bench lio", "The paper's LIO ablation (methods A-D, Table III) on a scenario.");
  opts.add_to(p);
  p.option("--methods", methods, "which of A B C D to run (e.g. AD)", "LETTERS");
  if (!p.parse(args)) return 0;
  const runner::RunConfig cfg = opts.run_config();
  const auto sim = opts.simulation(cfg);
  std::vector<MethodResult> rows;
  for (const Method& m : kMethods) {
    if (methods.find(m.name) == std::string::npos) continue;
    std::fprintf(stderr, "bench lio: method %c on %s ...\n", m.name, sim->scenario().name.c_str());
    rows.push_back(run_method(m, cfg, sim));
    std::fprintf(stderr, "bench lio: method %c done: optimization %.2f ms, ATE %.4f m, rtf %.2f (CPU %.2f)\n",
                 m.name, rows.back().optimization, rows.back().ate, rows.back().rtf,
                 rows.back().cpu_rtf);
  }
  print_table(sim->scenario().name, rows);
  return 0;
}

}  // namespace emvlio::tools
