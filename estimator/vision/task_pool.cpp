#include "estimator/vision/task_pool.hpp"

#include "estimator/common/cpu_clock.hpp"

namespace emvlio::vision {

TaskPool::TaskPool(int workers) {
  for (int i = 0; workers > 1 && i < workers; ++i) threads_.emplace_back([this] { work(); });
}

TaskPool::~TaskPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : threads_) t.join();
}

void TaskPool::run(const std::vector<std::function<void()>>& jobs) {
  if (threads_.empty()) {
    for (const auto& job : jobs) job();
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  jobs_ = &jobs;
  next_ = 0;
  finished_ = 0;
  error_ = nullptr;
  error_job_ = jobs.size();
  wake_.notify_all();
  done_.wait(lock, [&] { return finished_ == jobs.size(); });
  jobs_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

double TaskPool::worker_cpu_ms() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return 1e-6 * static_cast<double>(worker_cpu_ns_);
}

void TaskPool::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || (jobs_ && next_ < jobs_->size()); });
    if (stop_) return;
    const std::size_t i = next_++;
    const auto& job = (*jobs_)[i];
    lock.unlock();
    std::exception_ptr error;
    const std::int64_t cpu0 = common::thread_cpu_ns();
    try {
      job();
    } catch (...) {
      error = std::current_exception();
    }
    const std::int64_t cpu = common::thread_cpu_ns() - cpu0;
    lock.lock();
    worker_cpu_ns_ += cpu;
    if (error && i < error_job_) {  // the lowest failing job's, whoever finished first
      error_ = error;
      error_job_ = i;
    }
    if (++finished_ == jobs_->size()) done_.notify_all();
  }
}

}  // namespace emvlio::vision
