// emvlio eval: APE and RPE between a ground-truth and an estimated trajectory, with evo's
// definitions (estimator/eval/evaluation.hpp; docs/EVALUATION.md), printed as tables and
// optionally written as JSON.
#include <iostream>

#include "estimator/common/rig.hpp"
#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"
#include "estimator/eval/evaluation.hpp"
#include "estimator/io/trajectory_io.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

io::TrajectoryFormat parse_format(const std::string& name, const std::string& option) {
  if (name == "tum") return io::TrajectoryFormat::kTum;
  if (name == "kitti") return io::TrajectoryFormat::kKitti;
  if (name == "ncd" || name == "csv") return io::TrajectoryFormat::kNewerCollegeCsv;
  throw UsageError(option + " must be tum, kitti or ncd, not '" + name + "'");
}

struct EvalCli {
  std::string gt, est, format = "tum", gt_format = "auto", gt_times, est_times;
  std::string align = "se3", delta_unit = "f", json, rig;
  double delta = 1.0;
  double max_diff = 0.01;
  double t_offset = 0.0;
};

}  // namespace

int run_eval(const Args& args) {
  EvalCli c;
  ArgParser p("eval",
              "APE (translation, after Umeyama alignment) and RPE (TUM definition, consecutive\n"
              "pairs) between trajectories, with evo's association and statistics; the numbers\n"
              "equal 'evo_ape/evo_rpe tum GT EST -a' (se3) or '-as' (sim3) to 1e-6.");
  p.option("--gt", c.gt, "ground-truth trajectory", "FILE")
      .option("--est", c.est, "estimated trajectory", "FILE")
      .option("--format", c.format, "tum | kitti (of --est; KITTI pairs pose i with pose i)", "F")
      .option("--gt-format", c.gt_format, "auto | tum | kitti | ncd (auto: .csv is Newer College)",
              "F")
      .option("--gt-times", c.gt_times, "KITTI times file of --gt (seconds, one a line)", "FILE")
      .option("--est-times", c.est_times, "KITTI times file of --est", "FILE")
      .option("--rig", c.rig,
              "rig YAML: ground truth is moved to the IMU frame with T_imu_groundtruth", "FILE")
      .option("--align", c.align, "se3 | sim3 | none (default se3)", "A")
      .option("--delta", c.delta, "RPE delta (default 1)")
      .option("--delta-unit", c.delta_unit, "f (frames) | m (metres of path) (default f)", "U")
      .option("--max-diff", c.max_diff, "max. |dt| [s] for timestamp association (default 0.01)")
      .option("--t-offset", c.t_offset, "time offset [s] added to the estimate (default 0)")
      .option("--json", c.json, "write the result as JSON (docs/EVALUATION.md)", "OUT");
  if (!p.parse(args)) return 0;
  if (c.gt.empty() || c.est.empty()) throw UsageError("--gt and --est are required");

  const io::TrajectoryFormat est_format = parse_format(c.format, "--format");
  if (est_format == io::TrajectoryFormat::kNewerCollegeCsv)
    throw UsageError("--format must be tum or kitti");
  const io::TrajectoryFormat gt_format =
      c.gt_format != "auto"     ? parse_format(c.gt_format, "--gt-format")
      : ends_with(c.gt, ".csv") ? io::TrajectoryFormat::kNewerCollegeCsv
                                : est_format;
  eval::EvaluationParams params;
  params.alignment = parse_choice(eval::kAlignmentNames, c.align, "--align");
  params.rpe_delta_unit = parse_choice(eval::kDeltaUnitNames, c.delta_unit, "--delta-unit");
  params.rpe_delta = c.delta;
  params.max_diff_s = c.max_diff;
  params.time_offset_s = c.t_offset;
  // evo compares KITTI files index by index; with times files for every KITTI side we can
  // associate by time as for TUM.
  const bool gt_stamped = gt_format != io::TrajectoryFormat::kKitti || !c.gt_times.empty();
  const bool est_stamped = est_format != io::TrajectoryFormat::kKitti || !c.est_times.empty();
  params.associate_by_time = gt_stamped && est_stamped;

  io::Trajectory gt = io::read_trajectory(c.gt, gt_format, c.gt_times);
  const io::Trajectory est = io::read_trajectory(c.est, est_format, c.est_times);
  if (!c.rig.empty()) {
    const auto rig = io::load_params_file<common::RigParams>(c.rig);
    gt = io::groundtruth_to_imu(gt, rig.T_imu_groundtruth);
  }
  const eval::EvaluationResult result = eval::evaluate(gt, est, params);
  std::cout << "ground truth: " << c.gt << "\nestimate:     " << c.est << "\n"
            << eval::format_tables(result);
  if (!c.json.empty()) {
    io::write_file_atomically(c.json, eval::to_json(result));
    std::cout << "\nwrote " << c.json << "\n";
  }
  return 0;
}

}  // namespace emvlio::tools
