#pragma once
// What a run leaves in its output folder, the same files from `emvlio run` and a server job:
//   trajectory.tum, trajectory.kitti   the IMU pose at every scan end (all of them)
//   map.pcd                            every map point (world frame, the map's voxels)
//   stats.json                         stage timings, sizes per scan, counters, health (one schema)
//   scans.jsonl                        one JSON object per scan, written as the run goes (ScanRowsFile)
//   groundtruth.tum, evaluation.json   with ground truth: it in the IMU frame, and APE/RPE as
//                                      `emvlio eval` computes them (SE(3) alignment)
// The effective config (config.yaml, rig.yaml) is written before the run (run_config.hpp).
#include <fstream>
#include <optional>
#include <string>

#include "estimator/eval/evaluation.hpp"
#include "runner/run_loop.hpp"

namespace emvlio::runner {

// stats.json of a run.
std::string stats_to_json(const RunResult& result);

// scans.jsonl in dir: each scan's row appended as it completes, so that a run of any length
// keeps no rows in memory and a failed run leaves the rows up to its failure.
class ScanRowsFile : public ScanSink {
 public:
  explicit ScanRowsFile(const std::string& dir);  // throws when the file cannot be created
  void add(const ScanRow& row) override;
  void close();  // flushes; throws when a write failed

 private:
  std::string path_;
  std::ofstream out_;
};

struct RunArtifacts {
  // With ground truth and enough matched poses to align; else no evaluation.json and, when
  // there was ground truth, why not (no_evaluation).
  std::optional<eval::EvaluationResult> evaluation;
  std::string no_evaluation;
};

// Writes every artifact above into dir (each file atomically).
RunArtifacts write_run_artifacts(const std::string& dir, const RunResult& result,
                                 const common::Trajectory& ground_truth);

}  // namespace emvlio::runner
