// The running half of JobManager: one job on a worker thread, its snapshots and its end.
#include <filesystem>
#include <optional>

#include "estimator/io/atomic_file.hpp"
#include "server/job_entry.hpp"
#include "server/job_json.hpp"
#include "server/job_manager.hpp"
#include "server/snapshot_file.hpp"

namespace emvlio::server {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::vector<std::string> present_artifacts(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& type : artifact_types())
    if (fs::is_regular_file(dir + "/" + type.name)) names.push_back(type.name);
  return names;
}

}  // namespace

void JobManager::run_job(const EntryPtr& entry) {
  JobContext context;
  context.job_id = entry->info.id;
  context.job_dir = job_dir(entry->info.id);
  context.cancel = &entry->cancel;
  context.snapshot_period_s = options_.snapshot_period_s;
  context.playback_rate = options_.playback_rate;
  context.dataset_roots = options_.dataset_roots;
  context.publish = [this, entry](SnapshotPtr s, double fraction, double sensor_s) {
    on_publish(entry, std::move(s), fraction, sensor_s);
  };
  context.observe_stage = [this](const std::string& stage, double s) {
    metrics_.observe_stage(stage, s);
  };
  context.publish_camera = [this, entry](CameraFramePtr frame) { on_camera(entry, std::move(frame)); };
  try {
    JobResult result = runner_.run(entry->info.spec, context);
    bool already_published = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      already_published = result.final_snapshot == entry->snapshot;
    }
    if (result.final_snapshot && !already_published)
      on_publish(entry, result.final_snapshot, 1.0, entry->info.progress.sensor_time_s);
    finish_job(entry, JobState::kCompleted, "");
  } catch (const JobCanceled&) {
    finish_job(entry, entry->interrupted_by_shutdown ? JobState::kInterrupted : JobState::kCanceled,
               entry->interrupted_by_shutdown ? "the server stopped during the job; resubmit it"
                                              : "");
  } catch (const std::exception& e) {
    finish_job(entry, JobState::kFailed, e.what());
  } catch (...) {
    finish_job(entry, JobState::kFailed, "unknown error");
  }
}

void JobManager::on_publish(const EntryPtr& entry, SnapshotPtr snapshot, double fraction,
                            double sensor_s) {
  if (!snapshot) return;
  std::optional<JobInfo> to_persist;
  std::unique_lock<std::mutex> lock(mutex_);
  JobProgress& p = entry->info.progress;
  const std::string old_health = p.health;
  metrics_.add_scans(std::max<std::int64_t>(0, snapshot->scans_processed - p.scans_processed));
  p.fraction = std::clamp(fraction, 0.0, 1.0);
  p.sensor_time_s = sensor_s;
  const double wall = seconds_since(entry->started);
  p.real_time_factor = wall > 0.0 ? sensor_s / wall : 0.0;
  p.scans_processed = snapshot->scans_processed;
  p.health = odometry::health_name(snapshot->health);
  p.loops = static_cast<std::int64_t>(snapshot->loops.size());
  p.stage_timings = snapshot->stage_timings;
  p.cameras = snapshot->cameras;
  p.vio = snapshot->vio;
  // The server's own version: strictly increasing per job, whatever the runner numbers.
  ++p.snapshot_version;
  entry->snapshot = std::move(snapshot);
  push_event(*entry, "progress", progress_event_json(entry->info));
  if (p.health != old_health) push_event(*entry, "health", progress_event_json(entry->info));
  push_event(*entry, "snapshot", snapshot_event_json(entry->info.id, p.snapshot_version));
  if (Clock::now() - entry->last_persist > std::chrono::seconds(2)) {
    entry->last_persist = Clock::now();
    to_persist = entry->info;
  }
  lock.unlock();
  // Progress checkpoints go to SQLite outside the lock, so status requests never wait on a
  // write (only this worker thread persists a running job, so writes stay in order).
  if (to_persist) persist(*to_persist);
}

void JobManager::on_camera(const EntryPtr& entry, CameraFramePtr frame) {
  if (!frame) return;
  std::lock_guard<std::mutex> lock(mutex_);
  VersionedCameraFrame& slot = entry->camera_frames[frame->camera_id];
  slot.frame = std::move(frame);
  ++slot.version;
}

void JobManager::forget_old_camera_frames(const std::string& finished_id) {
  finished_with_frames_.push_back(finished_id);
  while (finished_with_frames_.size() > kCameraFramesKept) {
    if (const EntryPtr old = find(finished_with_frames_.front())) old->camera_frames.clear();
    finished_with_frames_.pop_front();
  }
}

void JobManager::finish_job(const EntryPtr& entry, JobState state, const std::string& error) {
  const std::string dir = job_dir(entry->info.id);
  SnapshotPtr final_snapshot;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    final_snapshot = entry->snapshot;
  }
  std::string message = error;
  try {
    // The checkpoint: whatever the job reached stays viewable after a restart.
    if (final_snapshot) io::write_file_atomically(dir + "/snapshot.bin", encode_snapshot(*final_snapshot));
    if (state == JobState::kCompleted && final_snapshot && options_.write_exports)
      options_.write_exports(*final_snapshot, dir);
    if (state == JobState::kCompleted && !fs::exists(dir + "/stats.json")) {
      JobInfo copy = get(entry->info.id).value_or(entry->info);
      io::write_file_atomically(dir + "/stats.json", stats_to_json(copy, seconds_since(entry->started)));
    }
  } catch (const std::exception& e) {
    if (state == JobState::kCompleted) state = JobState::kFailed;
    message = std::string("saving results failed: ") + e.what();
  }
  std::optional<std::string> evaluation;
  if (fs::is_regular_file(dir + "/evaluation.json")) {
    try {
      evaluation = io::read_file(dir + "/evaluation.json");
    } catch (const std::exception&) {
    }
  }
  JobInfo record;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    entry->info.state = state;
    entry->info.error = message;
    entry->info.finished_unix_ms = unix_ms();
    entry->info.artifacts = present_artifacts(dir);
    entry->info.evaluation_json = evaluation;
    if (state == JobState::kCompleted) entry->info.progress.fraction = 1.0;
    entry->snapshot = final_snapshot;
    if (!entry->camera_frames.empty()) forget_old_camera_frames(entry->info.id);
    push_event(*entry, "state", state_event_json(entry->info));
    record = entry->info;
  }
  // Outside the lock: a store that is locked or failing (seconds of retries) must not stall
  // status requests. This worker is the only writer of a finishing job's record.
  persist(record);
}

}  // namespace emvlio::server
