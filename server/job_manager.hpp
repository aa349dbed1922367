#pragma once
// The job queue and its workers: a bounded FIFO of submitted jobs, `max_concurrent_jobs`
// worker threads that hand each job to the JobRunner, the newest snapshot of every job, a
// per-job event history for SSE (with ids for Last-Event-ID resume), and persistence of every
// state change to the JobStore plus a directory per job under <data_dir>/jobs/.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "server/job.hpp"
#include "server/job_runner.hpp"
#include "server/job_store.hpp"
#include "server/metrics.hpp"

namespace emvlio::server {

struct JobEvent {
  std::uint64_t id = 0;  // 1, 2, ... per job; the SSE "id:" field
  std::string type;      // state | progress | health | snapshot
  std::string data;      // JSON
};

struct EventBatch {
  bool found = false;
  std::vector<JobEvent> events;  // ids > the one asked for, in order
  bool finished = false;         // the job is terminal and every event was delivered
};

struct JobManagerOptions {
  std::string data_dir;
  int max_concurrent_jobs = 1;
  int max_queued_jobs = 8;
  int max_events_per_job = 2000;
  double snapshot_period_s = 0.5;
  double playback_rate = 0.0;
  std::vector<std::string> dataset_roots;  // handed to each job (JobContext)
  // Writes a completed job's exports from its final snapshot (null: none).
  std::function<void(const odometry::OdometrySnapshot&, const std::string& dir)> write_exports;
};

class JobManager {
 public:
  // Loads the store; jobs it lists as running become interrupted (the previous server stopped
  // during them), queued ones are queued again in their order. Workers start with start().
  JobManager(JobManagerOptions options, JobStore& store, JobRunner& runner, Metrics& metrics);
  ~JobManager();
  JobManager(const JobManager&) = delete;
  JobManager& operator=(const JobManager&) = delete;

  void start();
  // Stops taking jobs, asks running jobs to stop (they end interrupted, their newest
  // snapshot kept), leaves queued ones queued for the next server, joins the workers.
  // Idempotent.
  void shutdown();
  bool stopping() const { return stopping_.load(); }

  // `spec` must be resolved (JobResolver). Throws RequestError(429) when the queue is full and
  // RequestError(503) while shutting down.
  JobInfo submit(JobSpec spec);
  std::optional<JobInfo> get(const std::string& id) const;
  // At most `limit` jobs older than `before` (every job when empty), newest first; `more`
  // says whether older ones remain. Copies only what it returns (the list is paged).
  std::vector<JobInfo> list_page(std::size_t limit, const std::string& before, bool& more) const;
  std::map<std::string, int> counts_by_state() const;

  enum class DeleteOutcome { kNotFound, kCanceled, kCancelRequested, kRemoved };
  // Queued: canceled. Running: cancel requested (ends canceled). Terminal: removed with its
  // directory.
  DeleteOutcome cancel_or_remove(const std::string& id);
  // A new job with the spec of a finished one (interrupted, failed, canceled or completed).
  // A new job with the spec of terminal job `id`, passed through `revalidate` first (the
  // dataset roots or the dataset may have changed since; it throws RequestError to refuse).
  std::optional<JobInfo> resubmit(const std::string& id, const std::function<JobSpec(const JobSpec&)>& revalidate);

  // The newest snapshot (live) or the saved final one, with the job's snapshot version;
  // snapshot null when the job has none yet.
  struct VersionedSnapshot {
    SnapshotPtr snapshot;
    std::uint64_t version = 0;
  };
  VersionedSnapshot snapshot(const std::string& id) const;
  // The newest image of one of a job's cameras (frame null when none came yet). Kept for the
  // running jobs and the kCameraFramesKept most recently finished ones (a few MB each).
  struct VersionedCameraFrame {
    CameraFramePtr frame;
    std::uint64_t version = 0;  // per job and camera, increasing
  };
  VersionedCameraFrame camera_frame(const std::string& id, const std::string& camera_id) const;
  static constexpr std::size_t kCameraFramesKept = 8;
  // Waits up to `timeout` for events after `after_id` (or the job's end, or shutdown).
  EventBatch wait_events(const std::string& id, std::uint64_t after_id,
                         std::chrono::milliseconds timeout) const;
  // Wakes every waiter (used at shutdown by the HTTP layer).
  void wake_all() const { events_cv_.notify_all(); }

  std::string job_dir(const std::string& id) const;

 private:
  struct Entry;
  using EntryPtr = std::shared_ptr<Entry>;

  void worker_loop();
  void run_job(const EntryPtr& entry);
  void finish_job(const EntryPtr& entry, JobState state, const std::string& error);
  void on_publish(const EntryPtr& entry, SnapshotPtr snapshot, double fraction, double sensor_s);
  void on_camera(const EntryPtr& entry, CameraFramePtr frame);
  // Drops the camera frames of finished jobs beyond kCameraFramesKept (expects mutex_ held).
  void forget_old_camera_frames(const std::string& finished_id);
  // The next three expect mutex_ held.
  void push_event(Entry& entry, const std::string& type, const std::string& data);
  void persist(const JobInfo& info);
  EntryPtr find(const std::string& id) const;

  JobManagerOptions options_;
  JobStore& store_;
  JobRunner& runner_;
  Metrics& metrics_;

  mutable std::mutex mutex_;
  mutable std::condition_variable events_cv_;
  std::condition_variable queue_cv_;
  std::map<std::string, EntryPtr> jobs_;
  std::deque<EntryPtr> queue_;
  std::deque<std::string> finished_with_frames_;  // oldest first
  std::vector<std::thread> workers_;
  std::atomic<bool> stopping_{false};
  bool started_ = false;
};

}  // namespace emvlio::server
