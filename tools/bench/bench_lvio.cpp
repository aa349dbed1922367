// emvlio bench lvio: the paper's Table II on one simulator scenario. LIO only, each single
// camera, every pair and all cameras run in this process on the same data (the simulator is
// deterministic and re-run for each subset; its time is not counted). Per subset: RPE
// translation over 1 m of path (RMSE, mean, max, min; "failed" when the odometry gave up or
// re-initialized), ATE RMSE (SE(3)-aligned), the VIO's initializations and resets, the
// LIO's scans guided by the VIO, the VIO's median time per frame set and the real-time factor.
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "estimator/eval/evaluation.hpp"
#include "estimator/io/atomic_file.hpp"
#include "runner/run_loop.hpp"
#include "tools/bench/bench_scenario.hpp"
#include "tools/bench/bench_suites.hpp"

namespace emvlio::tools {
namespace {

struct SubsetResult {
  std::string cameras;  // "none" or ids joined by ','
  bool failed = false;
  eval::ErrorStatistics rpe;
  double ate = -1.0, rtf = 0.0, vio_median_ms = 0.0;
  std::int64_t vio_initializations = 0, vio_resets = 0, reinitializations = 0, guided = 0, scans = 0;
  std::string health;
};

// LIO only, then every subset of the rig's cameras by size (singles, pairs, ..., all).
std::vector<std::string> camera_subsets(const common::RigParams& rig) {
  std::vector<std::string> out = {"none"};
  const std::size_t n = rig.cameras.size();
  for (std::size_t size = 1; size <= n; ++size)
    for (unsigned mask = 1; mask < (1u << n); ++mask) {
      if (static_cast<std::size_t>(__builtin_popcount(mask)) != size) continue;
      std::string ids;
      for (std::size_t i = 0; i < n; ++i)
        if (mask & (1u << i)) ids += (ids.empty() ? "" : ",") + rig.cameras[i].id;
      out.push_back(ids);
    }
  return out;
}

SubsetResult run_subset(const std::string& cameras, const runner::RunConfig& cfg,
                        const std::shared_ptr<const sim::Simulation>& sim) {
  sim::SimOptions options;
  options.cameras = cameras;
  options.prefetch_lidar = false;  // the simulator's worker would compete with the estimator
  auto source = sim::make_sim_source(sim, options);
  const auto selected = cameras == "none" ? std::vector<common::CameraParams>{} : sim::select_cameras(cfg.rig, cameras);
  const runner::RunResult r = runner::run_estimator(*source, cfg.estimator, selected);
  SubsetResult out;
  out.cameras = cameras;
  const auto& c = r.counters;
  out.vio_initializations = c.vio_initializations;
  out.vio_resets = c.vio_resets;
  out.reinitializations = c.reinitializations;
  out.guided = c.scans_vio_guess;
  out.scans = c.scans_processed;
  out.rtf = r.real_time_factor;
  out.health = odometry::health_name(r.final_health);
  if (const auto it = r.stages.find("vio"); it != r.stages.end()) out.vio_median_ms = it->second.median_ms;
  out.failed = r.final_health == odometry::Health::kFailed || c.reinitializations > 0;
  if (r.trajectory.size() >= 3) {
    eval::EvaluationParams ep;
    ep.rpe_delta = 1.0;
    ep.rpe_delta_unit = eval::DeltaUnit::kMeters;
    const eval::EvaluationResult e = eval::evaluate(sim->ground_truth(200.0), r.trajectory, ep);
    out.rpe = e.rpe;
    out.ate = e.ape.rmse;
  } else {
    out.failed = true;
  }
  return out;
}

void print_table(const std::string& scenario, const std::vector<SubsetResult>& rows) {
  std::printf("\nTable II on %s: RPE translation over 1 m of path [m] (failed: gave up or re-initialized)\n",
              scenario.c_str());
  std::printf("| cameras | RPE RMSE | mean | max | min | ATE RMSE m | VIO init / resets | scans guided |"
              " VIO median ms | real-time factor | health |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : rows) {
    if (r.failed)
      std::printf("| %s | failed | failed | failed | failed |", r.cameras.c_str());
    else
      std::printf("| %s | %.4f | %.4f | %.4f | %.4f |", r.cameras.c_str(), r.rpe.rmse, r.rpe.mean, r.rpe.max, r.rpe.min);
    std::printf(" %.4f | %lld / %lld | %lld of %lld | %.1f | %.2f | %s |\n", r.ate,
                static_cast<long long>(r.vio_initializations), static_cast<long long>(r.vio_resets),
                static_cast<long long>(r.guided), static_cast<long long>(r.scans), r.vio_median_ms, r.rtf,
                r.health.c_str());
  }
}

nlohmann::json to_json(const std::string& scenario, const std::vector<SubsetResult>& rows) {
  nlohmann::json j = {{"scenario", scenario}, {"rpe_delta_m", 1.0}, {"subsets", nlohmann::json::array()}};
  for (const auto& r : rows)
    j["subsets"].push_back({{"cameras", r.cameras}, {"failed", r.failed},
                            {"rpe", {{"rmse", r.rpe.rmse}, {"mean", r.rpe.mean}, {"max", r.rpe.max}, {"min", r.rpe.min}}},
                            {"ate_rmse_m", r.ate}, {"vio_initializations", r.vio_initializations},
                            {"vio_resets", r.vio_resets}, {"reinitializations", r.reinitializations},
                            {"scans_vio_guess", r.guided}, {"scans", r.scans}, {"vio_median_ms", r.vio_median_ms},
                            {"real_time_factor", r.rtf}, {"health", r.health}});
  return j;
}

}  // namespace

int run_bench_lvio(const Args& args) {
  BenchScenarioOptions opts;
  std::string subsets, json;
  ArgParser p("bench lvio", "The paper's Table II: LIO only, each camera, every pair, all cameras on a scenario.");
  opts.add_to(p);
  p.option("--subsets", subsets, "camera subsets to run, ';'-separated (default: none, each, pairs, ..., all)", "LIST")
      .option("--json", json, "also write the results as JSON", "FILE");
  if (!p.parse(args)) return 0;
  const runner::RunConfig cfg = opts.run_config();
  const auto sim = opts.simulation(cfg);
  std::vector<std::string> list;
  if (subsets.empty()) list = camera_subsets(cfg.rig);
  for (std::size_t a = 0; !subsets.empty() && a <= subsets.size();) {
    const std::size_t b = std::min(subsets.find(';', a), subsets.size());
    list.push_back(subsets.substr(a, b - a));
    a = b + 1;
  }
  std::vector<SubsetResult> rows;
  for (const std::string& cams : list) {
    std::fprintf(stderr, "bench lvio: cameras %s on %s ...\n", cams.c_str(), sim->scenario().name.c_str());
    rows.push_back(run_subset(cams, cfg, sim));
    std::fprintf(stderr, "bench lvio: cameras %s done: ATE %.4f m, VIO resets %lld, rtf %.2f\n", cams.c_str(),
                 rows.back().ate, static_cast<long long>(rows.back().vio_resets), rows.back().rtf);
  }
  print_table(sim->scenario().name, rows);
  if (!json.empty()) io::write_file_atomically(json, to_json(sim->scenario().name, rows).dump(2) + "\n");
  return 0;
}

}  // namespace emvlio::tools
