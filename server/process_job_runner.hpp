#pragma once
// Jobs in their own processes (issue #15, deliver 1): the server's JobRunner that runs each job
// as `emvlio worker` (job_worker.hpp), so whatever a job does to itself (a crash on a hostile
// input, a runaway allocation, an endless loop) ends that job, never the server.
//
// The worker gets the job's spec in <job_dir>/job.json, writes its artifacts into the job
// directory as an in-process job would, and sends snapshots and stage timings over a pipe
// (worker_protocol.hpp); its stdout and stderr go to <job_dir>/worker.log. The worker has its
// own process group (terminal signals reach the server only), dies with the server thread that
// started it (PR_SET_PDEATHSIG), and runs under RLIMIT_AS when a memory limit is set.
//
// Ends: exit 0 completed; exit 1 failed with the worker's own message; cancel (DELETE or the
// server's shutdown) sends SIGTERM, then SIGKILL after kill_grace_s; a wall-time limit kills it
// ("timeout"); any signal it dies of is named ("signal 11 (Segmentation fault)").
#include <cstdint>
#include <memory>
#include <string>

#include "server/job_runner.hpp"
#include "server/server_params.hpp"

namespace emvlio::server {

struct WorkerProcessOptions {
  std::string executable;            // the emvlio binary
  std::string config_dir;            // handed to the worker (estimator.yaml, rigs/, scenarios/)
  std::int64_t memory_limit_mb = 0;  // RLIMIT_AS of the worker; 0: none
  double timeout_s = 0.0;            // wall-time limit of one job; 0: none
  double kill_grace_s = 1.0;         // from SIGTERM to SIGKILL when a job is canceled
  std::size_t max_message_bytes = std::size_t{1} << 30;  // one progress frame, at most
};

// The options `emvlio serve` runs its workers with: the limits of `params`.
WorkerProcessOptions worker_process_options(const ServerParams& params, std::string executable,
                                            std::string config_dir);

class ProcessJobRunner : public JobRunner {
 public:
  // `checker` answers validate() and scenarios() in the server's process (cheap and
  // input-independent); it does not run jobs.
  ProcessJobRunner(WorkerProcessOptions options, std::unique_ptr<JobRunner> checker);

  JobResult run(const JobSpec& spec, const JobContext& context) override;
  void validate(const JobSpec& spec) const override { checker_->validate(spec); }
  std::vector<std::string> scenarios() const override { return checker_->scenarios(); }

 private:
  WorkerProcessOptions options_;
  std::unique_ptr<JobRunner> checker_;
};

}  // namespace emvlio::server
