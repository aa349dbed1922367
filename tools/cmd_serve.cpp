// emvlio serve: the job server (server/). Flags override config/server.yaml, which --set
// overrides too. SIGINT/SIGTERM stop it cleanly: running jobs end interrupted with their
// newest snapshot saved, completed jobs and artifacts stay in the data dir.
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#include "estimator/io/atomic_file.hpp"
#include "estimator/io/config.hpp"
#include "server/estimator_job_runner.hpp"
#include "server/job_exports.hpp"
#include "server/process_job_runner.hpp"
#include "server/server_app.hpp"
#include "server/snapshot_scene.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"

namespace emvlio::tools {

namespace {

// The default job of `scripts/demo`: the simulator's CI quad through the estimator.
const char* kDemoJob = R"({"input": {"scenario": "ci_quad"}, "rig": "sim_default", "cameras": "none", "name": "demo"})";

void log_line(const std::string& line) {
  static std::mutex mutex;
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  std::lock_guard<std::mutex> lock(mutex);
  std::cerr << stamp << " " << line << "\n";
}

server::ServerParams load_server_params(const std::string& config, const std::vector<std::string>& sets,
                                        const std::string& host, int port, const std::string& data_dir,
                                        const std::string& token) {
  std::vector<io::ConfigOverride> overrides;
  for (const auto& s : sets) overrides.push_back(io::parse_override(s));
  auto params = io::load_params_file<server::ServerParams>(config, overrides);
  if (!host.empty()) params.host = host;
  if (port >= 0) params.port = port;
  if (!data_dir.empty()) params.data_dir = data_dir;
  if (!token.empty()) params.token = token;
  if (params.port > 65535) throw UsageError("--port must be in [0, 65535]");
  return params;
}

server::ServerComponents shipped_components(const server::ServerParams& params, bool quiet) {
  server::ServerComponents c;
  const std::string config_dir = params.config_dir.empty() ? default_config_dir() : params.config_dir;
  // Each job in its own process (issue #15): `emvlio worker`, this very binary.
  c.runner = std::make_unique<server::ProcessJobRunner>(
      server::worker_process_options(params, std::filesystem::read_symlink("/proc/self/exe").string(), config_dir),
      std::make_unique<server::EstimatorJobRunner>(config_dir));
  c.render_factory = server::make_snapshot_render_factory(params.render);
  const render::RenderParams render_params = params.render;
  c.write_exports = [render_params](const odometry::OdometrySnapshot& s, const std::string& dir) {
    server::write_trajectory_exports(s, dir);
    server::write_mesh_exports(s, dir, render_params);
  };
  if (!quiet) c.log = log_line;
  c.default_config_dir = default_config_dir();
  c.default_web_dir = (std::filesystem::path(default_config_dir()).parent_path() / "web").string();
  return c;
}

// The token's first line, trailing whitespace removed; an empty one is a usage error (an
// unreadable or empty token file must not silently mean "no authentication").
std::string read_token_file(const std::string& path) {
  std::string text;
  try {
    text = io::read_file(path);
  } catch (const std::runtime_error& e) {
    throw UsageError(std::string("--token-file: ") + e.what());
  }
  std::string line = text.substr(0, text.find('\n'));
  while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
  if (line.empty()) throw UsageError("--token-file: " + path + " holds no token");
  return line;
}

// Waits for a job to end; prints its summary. Returns the exit code.
int wait_for_job(server::ServerApp& app, const std::string& id, const std::string& data_dir,
                 const std::atomic<bool>& stopping) {
  for (;;) {
    const auto job = app.job(id);
    if (!job) return 1;
    if (server::is_terminal(job->state)) {
      std::cout << "job " << id << ": " << server::job_state_name(job->state)
                << (job->error.empty() ? "" : " (" + job->error + ")") << ", "
                << job->progress.scans_processed << " scans, real-time factor "
                << job->progress.real_time_factor << "\n";
      for (const auto& a : job->artifacts) std::cout << "  " << data_dir << "/jobs/" << id << "/" << a << "\n";
      return job->state == server::JobState::kCompleted ? 0 : 1;
    }
    if (stopping) return 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

}  // namespace

int run_serve(const Args& args) {
  std::string config = default_config_dir() + "/server.yaml";
  std::string host, data_dir, token, token_file;
  int port = -1;
  std::vector<std::string> sets;
  bool demo = false, demo_once = false, quiet = false;
  ArgParser p("serve", "Runs the job server: HTTP API, live snapshots, exports and the status page\n"
                       "(default http://127.0.0.1:8080/). Ctrl-C stops it cleanly.");
  p.option("--config", config, "server YAML", "FILE")
      .option("--host", host, "address to bind (non-loopback needs --token)", "HOST")
      .option("--port", port, "port (0: ephemeral)")
      .option("--data-dir", data_dir, "jobs database and artifacts", "DIR")
      .option("--token", token, "bearer token required for /api and /metrics (visible in ps: "
              "prefer --token-file or EMVLIO_TOKEN)", "TOKEN")
      .option("--token-file", token_file, "read the token from this file (its first line)", "FILE")
      .repeated("--set", sets, "override a server config key", "KEY=VALUE")
      .flag("--demo", demo, "submit the default job (ci_quad) at start")
      .flag("--demo-once", demo_once, "run the default job to completion, print it, exit")
      .flag("--quiet", quiet, "no request log");
  if (!p.parse(args)) return 0;
  if (!token_file.empty()) token = read_token_file(token_file);
  if (token.empty())
    if (const char* env = std::getenv("EMVLIO_TOKEN")) token = env;  // the CLI is the boundary: it may read it
  const auto params = load_server_params(config, sets, host, port, data_dir, token);
  server::check_bind_rule(params);

  // Block the stop signals in every thread; one watcher thread takes them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGUSR1);  // our own wake-up of the watcher at exit
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  server::ServerApp app(params, shipped_components(params, quiet));
  log_line("emvlio serve: listening on " + app.base_url() + "/ (data in " + params.data_dir + ")");
  std::atomic<bool> stopping{false};
  std::thread watcher([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    if (sig == SIGUSR1) return;
    log_line("emvlio serve: stopping (signal " + std::to_string(sig) + ")");
    stopping = true;
    app.stop();
  });
  int rc = 0;
  if (demo || demo_once) {
    const auto job = app.submit_json(kDemoJob);
    log_line("emvlio serve: demo job " + job.id + " at " + app.base_url() + "/#job=" + job.id);
    if (demo_once) {
      app.start_background();
      rc = wait_for_job(app, job.id, params.data_dir, stopping);
      app.stop();
    }
  }
  if (!demo_once) app.serve();
  app.stop();
  if (!stopping) pthread_kill(watcher.native_handle(), SIGUSR1);
  watcher.join();
  return rc;
}

}  // namespace emvlio::tools
