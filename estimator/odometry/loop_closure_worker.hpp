#pragma once
// Loop closure off the odometry's critical path (issue #17, deliver 3): the LIO hands each
// keyframe over (a copy of its features) and goes on; one thread of its own runs
// LoopClosure::add_keyframe on the keyframes in the order they came. Its results depend on
// that order only, never on thread timing: they are read after drained(), which waits until
// every keyframe handed over is done, so a run gives the same loops and trajectory_optimized
// whatever the machine's load. An exception in the thread is rethrown by drained().
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "estimator/odometry/loop_closure.hpp"
#include "estimator/odometry/odometry_snapshot.hpp"

namespace emvlio::odometry {

// The accepted loops of lc as snapshots draw them.
std::vector<LoopEdge> accepted_loop_edges(const LoopClosure& lc);

class LoopClosureWorker {
 public:
  explicit LoopClosureWorker(std::unique_ptr<LoopClosure> loop_closure);
  ~LoopClosureWorker();  // stops after the keyframe in hand (the rest are dropped) and joins
  LoopClosureWorker(const LoopClosureWorker&) = delete;
  LoopClosureWorker& operator=(const LoopClosureWorker&) = delete;

  void submit(common::Timestamp stamp, const Eigen::Isometry3d& T_world_imu, common::PointVector edges,
              common::PointVector planar);
  // Waits until every submitted keyframe is done, then solves the loops still waiting for a
  // solve (LoopClosure::solve_pending).
  const LoopClosure& drained() const;
  // CPU time [ms] of the worker thread so far.
  double cpu_ms() const;
  // Keyframes submitted and not yet done (the one in work included).
  std::size_t backlog() const;
  // The loops accepted so far, without waiting (snapshots while the run goes on).
  std::vector<LoopEdge> accepted_loops() const;

 private:
  struct Item {
    common::Timestamp stamp = 0;
    Eigen::Isometry3d T_world_imu = Eigen::Isometry3d::Identity();
    common::PointVector edges, planar;
  };
  void run();

  std::unique_ptr<LoopClosure> loop_closure_;
  mutable std::mutex mutex_;
  std::condition_variable work_cv_;
  mutable std::condition_variable idle_cv_;
  std::deque<Item> queue_;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  mutable double cpu_ms_ = 0.0;  // drained() adds the final solve's
  mutable std::vector<LoopEdge> accepted_;
  std::thread thread_;  // last: started once the rest exists
};

}  // namespace emvlio::odometry
