#pragma once
// The two files every estimating command reads: the tuning (estimator.yaml) and the rig.
// --set overrides go to the tuning, or to the rig when prefixed with "rig.".
#include <string>
#include <vector>

#include "estimator/common/rig.hpp"
#include "estimator/odometry/estimator_params.hpp"

namespace emvlio::runner {

struct RunConfig {
  odometry::EstimatorParams estimator;
  common::RigParams rig;
};

RunConfig load_run_config(const std::string& estimator_path, const std::string& rig_path,
                          const std::vector<std::string>& set_overrides);
// The same with the rig given as parameters (one made from an ASL dataset's sensor.yaml files):
// "rig." overrides apply to it and it is validated as a rig file is; `rig_source` names it in
// errors.
RunConfig load_run_config(const std::string& estimator_path, const common::RigParams& rig,
                          const std::string& rig_source, const std::vector<std::string>& set_overrides);

// Writes config.yaml (tuning) and rig.yaml (rig) into dir; both load back unchanged.
void write_effective_config(const RunConfig& config, const std::string& dir);

}  // namespace emvlio::runner
