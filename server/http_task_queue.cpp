#include "server/http_task_queue.hpp"

#include <algorithm>

namespace emvlio::server {

ElasticTaskQueue::ElasticTaskQueue(std::size_t initial_threads, std::size_t max_threads)
    : max_threads_(std::max<std::size_t>(1, max_threads)) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < std::min(initial_threads, max_threads_); ++i) start_thread();
}

void ElasticTaskQueue::start_thread() {
  threads_.emplace_back([this] { work(); });
}

void ElasticTaskQueue::enqueue(std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;  // as httplib's pool: the accept loop has ended
    tasks_.push_back(std::move(task));
    // Every queued task needs an idle thread of its own; start one while under the cap.
    if (tasks_.size() > idle_ && threads_.size() < max_threads_) start_thread();
  }
  wake_.notify_one();
}

void ElasticTaskQueue::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    ++idle_;
    wake_.wait(lock, [&] { return stopping_ || !tasks_.empty(); });
    --idle_;
    if (tasks_.empty()) return;  // stopping and drained
    std::function<void()> task = std::move(tasks_.front());
    tasks_.pop_front();
    lock.unlock();
    task();
    lock.lock();
  }
}

void ElasticTaskQueue::shutdown() {
  std::vector<std::thread> threads;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    threads.swap(threads_);
  }
  wake_.notify_all();
  for (auto& t : threads) t.join();
}

std::size_t ElasticTaskQueue::threads() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return threads_.size();
}

}  // namespace emvlio::server
