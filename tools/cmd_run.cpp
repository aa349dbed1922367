// emvlio run: the estimator on a bag, a sequence folder or a simulator scenario, writing
// trajectory.tum/.kitti, map.pcd, stats.json, evaluation.json (with ground truth) and the
// effective config into --out (runner/run_artifacts.hpp). Progress goes to stderr. Exit 1
// when the estimator gave up (health failed), after writing what it reached.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "runner/run_artifacts.hpp"
#include "runner/run_config.hpp"
#include "runner/run_input.hpp"
#include "runner/run_loop.hpp"
#include "runner/run_manifest.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {
namespace {

struct RunArgs {
  std::string config = default_config_dir() + "/estimator.yaml";
  std::string rig;  // default: the input folder's rig.yaml, else the simulator rig
  std::string input, scenario, out, gt, manifest, cameras = "all";
  std::vector<std::string> sets, scenario_sets;
};

class ProgressPrinter : public runner::RunObserver {
 public:
  void on_scans(const std::vector<odometry::ScanReport>&, const odometry::Odometry&,
                const runner::RunProgress& p) override {
    if (p.scans / 10 == printed_ / 10) return;
    printed_ = p.scans;
    std::fprintf(stderr, "emvlio run: scan %lld  t %.1f s  real-time factor %.2f  health %s\n",
                 static_cast<long long>(p.scans), p.sensor_time_s,
                 p.estimator_wall_s > 0 ? p.sensor_time_s / p.estimator_wall_s : 0.0,
                 odometry::health_name(p.health));
  }

 private:
  std::int64_t printed_ = 0;
};

runner::InputSpec input_spec(const RunArgs& a) {
  runner::InputSpec spec = input_spec_of(a.input, a.scenario, a.scenario_sets);
  spec.cameras = a.cameras;
  spec.groundtruth = a.gt;
  return spec;
}

// The run itself; returns the exit code and says why it failed in `failure`.
int run_to_folder(const RunArgs& a, std::string& failure) {
  const runner::InputSpec spec = input_spec(a);
  const runner::RunConfig cfg = runner::load_input_run_config(
      spec, a.config, a.rig.empty() ? std::string() : rig_path(a.rig), default_config_dir(), a.sets);
  runner::write_effective_config(cfg, a.out);
  runner::OpenedInput in = runner::open_input(spec, cfg);
  const std::vector<common::CameraParams> cameras = in.source->rig().cameras;  // the selection
  std::cerr << "emvlio run: " << in.description << ", " << cameras.size() << " camera(s), map "
            << common::choice_name(map::kMapStructureNames, cfg.estimator.lio.map_structure) << "\n";

  ProgressPrinter progress;
  runner::ScanRowsFile scan_rows(a.out);
  const runner::RunResult r =
      runner::run_estimator(*in.source, cfg.estimator, cameras, &progress, in.span, &scan_rows);
  scan_rows.close();
  const runner::RunArtifacts written = runner::write_run_artifacts(a.out, r, in.ground_truth);
  std::fprintf(stderr, "emvlio run: %lld scans in %.2f s (input %.2f s), real-time factor %.2f, health %s\n",
               static_cast<long long>(r.counters.scans_processed), r.estimator_wall_s,
               r.source_wall_s, r.real_time_factor, odometry::health_name(r.final_health));
  if (written.evaluation) std::cerr << eval::format_tables(*written.evaluation);
  if (!written.no_evaluation.empty())
    std::cerr << "emvlio run: no evaluation.json: " << written.no_evaluation << "\n";
  std::cerr << "emvlio run: results in " << a.out << "\n";
  if (r.final_health == odometry::Health::kFailed) {
    failure = "the estimator gave up: " + r.failure;
    std::cerr << "emvlio run: " << failure << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int run_run(const Args& args) {
  RunArgs a;
  ArgParser p("run", "Runs the estimator and writes trajectory.tum/.kitti, map.pcd, stats.json,\n"
                     "evaluation.json (with ground truth) and the effective config (config.yaml,\n"
                     "rig.yaml) into --out. Exits 1 when the estimator gave up.");
  p.option("--config", a.config, "estimator tuning YAML", "FILE")
      .option("--rig", a.rig, "sensor rig YAML or a shipped rig's name (default: the input's rig.yaml, an ASL dataset's sensor.yaml files, or the simulator rig)", "FILE")
      .option("--input", a.input, "ROS1 bag, sequence folder or ASL dataset (EuRoC: mav0 or its parent)", "PATH")
      .option("--scenario", a.scenario, "simulator scenario name or YAML instead of --input", "NAME")
      .repeated("--scenario-set", a.scenario_sets, "override a scenario key (duration_s=30)", "KEY=VALUE")
      .option("--gt", a.gt, "ground-truth trajectory (TUM, the rig's ground-truth frame)", "FILE")
      .option("--cameras", a.cameras, "camera subset: all | none | id,id,...", "LIST")
      .repeated("--set", a.sets, "override a config key (rig keys as rig.a.b=v)", "KEY=VALUE")
      .option("--out", a.out, "output directory", "DIR")
      .option("--manifest", a.manifest, "write the files of --out with sizes and SHA-256, the status and the exit code (JSON), on failure too", "FILE");
  if (!p.parse(args)) return 0;
  if (a.out.empty()) throw UsageError("--out is required");
  if (a.input.empty() == a.scenario.empty()) throw UsageError("give exactly one of --input or --scenario");
  std::filesystem::create_directories(a.out);
  runner::RunOutcome outcome;
  try {
    outcome.exit_code = run_to_folder(a, outcome.failure);
  } catch (const std::exception& e) {
    if (!a.manifest.empty()) runner::write_manifest(a.manifest, a.out, {false, 1, e.what()});
    throw;
  }
  outcome.completed = outcome.exit_code == 0;
  if (!a.manifest.empty()) runner::write_manifest(a.manifest, a.out, outcome);
  return outcome.exit_code;
}

}  // namespace emvlio::tools
