#include "estimator/map/ikd_rebuild_worker.hpp"

#include <utility>

#include "estimator/common/cpu_clock.hpp"

namespace emvlio::map::detail {

RebuildWorker::~RebuildWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void RebuildWorker::submit(Job job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = std::move(job);
    result_.reset();
  }
  in_flight_ = true;
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
  cv_.notify_all();
}

bool RebuildWorker::ready() {
  if (!in_flight_) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  return result_.has_value();
}

RebuildWorker::Result RebuildWorker::take() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return result_.has_value(); });
  Result r = std::move(*result_);
  result_.reset();
  in_flight_ = false;
  return r;
}

void RebuildWorker::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return stop_ || job_.has_value(); });
    if (stop_) return;
    Job job = std::move(*job_);
    job_.reset();
    lock.unlock();

    const std::int64_t t0 = common::thread_cpu_ns();
    Result r;
    r.pool.add_free(job.slots);
    r.pool.sort_free_for_locality();
    r.root = build_balanced(job.points.data(), job.points.data() + job.points.size(), r.pool,
                            job.voxel);
    r.build_ns = common::thread_cpu_ns() - t0;

    lock.lock();
    result_ = std::move(r);
    cv_.notify_all();
  }
}

}  // namespace emvlio::map::detail
