#pragma once
// GET /api/compare?jobs=a,b,...: the runs side by side (issue #20), the paper's Table II when
// the jobs are the camera combinations of one input: ATE and RPE (evaluation.json's RMSE, SE(3)
// aligned), real-time factor, VIO resets, per job; as JSON or CSV (?format=csv).
#include <optional>
#include <string>
#include <vector>

#include "server/job.hpp"

namespace emvlio::server {

struct CompareRow {
  std::string id, name, input, rig, cameras, state;
  std::optional<double> ate_rmse_m, rpe_rmse_m;  // none without an evaluation
  // The estimator's (stats.json: data duration / time inside the estimator), else the job's
  // sensor time / wall time, which includes reading or simulating the input.
  double real_time_factor = 0.0;
  std::int64_t vio_resets = 0;
  std::int64_t scans = 0;
};

// stats_json: the job's stats.json text, empty when it has none.
CompareRow compare_row(const JobInfo& info, const std::string& stats_json);
std::string compare_json(const std::vector<CompareRow>& rows);
// RFC 4180 CSV with a header line; a field a spreadsheet would run as a formula (= + - @ first)
// is prefixed with ' (job names are the client's text).
std::string compare_csv(const std::vector<CompareRow>& rows);

}  // namespace emvlio::server
