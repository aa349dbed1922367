// emvlio worker: one server job in its own process (server/job_worker.hpp). The server starts
// it (server/process_job_runner.hpp); it is not meant to be run by hand. SIGTERM and SIGINT
// stop the job at its next measurement (exit code 2).
#include <signal.h>

#include <atomic>

#include "server/job_worker.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {

namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

extern "C" void on_stop_signal(int) { g_stop.store(true); }

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);
  signal(SIGPIPE, SIG_IGN);  // a server gone away is EPIPE on the progress pipe, not death
}

}  // namespace

int run_worker(const Args& args) {
  server::JobWorkerArgs w;
  ArgParser p("worker", "Runs one server job in this process (started by `emvlio serve`).");
  p.option("--job-dir", w.job_dir, "the job's directory (holds job.json)", "DIR")
      .option("--config-dir", w.config_dir, "estimator.yaml, rigs/, scenarios/", "DIR")
      .option("--progress-fd", w.progress_fd, "file descriptor of the pipe to the server")
      .option("--playback-rate", w.playback_rate, "sensor-time speed (0: as fast as possible)")
      .option("--snapshot-period", w.snapshot_period_s, "seconds between snapshots")
      .repeated("--root", w.dataset_roots, "a dataset root the job's files must be inside", "DIR");
  if (!p.parse(args)) return 0;
  if (w.job_dir.empty() || w.config_dir.empty()) throw UsageError("--job-dir and --config-dir are required");
  install_stop_handlers();
  return server::run_job_worker(w, g_stop);
}

}  // namespace emvlio::tools
