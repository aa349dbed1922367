#pragma once
// The shipped JobRunner: the estimator on a simulator scenario, a sequence folder or a ROS1
// bag through the run layer (runner/), exactly as `emvlio run` does it: the same config
// (estimator.yaml + the rig + --set overrides), input, loop and artifacts (config.yaml,
// rig.yaml, trajectory.tum/.kitti, map.pcd, stats.json, groundtruth.tum, evaluation.json);
// the server adds the mesh exports from the final snapshot.
#include <string>
#include <vector>

#include "server/job_runner.hpp"

namespace emvlio::server {

class EstimatorJobRunner : public JobRunner {
 public:
  // config_dir holds estimator.yaml, rigs/ and scenarios/.
  explicit EstimatorJobRunner(std::string config_dir);

  JobResult run(const JobSpec& spec, const JobContext& context) override;
  void validate(const JobSpec& spec) const override;
  std::vector<std::string> scenarios() const override;

 private:
  std::string config_dir_;
};

}  // namespace emvlio::server
