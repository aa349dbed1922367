#pragma once
// `emvlio sweep --server URL`: a sweep's runs as jobs of an emvlio server instead of local
// processes. httplib stays in sweep_server.cpp.
#include <string>
#include <vector>

#include "runner/sweep.hpp"

namespace emvlio::tools {

struct SweepServer {
  std::string url;    // http://host:port
  std::string token;  // bearer token; empty: none
  std::string rig;    // a rig name of the server's config/rigs; empty: its default
};

// Submits every run (scenario sweeps only), waits for each, and leaves in <dir>/runs/<name>/
// the job's evaluation.json, stats.json and trajectory.tum with a manifest (completed or the
// job's error). Returns the number of runs that did not complete. Throws std::runtime_error when
// the server cannot be reached or refuses a job.
int run_on_server(const std::string& dir, const runner::SweepSpec& spec, const std::vector<runner::SweepRun>& runs,
                  const SweepServer& server);

}  // namespace emvlio::tools
