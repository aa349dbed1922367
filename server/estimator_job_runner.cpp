#include "server/estimator_job_runner.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "estimator/io/config.hpp"
#include "estimator/io/dataset_confinement.hpp"
#include "estimator/io/trajectory_io.hpp"
#include "runner/run_artifacts.hpp"
#include "server/camera_capture.hpp"
#include "runner/run_config.hpp"
#include "runner/run_input.hpp"
#include "runner/run_loop.hpp"
#include "server/job_resolver.hpp"
#include "sim/scenario.hpp"

namespace emvlio::server {

using Clock = std::chrono::steady_clock;

namespace {

// The server's side of the run loop: cancellation, pacing to the playback rate, stage
// observations for /metrics and snapshots at most every snapshot_period_s.
class JobObserver : public runner::RunObserver {
 public:
  explicit JobObserver(const JobContext& ctx)
      : ctx_(ctx), wall_start_(Clock::now()), last_publish_(wall_start_ - std::chrono::hours(1)),
        cameras_(ctx.snapshot_period_s, ctx.publish_camera) {}

  void before_measurement(common::Timestamp stamp) override {
    ctx_.throw_if_canceled();
    if (!have_first_) first_ = stamp;
    have_first_ = true;
    if (ctx_.playback_rate <= 0.0) return;  // pace sensor time to wall time for a watchable job
    const double sensor_s = common::to_seconds(stamp - first_) / ctx_.playback_rate;
    std::this_thread::sleep_until(wall_start_ + std::chrono::duration_cast<Clock::duration>(
                                                    std::chrono::duration<double>(sensor_s)));
  }

  void on_scans(const std::vector<odometry::ScanReport>& reports, const odometry::Odometry& odo,
                const runner::RunProgress& p) override {
    for (const auto& r : reports)
      for (const auto& [stage, ms] : {std::pair<const char*, double>{"prehandle", r.prehandle_ms},
                                      {"features", r.features_ms},
                                      {"optimization", r.optimization_ms},
                                      {"smoother", r.smoother_ms},
                                      {"map_update", r.map_update_ms},
                                      {"total", r.total_ms}})
        ctx_.observe_stage(stage, ms * 1e-3);
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_publish_).count() < ctx_.snapshot_period_s) return;
    last_publish_ = now;
    ctx_.publish(odo.snapshot(), p.fraction, p.sensor_time_s);
  }

  void after_measurement(const io::Measurement& m, const odometry::Odometry& odo) override {
    if (const auto* image = std::get_if<common::CameraImage>(&m)) cameras_.on_image(*image);
    cameras_.on_frame_set(odo.last_frame_set());
  }

  void on_finish(const odometry::Odometry& odo) override { cameras_.flush(odo.last_frame_set()); }

 private:
  const JobContext& ctx_;
  Clock::time_point wall_start_, last_publish_;
  bool have_first_ = false;
  common::Timestamp first_ = 0;
  CameraCapture cameras_;
};

}  // namespace

EstimatorJobRunner::EstimatorJobRunner(std::string config_dir) : config_dir_(std::move(config_dir)) {}

std::vector<std::string> EstimatorJobRunner::scenarios() const {
  return sim::scenario_names(config_dir_ + "/scenarios");
}

void EstimatorJobRunner::validate(const JobSpec& spec) const {
  if (spec.input_kind != InputKind::kScenario) return;
  const auto names = scenarios();
  if (std::find(names.begin(), names.end(), spec.input) == names.end())
    throw RequestError(400, "input.scenario", "unknown scenario '" + spec.input + "'");
  if (spec.scenario_overrides.empty()) return;
  try {  // the scenario file with its overrides, as the job will load it (no world is built)
    (void)sim::load_scenario(spec.input, job_input_spec(spec, config_dir_).scenario_overrides,
                             config_dir_ + "/scenarios");
  } catch (const io::ConfigError& e) {
    throw RequestError(400, "scenario_config", e.what());
  }
}

// Exactly `emvlio run`: the same config, input, loop and artifacts (runner/).
JobResult EstimatorJobRunner::run(const JobSpec& spec, const JobContext& ctx) {
  // Again at the start: the folder may have changed since it was submitted (or resubmitted).
  if (spec.input_kind != InputKind::kScenario) io::check_dataset_confined(spec.input, ctx.dataset_roots);
  const runner::RunConfig config = load_job_config(spec, config_dir_);
  runner::write_effective_config(config, ctx.job_dir);
  runner::OpenedInput in = runner::open_input(job_input_spec(spec, config_dir_), config);
  // The ground truth first, so the live x-y plot is aligned while the job runs.
  if (!in.ground_truth.empty()) io::write_tum(ctx.job_dir + "/groundtruth.tum", in.ground_truth);
  JobObserver observer(ctx);
  runner::ScanRowsFile scan_rows(ctx.job_dir);
  const runner::RunResult r = runner::run_estimator(*in.source, config.estimator, in.source->rig().cameras,
                                                    &observer, in.span, &scan_rows);
  scan_rows.close();
  ctx.publish(r.final_snapshot, 1.0, r.data_duration_s);
  runner::write_run_artifacts(ctx.job_dir, r, in.ground_truth);
  if (r.final_health == odometry::Health::kFailed)
    throw std::runtime_error("the estimator gave up: " + r.failure);
  return {r.final_snapshot};
}

}  // namespace emvlio::server
