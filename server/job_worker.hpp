#pragma once
// The worker half of ProcessJobRunner (process_job_runner.hpp): `emvlio worker` runs one job
// in its own process with the shipped EstimatorJobRunner and reports to the server over a pipe
// (worker_protocol.hpp).
#include <atomic>
#include <string>
#include <vector>

namespace emvlio::server {

struct JobWorkerArgs {
  std::string job_dir;     // holds job.json (the spec, job_record_to_json); artifacts go here
  std::string config_dir;  // estimator.yaml, rigs/, scenarios/
  int progress_fd = 3;     // the pipe to the server
  double playback_rate = 0.0;
  double snapshot_period_s = 0.5;
  std::vector<std::string> dataset_roots;
  // Landlock (worker_sandbox.hpp): reads beneath the roots, the config and the system only,
  // writes beneath the job directory only.
  bool sandbox = true;
};

// Exit codes of a worker, as ProcessJobRunner reads them.
constexpr int kWorkerCompleted = 0;
constexpr int kWorkerFailed = 1;  // after an error message on the pipe
constexpr int kWorkerCanceled = 2;

// Runs the job; `stop` is set by the caller's SIGTERM handler (and here when the server's end
// of the pipe is gone). Never throws: every failure is an error message and kWorkerFailed.
int run_job_worker(const JobWorkerArgs& args, std::atomic<bool>& stop);

}  // namespace emvlio::server
