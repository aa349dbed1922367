// Sweeps (issue #18): the expansion of camera combinations x seeds into `emvlio run` argument
// lists, sweep.json round trips and refuses names that are paths, and the collected table's
// mean and sample standard deviation against hand-made run folders.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "runner/run_manifest.hpp"
#include "runner/sweep.hpp"

namespace emvlio::runner {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(EMVLIO_TEST_OUTPUT_DIR) / "runner" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool has_pair(const std::vector<std::string>& args, const std::string& a, const std::string& b) {
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == a && args[i + 1] == b) return true;
  return false;
}

TEST(Sweep, SeedsFromRangesAndLists) {
  EXPECT_EQ(parse_seeds("1..4"), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(parse_seeds("7"), (std::vector<int>{7}));
  EXPECT_EQ(parse_seeds("2,5,9"), (std::vector<int>{2, 5, 9}));
  for (const char* bad : {"", "1..", "..3", "3..1", "a", "1,,2", "1..2x", "0..100000"})
    EXPECT_THROW(parse_seeds(bad), std::invalid_argument) << bad;
}

TEST(Sweep, ExpandsCameraCombinationsTimesSeeds) {
  SweepSpec spec;
  spec.scenario = "quad_hard";
  spec.cameras = {"none", "front+left", "all"};
  spec.seeds = {1, 2};
  spec.sets = {"lio.nns_skip.alpha=3"};
  const auto runs = expand_sweep(spec);
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[0].name, "none_seed1");
  EXPECT_EQ(runs[3].name, "front+left_seed2");
  EXPECT_EQ(runs[3].cameras, "front,left");
  EXPECT_TRUE(has_pair(runs[3].args, "--scenario", "quad_hard"));
  EXPECT_TRUE(has_pair(runs[3].args, "--scenario-set", "seed=2"));
  EXPECT_TRUE(has_pair(runs[3].args, "--cameras", "front,left"));
  EXPECT_TRUE(has_pair(runs[5].args, "--set", "lio.nns_skip.alpha=3"));
  spec.seeds.clear();
  EXPECT_EQ(expand_sweep(spec)[1].name, "front+left");
  SweepSpec bad = spec;
  bad.cameras = {"../etc"};
  EXPECT_THROW(expand_sweep(bad), std::invalid_argument);
  bad = spec;
  bad.cameras = {"front", "front"};
  EXPECT_THROW(expand_sweep(bad), std::invalid_argument);
  bad = spec;
  bad.input = "/data/x.bag";
  EXPECT_THROW(expand_sweep(bad), std::invalid_argument);  // both an input and a scenario
  bad.scenario.clear();
  bad.seeds = {1};
  EXPECT_THROW(expand_sweep(bad), std::invalid_argument);  // seeds without the simulator
}

TEST(Sweep, SweepFileRoundTripsAndRefusesPaths) {
  const fs::path dir = scratch("sweep_file");
  SweepSpec spec;
  spec.scenario = "ci_quad";
  spec.cameras = {"none", "front"};
  spec.seeds = {4};
  const auto runs = expand_sweep(spec);
  write_sweep_file(dir.string(), runs);
  const auto back = read_sweep_file(dir.string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].name, "front_seed4");
  EXPECT_EQ(back[1].args, runs[1].args);
  EXPECT_EQ(*back[1].seed, 4);
  std::ofstream(dir / "sweep.json") << R"({"format": "emvlio-sweep", "runs": [{"name": "../../etc", "cameras": "all", "seed": null, "args": []}]})";
  EXPECT_THROW(read_sweep_file(dir.string()), std::runtime_error);
  std::ofstream(dir / "sweep.json") << "not json";
  EXPECT_THROW(read_sweep_file(dir.string()), std::runtime_error);
}

// A run folder as `emvlio run --manifest` leaves it.
void fake_run(const fs::path& folder, bool completed, double ate, double rpe, double rtf, int resets) {
  fs::create_directories(folder);
  std::ofstream(folder / "evaluation.json") << R"({"ape": {"stats": {"rmse": )" << ate
                                            << R"(}}, "rpe": {"stats": {"rmse": )" << rpe << "}}}";
  std::ofstream(folder / "stats.json") << R"({"real_time_factor": )" << rtf
                                       << R"(, "vio_resets_by_reason": {"diverged": )" << resets << "}}";
  write_manifest((folder / "manifest.json").string(), folder.string(),
                 {completed, completed ? 0 : 1, completed ? "" : "the estimator gave up: diverged"});
}

TEST(Sweep, CollectsMeanAndSampleStdPerCameraCombination) {
  const fs::path dir = scratch("sweep_collect");
  SweepSpec spec;
  spec.scenario = "ci_quad";
  spec.cameras = {"none", "all"};
  spec.seeds = {1, 2, 3};
  const auto runs = expand_sweep(spec);
  write_sweep_file(dir.string(), runs);
  fake_run(dir / "runs/none_seed1", true, 0.1, 0.01, 4.0, 0);
  fake_run(dir / "runs/none_seed2", true, 0.3, 0.03, 6.0, 2);
  fake_run(dir / "runs/none_seed3", false, 9.0, 9.0, 1.0, 9);  // failed: left out of the means
  fake_run(dir / "runs/all_seed1", true, 0.05, 0.02, 2.0, 1);  // seeds 2 and 3 never ran
  const auto rows = collect_sweep(dir.string());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].cameras, "none");
  EXPECT_EQ(rows[0].runs, 3);
  EXPECT_EQ(rows[0].completed, 2);
  EXPECT_NEAR(rows[0].ate_mean, 0.2, 1e-12);
  EXPECT_NEAR(rows[0].ate_std, std::sqrt(0.02), 1e-12);  // sample std of 0.1 and 0.3
  EXPECT_NEAR(rows[0].rpe_mean, 0.02, 1e-12);
  EXPECT_NEAR(rows[0].rtf_mean, 5.0, 1e-12);
  EXPECT_NEAR(rows[0].vio_resets_mean, 1.0, 1e-12);
  ASSERT_EQ(rows[0].failures.size(), 1u);
  EXPECT_EQ(rows[0].failures[0], "none_seed3: the estimator gave up: diverged");
  EXPECT_EQ(rows[1].completed, 1);
  EXPECT_EQ(rows[1].ate_std, 0.0);
  EXPECT_EQ(rows[1].failures.size(), 2u);
  const std::string md = sweep_table_markdown(rows);
  EXPECT_NE(md.find("| none | 2 / 3 | 0.2000 ± 0.1414 | 0.0200 ± 0.0141 | 5.00 | 1.0 |"), std::string::npos) << md;
  EXPECT_NE(sweep_table_csv(rows).find("all,3,1,1,0.050000,0.000000"), std::string::npos);
}

}  // namespace
}  // namespace emvlio::runner
