#pragma once
// Casts a run's LiDAR scans ahead of their consumer on one worker thread, so that ray casting
// overlaps camera rendering (which must stay on the GL context's thread). The worker makes the
// same LidarSynthesizer::scan calls, in the same order, as a synchronous source would: the
// noise stream and so every byte are the same whatever the thread timing.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "estimator/common/measurements.hpp"
#include "sim/lidar_synth.hpp"

namespace emvlio::sim {

class ScanPrefetcher {
 public:
  // starts: the scan starts to cast, increasing (dropped scans left out). At most `depth`
  // finished scans wait for take(). `lidar` must outlive the prefetcher and is used by its
  // worker only. The worker starts at once.
  ScanPrefetcher(LidarSynthesizer& lidar, std::vector<common::Timestamp> starts, std::size_t depth);
  ~ScanPrefetcher();  // stops the worker after the scan it is casting, and joins it
  ScanPrefetcher(const ScanPrefetcher&) = delete;
  ScanPrefetcher& operator=(const ScanPrefetcher&) = delete;

  // The next scan in `starts` order; waits for the worker. Rethrows the worker's exception.
  // Throws std::logic_error if `start` is not the next start (the caller lost step).
  common::LidarScan take(common::Timestamp start);

 private:
  void run();

  LidarSynthesizer& lidar_;
  const std::vector<common::Timestamp> starts_;
  const std::size_t depth_;
  std::size_t taken_ = 0;  // consumer side: scans handed out
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<common::LidarScan> done_;
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread worker_;  // last: starts after everything above exists
};

}  // namespace emvlio::sim
