#pragma once
// Turns a parsed job request into a runnable spec: input paths are canonicalized and must lie
// inside one of the dataset roots (so no request can make the server read elsewhere), the rig
// must be one of the config dir's rigs (none: the input's own, as `emvlio run` chooses), scenario names must be plain names, config overrides
// and camera ids must load against the rig.
#include <string>
#include <vector>

#include "estimator/io/dataset_confinement.hpp"

#include "runner/run_input.hpp"
#include "server/job.hpp"

namespace emvlio::server {

// The run layer's input for a job, and the rig file it runs with: the named rig, or with none
// named, a folder's own rig.yaml (else sim_default), as `emvlio run` chooses.
runner::InputSpec job_input_spec(const JobSpec& spec, const std::string& config_dir);
// "" for an ASL dataset without a named rig: its rig is made from its sensor.yaml files.
std::string job_rig_path(const JobSpec& spec, const std::string& config_dir);
// The job's effective configuration, loaded as `emvlio run` loads it.
runner::RunConfig load_job_config(const JobSpec& spec, const std::string& config_dir);

class JobResolver {
 public:
  // Roots that do not exist are ignored (a server may be configured before data arrives).
  JobResolver(const std::vector<std::string>& dataset_roots, std::string config_dir);

  // Throws RequestError(400, field, ...) naming input.folder / input.bag / input.scenario / rig.
  JobSpec resolve(JobSpec spec) const;

  const std::vector<std::string>& roots() const { return roots_; }
  std::string rig_path(const JobSpec& spec) const { return job_rig_path(spec, config_dir_); }
  std::string estimator_config_path() const;
  // Rig names available under <config_dir>/rigs.
  std::vector<std::string> rigs() const;

 private:
  void check_config(const JobSpec& spec) const;
  std::string resolve_path(const std::string& raw, const std::string& field, bool want_dir) const;

  std::vector<std::string> roots_;  // canonical, absolute
  std::string config_dir_;
};

using io::path_is_inside;

}  // namespace emvlio::server
