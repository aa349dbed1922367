#pragma once
// What the scenario benchmarks (bench lio, bench lvio) share: their scenario, duration, config,
// rig and --set options, and the configuration and simulation those give.
#include <memory>
#include <string>
#include <vector>

#include "runner/run_config.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {

struct BenchScenarioOptions {
  std::string scenario = "quad_hard";
  std::string config = default_config_dir() + "/estimator.yaml";
  std::string rig = default_config_dir() + "/rigs/sim_default.yaml";
  double duration_s = 0.0;
  std::vector<std::string> sets;

  void add_to(ArgParser& p) {
    p.option("--scenario", scenario, "simulator scenario name or YAML", "NAME")
        .option("--duration", duration_s, "simulate only the first S seconds (0: all)")
        .option("--config", config, "estimator tuning YAML", "FILE")
        .option("--rig", rig, "sensor rig YAML or a shipped rig's name (ncd_multi)", "FILE")
        .repeated("--set", sets, "override a config key (rig keys as rig.a.b=v)", "KEY=VALUE");
  }
  runner::RunConfig run_config() const { return runner::load_run_config(config, rig_path(rig), sets); }
  std::shared_ptr<const sim::Simulation> simulation(const runner::RunConfig& cfg) const {
    std::vector<io::ConfigOverride> scenario_sets;
    if (duration_s > 0) scenario_sets.push_back({"duration_s", std::to_string(duration_s)});
    return std::make_shared<const sim::Simulation>(sim::load_scenario(scenario, scenario_sets), cfg.rig);
  }
};

}  // namespace emvlio::tools
