#include "runner/run_config.hpp"

#include <filesystem>
#include <fstream>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"

namespace emvlio::runner {

namespace {

struct SplitOverrides {
  std::vector<io::ConfigOverride> estimator, rig;
};

SplitOverrides split_overrides(const std::vector<std::string>& set_overrides) {
  SplitOverrides out;
  for (const auto& text : set_overrides) {
    io::ConfigOverride o = io::parse_override(text);
    if (o.key_path.rfind("rig.", 0) == 0) {
      o.key_path = o.key_path.substr(4);
      out.rig.push_back(o);
    } else {
      out.estimator.push_back(o);
    }
  }
  return out;
}

}  // namespace

RunConfig load_run_config(const std::string& estimator_path, const std::string& rig_path,
                          const std::vector<std::string>& set_overrides) {
  const SplitOverrides o = split_overrides(set_overrides);
  RunConfig config;
  config.estimator = io::load_params_file<odometry::EstimatorParams>(estimator_path, o.estimator);
  config.rig = io::load_params_file<common::RigParams>(rig_path, o.rig);
  return config;
}

RunConfig load_run_config(const std::string& estimator_path, const common::RigParams& rig,
                          const std::string& rig_source, const std::vector<std::string>& set_overrides) {
  const SplitOverrides o = split_overrides(set_overrides);
  RunConfig config;
  config.estimator = io::load_params_file<odometry::EstimatorParams>(estimator_path, o.estimator);
  config.rig = io::load_params_text<common::RigParams>(io::params_to_yaml(rig), rig_source, o.rig);
  return config;
}

void write_effective_config(const RunConfig& config, const std::string& dir) {
  std::filesystem::create_directories(dir);
  io::write_file_atomically(dir + "/config.yaml", io::params_to_yaml(config.estimator));
  io::write_file_atomically(dir + "/rig.yaml", io::params_to_yaml(config.rig));
}

}  // namespace emvlio::runner
