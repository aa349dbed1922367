#pragma once
// The status page's x-y plot and APE-over-time plot (issue #20): the job's estimate aligned onto
// its ground truth with the evaluation's own alignment, each pose coloured by its APE.
//  - A completed job with evaluation.json: that file's alignment (estimate -> ground truth) and
//    APE statistics, so the plot shows what the evaluation measured (at the snapshot's poses,
//    the errors are the evaluation's own: same transform, association and ground truth).
//  - A running job: eval::umeyama_alignment (SE(3), evo's definition, as the run's evaluation
//    uses) over the poses so far, matched by evo's matching_time_indices.
//  - No ground truth, or fewer than 3 matched poses: the estimate as it is, "aligned": "none".
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "estimator/common/nav_state.hpp"
#include "estimator/eval/evaluation.hpp"

namespace emvlio::server {

struct EvaluationSummary {
  eval::AlignmentTransform alignment;
  std::string alignment_kind = "se3";
  double ape_rmse = 0.0;
  double ape_max = 0.0;
  double rpe_rmse = 0.0;
};

// Parses evaluation.json (docs/EVALUATION.md); throws std::runtime_error naming `source`.
EvaluationSummary parse_evaluation_summary(const std::string& text, const std::string& source);

// The JSON object of GET /api/jobs/{id}/trajectory.json (fields in docs/SERVER.md):
// estimate [[x, y], ...] (aligned when "aligned" is not "none"), ape [m or null per estimate
// point], ground_truth [[x, y], ...], ape_over_time [[s since start, m], ...], ape_rmse, ape_max.
// Each polyline is decimated to at most max_points.
std::string trajectory_view_json(std::uint64_t version, const common::Trajectory& estimate,
                                 const common::Trajectory& ground_truth, const EvaluationSummary* final_eval,
                                 std::size_t max_points);

// Parsed groundtruth.tum per job directory, read once (the runner writes it atomically before
// the run starts); a missing file is not cached, so a live job's overlay appears when written.
class GroundTruthCache {
 public:
  explicit GroundTruthCache(std::size_t capacity = 16) : capacity_(capacity) {}
  // Empty when the directory has no (readable) groundtruth.tum.
  std::shared_ptr<const common::Trajectory> get(const std::string& job_dir);

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::unordered_map<std::string, std::shared_ptr<const common::Trajectory>> cache_;
};

}  // namespace emvlio::server
