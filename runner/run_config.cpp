#include "runner/run_config.hpp"

#include <filesystem>
#include <fstream>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"

namespace emvlio::runner {

RunConfig load_run_config(const std::string& estimator_path, const std::string& rig_path,
                          const std::vector<std::string>& set_overrides) {
  std::vector<io::ConfigOverride> estimator_overrides;
  std::vector<io::ConfigOverride> rig_overrides;
  for (const auto& text : set_overrides) {
    io::ConfigOverride o = io::parse_override(text);
    if (o.key_path.rfind("rig.", 0) == 0) {
      o.key_path = o.key_path.substr(4);
      rig_overrides.push_back(o);
    } else {
      estimator_overrides.push_back(o);
    }
  }
  RunConfig config;
  config.estimator = io::load_params_file<odometry::EstimatorParams>(estimator_path, estimator_overrides);
  config.rig = io::load_params_file<common::RigParams>(rig_path, rig_overrides);
  return config;
}

void write_effective_config(const RunConfig& config, const std::string& dir) {
  std::filesystem::create_directories(dir);
  io::write_file_atomically(dir + "/config.yaml", io::params_to_yaml(config.estimator));
  io::write_file_atomically(dir + "/rig.yaml", io::params_to_yaml(config.rig));
}

}  // namespace emvlio::runner
