#pragma once
// Runs the LIO (no cameras) on a simulator scenario with the shipped tuning and evaluates it
// against the simulator's ground truth (APE, SE(3)-aligned, as `emvlio eval`).
#include <memory>
#include <string>
#include <vector>

#include "estimator/eval/evaluation.hpp"
#include "runner/run_config.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "runner/run_loop.hpp"

namespace emvlio::testing {

struct LioScenarioRun {
  runner::RunResult run;
  eval::EvaluationResult evaluation;
};

inline runner::RunConfig shipped_config(const std::vector<std::string>& sets = {},
                                        const std::string& rig = "sim_default") {
  const std::string dir = std::string(EMVLIO_SOURCE_DIR) + "/config";
  return runner::load_run_config(dir + "/estimator.yaml", dir + "/rigs/" + rig + ".yaml", sets);
}

inline LioScenarioRun run_lio_scenario(const std::string& name,
                                       const std::vector<std::string>& sets = {},
                                       const std::vector<io::ConfigOverride>& scenario_sets = {},
                                       const std::string& rig = "sim_default") {
  const runner::RunConfig cfg = shipped_config(sets, rig);
  auto sim = std::make_shared<const sim::Simulation>(sim::load_scenario(name, scenario_sets),
                                                     cfg.rig);
  sim::SimOptions options;
  options.cameras = "none";
  auto source = sim::make_sim_source(sim, options);
  LioScenarioRun out;
  out.run = runner::run_estimator(*source, cfg.estimator, {});
  out.evaluation = eval::evaluate(sim->ground_truth(200.0), out.run.trajectory);
  return out;
}

}  // namespace emvlio::testing
