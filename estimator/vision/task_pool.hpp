#pragma once
// A small fixed pool of worker threads that runs a batch of independent jobs and returns when
// all are done. Jobs write only their own outputs, so what they compute does not depend on
// which worker ran them or in what order; the exception of the lowest failing job is rethrown to the
// caller.
#include <condition_variable>
#include <cstdint>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace emvlio::vision {

class TaskPool {
 public:
  // workers <= 1: no threads, run() runs the jobs on the caller's thread.
  explicit TaskPool(int workers);
  ~TaskPool();
  TaskPool(const TaskPool&) = delete;
  TaskPool& operator=(const TaskPool&) = delete;

  void run(const std::vector<std::function<void()>>& jobs);
  int workers() const { return static_cast<int>(threads_.size()); }
  // CPU time the worker threads spent in jobs so far [ms] (0 without threads: then the jobs
  // ran on the caller's thread and count there).
  double worker_cpu_ms() const;

 private:
  void work();

  std::vector<std::thread> threads_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::vector<std::function<void()>>* jobs_ = nullptr;
  std::size_t next_ = 0, finished_ = 0;
  std::size_t error_job_ = 0;
  std::int64_t worker_cpu_ns_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace emvlio::vision
