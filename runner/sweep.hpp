#pragma once
// Parameter sweeps (issue #18, deliver 3): one input or scenario, every camera combination x
// seed (the paper's Table II), as a list of `emvlio run` argument lists kept in <dir>/sweep.json,
// and the collection of the runs' results into one table (mean +- std over seeds).
// Library code: reads and writes only the sweep folder it is given.
#include <optional>
#include <string>
#include <vector>

namespace emvlio::runner {

struct SweepSpec {
  std::string scenario;                    // a simulator scenario, or
  std::string input;                       // a bag, folder or ASL dataset
  std::vector<std::string> cameras = {"all"};  // per entry: all | none | id+id+...
  std::vector<int> seeds;                  // the scenario's `seed`; empty: as it is
  std::string rig;
  std::string config;                      // estimator.yaml; empty: the shipped one
  std::vector<std::string> sets, scenario_sets;
};

struct SweepRun {
  std::string name;     // <cameras>_seed<N> (or <cameras>): the run's folder under runs/
  std::string cameras;  // as `emvlio run --cameras` takes it (id,id,...)
  std::optional<int> seed;
  std::vector<std::string> args;  // of `emvlio run`, without --out and --manifest
};

// The pieces of `text` between the separators ("a,,b" -> a, "", b; "" -> one empty piece).
std::vector<std::string> split_list(const std::string& text, char separator);

// "1..5" or "1,4,9" (throws std::invalid_argument naming the text).
std::vector<int> parse_seeds(const std::string& text);
// Every camera entry x seed, in that order. Throws std::invalid_argument on a bad spec.
std::vector<SweepRun> expand_sweep(const SweepSpec& spec);

// <dir>/sweep.json: the runs; read back by `emvlio sweep --task` and `--collect`.
void write_sweep_file(const std::string& dir, const std::vector<SweepRun>& runs);
// Throws std::runtime_error naming the file on one that is not a sweep.
std::vector<SweepRun> read_sweep_file(const std::string& dir);
std::string run_folder(const std::string& dir, const SweepRun& run);  // <dir>/runs/<name>

struct SweepRow {
  std::string cameras;
  int runs = 0, completed = 0;       // of this camera entry; completed per its manifest
  int evaluated = 0;                 // with an evaluation.json
  double ate_mean = 0, ate_std = 0;  // APE RMSE [m] over the evaluated runs (std: sample, n-1)
  double rpe_mean = 0, rpe_std = 0;
  double rtf_mean = 0;               // stats.json real_time_factor
  double vio_resets_mean = 0;
  std::vector<std::string> failures;  // run name: why
};

// One row per camera entry, in the sweep's order.
std::vector<SweepRow> collect_sweep(const std::string& dir);
std::string sweep_table_markdown(const std::vector<SweepRow>& rows);
std::string sweep_table_csv(const std::vector<SweepRow>& rows);

}  // namespace emvlio::runner
