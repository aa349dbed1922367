#include "runner/run_input.hpp"

#include <filesystem>

#include "estimator/io/asl_reader.hpp"
#include "estimator/io/sequence_open.hpp"
#include "estimator/io/trajectory_io.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"

namespace emvlio::runner {

namespace fs = std::filesystem;

InputKind recorded_input_kind(const std::string& path) {
  if (fs::path(path).extension() == ".bag") return InputKind::kBag;
  return io::asl_mav_dir(path) ? InputKind::kAsl : InputKind::kFolder;
}

std::string default_rig_path(const InputSpec& spec, const std::string& config_dir) {
  if (spec.kind == InputKind::kFolder && fs::is_regular_file(fs::path(spec.input) / "rig.yaml"))
    return (fs::path(spec.input) / "rig.yaml").string();
  return config_dir + "/rigs/sim_default.yaml";
}

RunConfig load_input_run_config(const InputSpec& spec, const std::string& estimator_path,
                                const std::string& rig_path, const std::string& config_dir,
                                const std::vector<std::string>& set_overrides) {
  if (!rig_path.empty()) return load_run_config(estimator_path, rig_path, set_overrides);
  if (spec.kind == InputKind::kAsl)
    return load_run_config(estimator_path, io::read_asl_rig(spec.input), spec.input + " (sensor.yaml)", set_overrides);
  return load_run_config(estimator_path, default_rig_path(spec, config_dir), set_overrides);
}

common::RigParams with_cameras(const common::RigParams& rig, const std::string& selection) {
  common::RigParams out = rig;
  out.cameras = sim::select_cameras(rig, selection);
  return out;
}

namespace {

OpenedInput open_scenario(const InputSpec& spec, const RunConfig& config) {
  const sim::ScenarioParams scenario =
      spec.scenarios_dir.empty()
          ? sim::load_scenario(spec.input, spec.scenario_overrides)
          : sim::load_scenario(spec.input, spec.scenario_overrides, spec.scenarios_dir);
  auto simulation = std::make_shared<const sim::Simulation>(scenario, config.rig);
  OpenedInput in;
  in.ground_truth = simulation->ground_truth(200.0);  // already the IMU's poses
  in.span = {0, simulation->end_time()};
  in.description = "scenario " + scenario.name;
  sim::SimOptions options;
  options.cameras = spec.cameras;
  options.prefetch_lidar = spec.prefetch_lidar;
  in.source = sim::make_sim_source(simulation, options);
  return in;
}

OpenedInput open_asl(const InputSpec& spec, const RunConfig& config) {
  OpenedInput in;
  in.source = io::open_asl(spec.input, with_cameras(config.rig, spec.cameras));
  in.span = in.source->time_span();
  in.description = "ASL dataset " + spec.input;
  const std::string gt = io::asl_groundtruth_path(spec.input);
  if (spec.groundtruth.empty() && !gt.empty())
    in.ground_truth = io::groundtruth_to_imu(io::read_asl_groundtruth(gt), config.rig.T_imu_groundtruth);
  return in;
}

OpenedInput open_recorded(const InputSpec& spec, const RunConfig& config) {
  if (spec.kind == InputKind::kAsl) return open_asl(spec, config);
  OpenedInput in;
  in.source = io::open_sequence(spec.input, with_cameras(config.rig, spec.cameras));
  in.span = in.source->time_span();
  in.description = spec.input;
  const std::string gt = io::groundtruth_path(spec.input);
  if (spec.groundtruth.empty() && !gt.empty())
    in.ground_truth = io::groundtruth_to_imu(io::read_tum(gt), config.rig.T_imu_groundtruth);
  return in;
}

}  // namespace

OpenedInput open_input(const InputSpec& spec, const RunConfig& config) {
  OpenedInput in = spec.kind == InputKind::kScenario ? open_scenario(spec, config)
                                                     : open_recorded(spec, config);
  if (!spec.groundtruth.empty())
    in.ground_truth = io::groundtruth_to_imu(io::read_tum(spec.groundtruth), config.rig.T_imu_groundtruth);
  return in;
}

}  // namespace emvlio::runner
