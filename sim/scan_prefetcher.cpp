#include "sim/scan_prefetcher.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace emvlio::sim {

ScanPrefetcher::ScanPrefetcher(LidarSynthesizer& lidar, std::vector<common::Timestamp> starts,
                               std::size_t depth)
    : lidar_(lidar), starts_(std::move(starts)), depth_(depth < 1 ? 1 : depth),
      worker_([this] { run(); }) {}

ScanPrefetcher::~ScanPrefetcher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  space_.notify_all();
  worker_.join();
}

void ScanPrefetcher::run() {
  for (const common::Timestamp start : starts_) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      space_.wait(lock, [&] { return stop_ || done_.size() < depth_; });
      if (stop_) return;
    }
    try {
      common::LidarScan scan = lidar_.scan(start);  // outside the lock: the long part
      std::lock_guard<std::mutex> lock(mutex_);
      done_.push_back(std::move(scan));
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      ready_.notify_all();
      return;
    }
    ready_.notify_one();
  }
}

common::LidarScan ScanPrefetcher::take(common::Timestamp start) {
  if (taken_ >= starts_.size() || starts_[taken_] != start)
    throw std::logic_error("ScanPrefetcher: scan at " + std::to_string(start) +
                           " ns asked for out of order");
  std::unique_lock<std::mutex> lock(mutex_);
  ready_.wait(lock, [&] { return !done_.empty() || error_; });
  if (done_.empty()) std::rethrow_exception(error_);  // scans cast before the error come first
  common::LidarScan scan = std::move(done_.front());
  done_.pop_front();
  ++taken_;
  lock.unlock();
  space_.notify_one();
  return scan;
}

}  // namespace emvlio::sim
