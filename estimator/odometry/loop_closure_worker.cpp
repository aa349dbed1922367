#include "estimator/odometry/loop_closure_worker.hpp"

#include <optional>
#include <utility>

#include "estimator/odometry/stage_stats.hpp"

namespace emvlio::odometry {

std::vector<LoopEdge> accepted_loop_edges(const LoopClosure& lc) {
  std::vector<LoopEdge> out;
  for (const LoopRecord& l : lc.loops())
    if (l.accepted)
      out.push_back({lc.odometry_pose(static_cast<std::size_t>(l.from)).translation(),
                     lc.odometry_pose(static_cast<std::size_t>(l.to)).translation()});
  return out;
}

LoopClosureWorker::LoopClosureWorker(std::unique_ptr<LoopClosure> loop_closure)
    : loop_closure_(std::move(loop_closure)), thread_([this] { run(); }) {}

LoopClosureWorker::~LoopClosureWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_cv_.notify_all();
  thread_.join();
}

void LoopClosureWorker::submit(common::Timestamp stamp, const Eigen::Isometry3d& T_world_imu, common::PointVector edges,
                               common::PointVector planar) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back({stamp, T_world_imu, std::move(edges), std::move(planar)});
  }
  work_cv_.notify_one();
}

// Once idle, the loops still waiting for a solve are solved here, on the caller's thread: the
// worker sleeps and only the caller submits, so nothing else touches the loop closure.
const LoopClosure& LoopClosureWorker::drained() const {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_cv_.wait(lock, [this] { return (queue_.empty() && !busy_) || error_; });
  if (error_) std::rethrow_exception(error_);
  const ThreadCpuStopwatch cpu;
  if (loop_closure_->solve_pending()) accepted_ = accepted_loop_edges(*loop_closure_);
  cpu_ms_ += cpu.ms();
  return *loop_closure_;
}

double LoopClosureWorker::cpu_ms() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return cpu_ms_;
}

std::size_t LoopClosureWorker::backlog() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return queue_.size() + (busy_ ? 1 : 0);
}

std::vector<LoopEdge> LoopClosureWorker::accepted_loops() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return accepted_;
}

void LoopClosureWorker::run() {
  for (;;) {
    Item item;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_ || error_) return;
      item = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
    }
    const ThreadCpuStopwatch cpu;
    std::exception_ptr error;
    std::optional<std::vector<LoopEdge>> accepted;
    try {
      // A new loop re-solves the graph, which may reject an older one: list them all again.
      if (!loop_closure_->add_keyframe(item.stamp, item.T_world_imu, item.edges, item.planar).empty())
        accepted = accepted_loop_edges(*loop_closure_);
    } catch (...) {
      error = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (accepted) accepted_ = std::move(*accepted);
      cpu_ms_ += cpu.ms();
      busy_ = false;
      if (error) error_ = error;
    }
    idle_cv_.notify_all();
  }
}

}  // namespace emvlio::odometry
