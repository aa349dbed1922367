// emvlio sweep: one scenario or input over camera combinations x seeds (the paper's Table II),
// each run an `emvlio run` into <out>/runs/<name>/ with its manifest (runner/sweep.hpp):
//   emvlio sweep --scenario S --cameras none,front,all --seeds 1..5 --out DIR [-j N]
//       runs them here, N at a time, then prints the table;
//   ... --slurm   writes DIR/sweep.sbatch (one array task per run) instead of running;
//   ... --server URL   submits the runs as jobs to an emvlio server and fetches their results;
//   emvlio sweep --task K --out DIR   runs the K-th (what each array task does);
//   emvlio sweep --collect DIR   the table (mean ± std over seeds), also DIR/table.md, .csv.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>

#include "estimator/io/atomic_file.hpp"
#include "runner/sweep.hpp"
#include "tools/args.hpp"
#include "tools/commands.hpp"
#include "tools/sweep_server.hpp"

extern char** environ;

namespace emvlio::tools {
namespace {

namespace fs = std::filesystem;

struct SweepArgs {
  std::string scenario, input, cameras = "all", seeds, rig, config, out, collect, task, server, token;
  std::vector<std::string> sets, scenario_sets;
  int jobs = 1;
  bool slurm = false;
};

std::string self_executable() { return fs::read_symlink("/proc/self/exe").string(); }

std::vector<std::string> run_command(const std::string& dir, const runner::SweepRun& run) {
  const std::string folder = runner::run_folder(dir, run);
  std::vector<std::string> argv{self_executable(), "run"};
  argv.insert(argv.end(), run.args.begin(), run.args.end());
  argv.insert(argv.end(), {"--out", folder, "--manifest", folder + "/manifest.json"});
  return argv;
}

// Starts `emvlio run` for one run, its output to runs/<name>.log; the child's pid.
pid_t start_run(const std::string& dir, const runner::SweepRun& run) {
  const std::vector<std::string> argv = run_command(dir, run);
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = dir + "/runs/" + run.name + ".log";
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

// Every run, at most `jobs` at once; the number that failed.
int run_locally(const std::string& dir, const std::vector<runner::SweepRun>& runs, int jobs) {
  std::map<pid_t, std::string> running;
  std::size_t next = 0;
  int failed = 0;
  while (next < runs.size() || !running.empty()) {
    while (next < runs.size() && static_cast<int>(running.size()) < jobs) {
      running[start_run(dir, runs[next])] = runs[next].name;
      std::cerr << "emvlio sweep: started " << runs[next++].name << "\n";
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0 && errno == EINTR) continue;
    if (pid < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    failed += ok ? 0 : 1;
    std::cerr << "emvlio sweep: " << running[pid] << (ok ? " completed" : " failed (see runs/" + running[pid] + ".log)")
              << "\n";
    running.erase(pid);
  }
  return failed;
}

std::string sbatch_script(const std::string& dir, std::size_t runs) {
  const std::string abs = fs::absolute(dir).lexically_normal().string();
  return "#!/bin/bash\n"
         "# emvlio sweep: one array task per run of " + abs + "/sweep.json (submit: sbatch " + abs +
         "/sweep.sbatch).\n"
         "#SBATCH --job-name=emvlio-sweep\n"
         "#SBATCH --array=0-" + std::to_string(runs - 1) + "\n"
         "#SBATCH --cpus-per-task=2\n"
         "#SBATCH --output=" + abs + "/runs/task-%a.log\n"
         "exec " + self_executable() + " sweep --task \"$SLURM_ARRAY_TASK_ID\" --out " + abs + "\n";
}

int collect(const std::string& dir) {
  const auto rows = runner::collect_sweep(dir);
  const std::string md = runner::sweep_table_markdown(rows);
  io::write_file_atomically(dir + "/table.md", md);
  io::write_file_atomically(dir + "/table.csv", runner::sweep_table_csv(rows));
  std::cout << md;
  int failed = 0;
  for (const auto& r : rows)
    for (const auto& f : r.failures) std::cout << "failed: " << f << "\n", ++failed;
  return failed ? 1 : 0;
}

// The K-th run of DIR's sweep, in this process (what a Slurm array task runs).
int run_task(const std::string& index, const std::string& dir) {
  const auto runs = runner::read_sweep_file(dir);
  std::size_t k = 0;
  try {
    std::size_t used = 0;
    k = std::stoul(index, &used);
    if (used != index.size()) throw std::invalid_argument(index);
  } catch (const std::exception&) {
    throw UsageError("--task: '" + index + "' is not a run index");
  }
  if (k >= runs.size()) throw UsageError("--task " + index + ": the sweep has " + std::to_string(runs.size()) + " runs");
  std::vector<std::string> argv = run_command(dir, runs[k]);
  return run_run(Args(argv.begin() + 2, argv.end()));
}

}  // namespace

int run_sweep(const Args& args) {
  SweepArgs a;
  ArgParser p("sweep", "Runs one scenario or input over camera combinations x seeds, each as `emvlio run` into\n"
                       "OUT/runs/<cameras>_seed<N>/ with its manifest, and tabulates ATE/RPE (mean ± std over\n"
                       "seeds), real-time factor and VIO resets per camera combination (the paper's Table II).");
  p.option("--scenario", a.scenario, "simulator scenario", "NAME")
      .option("--input", a.input, "bag, sequence folder or ASL dataset instead of --scenario", "PATH")
      .option("--cameras", a.cameras, "camera combinations, comma separated, each all | none | id+id", "LIST")
      .option("--seeds", a.seeds, "scenario seeds: 1..5 or 1,4,9 (default: the scenario's own)", "SEEDS")
      .option("--rig", a.rig, "rig YAML or a shipped rig's name", "FILE")
      .option("--config", a.config, "estimator tuning YAML", "FILE")
      .repeated("--set", a.sets, "override a config key in every run", "KEY=VALUE")
      .repeated("--scenario-set", a.scenario_sets, "override a scenario key in every run", "KEY=VALUE")
      .option("--out", a.out, "sweep folder (sweep.json, runs/, table.md)", "DIR")
      .option("-j", a.jobs, "runs at once when running here (default 1)")
      .flag("--slurm", a.slurm, "write OUT/sweep.sbatch (a Slurm job array) instead of running")
      .option("--server", a.server, "submit the runs as jobs to this emvlio server (scenarios only)", "URL")
      .option("--token", a.token, "the server's token (default: $EMVLIO_TOKEN)", "TOKEN")
      .option("--task", a.task, "run the K-th run (0-based) of the sweep folder --out", "K")
      .option("--collect", a.collect, "tabulate the runs of a sweep folder", "DIR");
  if (!p.parse(args)) return 0;
  if (!a.collect.empty()) return collect(a.collect);
  if (a.out.empty()) throw UsageError("--out is required");
  if (!a.task.empty()) return run_task(a.task, a.out);
  if (a.jobs < 1 || a.jobs > 64) throw UsageError("-j must be in [1, 64]");
  runner::SweepSpec spec;
  spec.scenario = a.scenario;
  spec.input = a.input;
  spec.rig = a.rig.empty() ? "" : rig_path(a.rig);
  spec.config = a.config;
  spec.sets = a.sets;
  spec.scenario_sets = a.scenario_sets;
  std::vector<runner::SweepRun> runs;
  try {
    spec.cameras = runner::split_list(a.cameras, ',');
    if (!a.seeds.empty()) spec.seeds = runner::parse_seeds(a.seeds);
    runs = runner::expand_sweep(spec);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  runner::write_sweep_file(a.out, runs);
  if (a.slurm) {
    io::write_file_atomically(a.out + "/sweep.sbatch", sbatch_script(a.out, runs.size()));
    std::cout << "emvlio sweep: " << runs.size() << " runs; submit with: sbatch " << a.out << "/sweep.sbatch\n"
              << "then: emvlio sweep --collect " << a.out << "\n";
    return 0;
  }
  if (!a.server.empty()) {
    const char* env = std::getenv("EMVLIO_TOKEN");
    const SweepServer server{a.server, a.token.empty() && env ? env : a.token, a.rig};
    const int failed = run_on_server(a.out, spec, runs, server);
    const int table = collect(a.out);
    return failed || table ? 1 : 0;
  }
  const int failed = run_locally(a.out, runs, a.jobs);
  const int table = collect(a.out);
  return failed || table ? 1 : 0;
}

}  // namespace emvlio::tools
