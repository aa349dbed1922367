#pragma once
// The ikd-Tree's second thread (paper Sec. III-D, "parallel re-building"): it builds a
// balanced copy of a large subtree from a flat copy of its points while the owning thread
// goes on inserting, deleting and searching in the original. The worker never touches the
// live tree: it receives points and free node slots, returns a root and the nodes it used.
// It blocks on a condition variable when idle (no polling) and starts on the first job.
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <thread>

#include "estimator/map/ikd_node.hpp"

namespace emvlio::map::detail {

class RebuildWorker {
 public:
  struct Job {
    PointVector points;         // the subtree's valid points
    std::vector<Node*> slots;   // free nodes of the owner's pool the worker may fill
    float voxel = 0.f;          // planes on voxel faces (build_balanced)
  };
  struct Result {
    Node* root = nullptr;
    NodePool pool;              // the slots (used or not) and any chunk the worker added
    std::int64_t build_ns = 0;  // worker CPU time spent on this job
  };

  RebuildWorker() = default;
  ~RebuildWorker();
  RebuildWorker(const RebuildWorker&) = delete;
  RebuildWorker& operator=(const RebuildWorker&) = delete;

  // Precondition: no job in flight (busy() is false).
  void submit(Job job);
  bool busy() const { return in_flight_; }
  // True when the job in flight has finished (never blocks).
  bool ready();
  // Waits for the job in flight and returns its result.
  Result take();

 private:
  void run();

  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<Job> job_;        // guarded by mutex_
  std::optional<Result> result_;  // guarded by mutex_
  bool stop_ = false;             // guarded by mutex_
  bool in_flight_ = false;        // owner thread only
  std::thread thread_;
};

}  // namespace emvlio::map::detail
