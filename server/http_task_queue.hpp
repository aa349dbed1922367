#pragma once
// The HTTP layer's connection threads (issue #15, finding 2): httplib 0.11 serves each
// connection on one thread from its first byte to its close, so a fixed pool of N threads is
// held by N slow clients (30 slowloris connections made /livez time out for a whole run).
// ElasticTaskQueue starts a thread per waiting connection up to max_threads, so slow clients
// must outnumber that cap, not the pool, before anyone else waits; beyond the cap connections
// queue in arrival order as before. Threads, once started, stay for the server's life.
// Eigen first: <resolv.h>, which httplib pulls in, defines `_res`, a name Eigen's headers use.
#include <Eigen/Core>
#include <httplib.h>

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace emvlio::server {

class ElasticTaskQueue : public httplib::TaskQueue {
 public:
  ElasticTaskQueue(std::size_t initial_threads, std::size_t max_threads);
  ~ElasticTaskQueue() override { shutdown(); }

  void enqueue(std::function<void()> task) override;
  // Runs what is queued, then joins every thread.
  void shutdown() override;

  std::size_t threads() const;

 private:
  void start_thread();  // expects mutex_ held
  void work();

  const std::size_t max_threads_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> tasks_;
  std::vector<std::thread> threads_;
  std::size_t idle_ = 0;
  bool stopping_ = false;
};

}  // namespace emvlio::server
