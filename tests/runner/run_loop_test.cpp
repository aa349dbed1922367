// The run loop keeps no per-scan rows: they stream to scans.jsonl, and the bounded per-scan
// summaries in stats.json must agree with those rows (the oracle: exact statistics over them).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "estimator/odometry/stage_stats.hpp"
#include "runner/run_artifacts.hpp"
#include "runner/run_config.hpp"
#include "runner/run_input.hpp"
#include "runner/run_loop.hpp"

namespace emvlio::runner {
namespace {

std::vector<nlohmann::json> read_rows(const std::string& path) {
  std::vector<nlohmann::json> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) rows.push_back(nlohmann::json::parse(line));
  return rows;
}

TEST(RunLoop, ScanRowsStreamToDiskAndSummariesMatchThem) {
  const std::string config = std::string(EMVLIO_SOURCE_DIR) + "/config";
  const RunConfig cfg = load_run_config(config + "/estimator.yaml", config + "/rigs/sim_default.yaml", {});
  InputSpec spec;
  spec.input = "ci_quad";
  spec.cameras = "none";
  spec.scenario_overrides = {{"duration_s", "3"}};
  OpenedInput in = open_input(spec, cfg);
  const std::string dir = ::testing::TempDir() + "/run_loop_rows";
  std::filesystem::create_directories(dir);
  ScanRowsFile file(dir);
  const RunResult r = run_estimator(*in.source, cfg.estimator, {}, nullptr, in.span, &file);
  file.close();

  const std::vector<nlohmann::json> rows = read_rows(dir + "/scans.jsonl");
  ASSERT_EQ(static_cast<std::int64_t>(rows.size()), r.counters.scans_processed);
  ASSERT_GT(rows.size(), 20u);
  std::vector<double> before, iterations;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i]["stamp_ns"].get<common::Timestamp>(), r.trajectory[i].stamp);
    before.push_back(rows[i]["points_before_noise_removal"].get<double>());
    if (rows[i]["iterations"].get<int>() > 0) iterations.push_back(rows[i]["iterations"].get<double>());
  }
  const odometry::StageTiming want_before = odometry::summarize(before);
  const odometry::StageTiming got_before = r.per_scan.summary("points_before_noise_removal");
  EXPECT_EQ(got_before.count, want_before.count);
  EXPECT_NEAR(got_before.mean_ms, want_before.mean_ms, 1e-9 * want_before.mean_ms);
  EXPECT_NEAR(got_before.median_ms, want_before.median_ms, 0.005 * want_before.median_ms);
  const odometry::StageTiming want_it = odometry::summarize(iterations);
  const odometry::StageTiming got_it = r.per_scan.summary("iterations");
  EXPECT_EQ(got_it.count, want_it.count);
  EXPECT_EQ(got_it.median_ms, want_it.median_ms);  // small counts come out exact
  EXPECT_EQ(got_it.p95_ms, want_it.p95_ms);
  EXPECT_EQ(rows.size() - iterations.size(), 1u);  // only the first scan (it makes the map) is not matched
}

TEST(RunLoop, ScanRowsFileRefusesAFolderItCannotWrite) {
  EXPECT_THROW(ScanRowsFile("/nonexistent/folder"), std::runtime_error);
}

}  // namespace
}  // namespace emvlio::runner
