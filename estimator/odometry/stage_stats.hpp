#pragma once
// Per-stage wall-time statistics (count, mean, median, p95), the figures of stats.json and the
// snapshot, in bounded memory: a long-lived server runs for hours, so samples are not kept.
// Each stage holds a histogram of logarithmic bins 0.5 % wide; median and p95 are read from
// it (within 0.5 % of the exact nearest-rank value, clamped to the exact min and max), count,
// mean, min and max are exact. Timing never feeds back into the estimate, so the output stays
// deterministic.
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "estimator/common/cpu_clock.hpp"
#include "estimator/odometry/odometry_snapshot.hpp"

namespace emvlio::odometry {

// Streaming quantiles of non-negative samples [ms] in at most kMaxBins counters.
class StreamingQuantiles {
 public:
  static constexpr double kSmallestMs = 1e-4;     // below this a sample counts as 0
  static constexpr double kBinRatio = 1.005;      // relative width of a bin
  static constexpr int kMaxBins = 5000;           // up to 1e-4 * 1.005^5000 ms ~ 7e6 s

  void add(double ms);
  std::int64_t count() const { return count_; }
  // The value of nearest rank `rank` (1-based): the bin's geometric centre within [min, max].
  double at_rank(std::int64_t rank) const;
  StageTiming summary() const;

 private:
  std::vector<std::int64_t> bins_;  // bins_[0]: zeros; bins_[i]: [lo * r^(i-1), lo * r^i)
  std::int64_t count_ = 0;
  double sum_ = 0.0, min_ = 0.0, max_ = 0.0;
};

class StageStats {
 public:
  void add(const std::string& stage, double ms) { stages_[stage].add(ms); }
  // Summary of one stage (zeros when it has no samples).
  StageTiming summary(const std::string& stage) const;
  std::map<std::string, StageTiming> summaries() const;

 private:
  std::map<std::string, StreamingQuantiles> stages_;
};

// Exact summary of a sample set; median and p95 by the nearest-rank definition on sorted
// samples (p95 = the ceil(0.95 n)-th smallest). The oracle StreamingQuantiles is tested against.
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
