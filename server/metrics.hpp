#pragma once
// The server's Prometheus metrics (text exposition format 0.0.4). Labels are bounded sets
// only (route patterns, status codes, stage names, job states): never job ids or paths.
#include <array>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>

namespace emvlio::server {

// Cumulative histogram with fixed bucket bounds [s].
class Histogram {
 public:
  static constexpr std::array<double, 12> kBounds = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025,
                                                     0.05,   0.1,   0.25,   0.5,   1.0,  2.5};
  void observe(double seconds);
  // Appends the _bucket/_sum/_count lines of `name` with `labels` ("" or `a="b"`).
  void write(std::string& out, const std::string& name, const std::string& labels) const;

 private:
  std::array<std::uint64_t, kBounds.size()> counts_{};
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
};

class Metrics {
 public:
  void count_request(const std::string& route, int status, double seconds);
  void observe_stage(const std::string& stage, double seconds);
  void observe_render(double seconds, bool cache_hit);
  void add_scans(std::int64_t n);
  void count_store_error();  // a job record that could not be written to SQLite (after retries)
  void set_sse_streams(int n);

  // The exposition text; job counts by state come from the caller (the job manager).
  std::string render(const std::map<std::string, int>& jobs_by_state) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_;
  std::map<std::string, Histogram> request_seconds_;
  std::map<std::string, Histogram> stage_seconds_;
  Histogram render_seconds_;
  std::uint64_t render_cache_hits_ = 0;
  std::uint64_t render_cache_misses_ = 0;
  std::int64_t scans_ = 0;
  std::uint64_t store_errors_ = 0;
  int sse_streams_ = 0;
};

}  // namespace emvlio::server
