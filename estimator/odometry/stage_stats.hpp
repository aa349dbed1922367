#pragma once
// Per-stage wall-time samples and their summary (count, mean, median, p95), the figures of
// stats.json and the snapshot. Timing never feeds back into the estimate, so the output stays
// deterministic.
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "estimator/common/cpu_clock.hpp"
#include "estimator/odometry/odometry_snapshot.hpp"

namespace emvlio::odometry {

class StageStats {
 public:
  void add(const std::string& stage, double ms) { samples_[stage].push_back(ms); }
  // Summary of one stage's samples (zeros when it has none).
  StageTiming summary(const std::string& stage) const;
  std::map<std::string, StageTiming> summaries() const;
  const std::map<std::string, std::vector<double>>& samples() const { return samples_; }

 private:
  std::map<std::string, std::vector<double>> samples_;
};

// Summary of a sample set; median and p95 by the nearest-rank definition on sorted samples
// (p95 = the ceil(0.95 n)-th smallest).
StageTiming summarize(std::vector<double> samples);

// Milliseconds since construction (steady clock).
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

// CPU milliseconds of the calling thread since construction: on a shared machine wall time
// includes waiting for a core, this does not.
class ThreadCpuStopwatch {
 public:
  ThreadCpuStopwatch() : start_(common::thread_cpu_ms()) {}
  double ms() const { return common::thread_cpu_ms() - start_; }

 private:
  double start_;
};

}  // namespace emvlio::odometry
