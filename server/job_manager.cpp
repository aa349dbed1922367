#include "server/job_manager.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

#include "estimator/io/atomic_file.hpp"
#include "server/job_entry.hpp"
#include "server/job_json.hpp"
#include "server/snapshot_file.hpp"

namespace emvlio::server {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

JobManager::JobManager(JobManagerOptions options, JobStore& store, JobRunner& runner,
                       Metrics& metrics)
    : options_(std::move(options)), store_(store), runner_(runner), metrics_(metrics) {
  fs::create_directories(options_.data_dir + "/jobs");
  for (JobInfo& info : store_.load_all()) {
    auto entry = std::make_shared<Entry>();
    if (info.state == JobState::kRunning) {
      info.state = JobState::kInterrupted;
      info.error = "the server stopped before the job finished; resubmit it";
      info.finished_unix_ms = unix_ms();
      store_.put(info);
    }
    entry->info = std::move(info);
    push_event(*entry, "state", state_event_json(entry->info));
    jobs_[entry->info.id] = entry;
  }
  // Jobs that were waiting wait again, oldest first (ids sort by age), whatever the queue cap.
  for (const auto& [id, entry] : jobs_)
    if (entry->info.state == JobState::kQueued) queue_.push_back(entry);
}

JobManager::~JobManager() { shutdown(); }

void JobManager::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (started_) return;
  started_ = true;
  for (int i = 0; i < options_.max_concurrent_jobs; ++i)
    workers_.emplace_back([this] { worker_loop(); });
}

void JobManager::shutdown() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_.exchange(true) && workers_.empty()) return;
    for (auto& [id, entry] : jobs_) {
      if (entry->info.state == JobState::kRunning) {
        entry->interrupted_by_shutdown = true;
        entry->cancel = true;
      }
    }
    // Queued jobs stay queued in the store: the next server runs them.
    queue_.clear();
  }
  queue_cv_.notify_all();
  for (auto& t : workers_) t.join();
  workers_.clear();
  events_cv_.notify_all();
}

std::string JobManager::job_dir(const std::string& id) const {
  return options_.data_dir + "/jobs/" + id;
}

JobInfo JobManager::submit(JobSpec spec) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_) throw RequestError(503, "", "the server is shutting down");
  if (static_cast<int>(queue_.size()) >= options_.max_queued_jobs)
    throw RequestError(429, "", "the job queue is full (" +
                                    std::to_string(options_.max_queued_jobs) + " waiting)");
  auto entry = std::make_shared<Entry>();
  entry->info.id = make_job_id(store_.next_sequence());
  entry->info.spec = std::move(spec);
  entry->info.created_unix_ms = unix_ms();
  fs::create_directories(job_dir(entry->info.id));
  persist(entry->info);
  push_event(*entry, "state", state_event_json(entry->info));
  jobs_[entry->info.id] = entry;
  queue_.push_back(entry);
  queue_cv_.notify_one();
  return entry->info;
}

JobManager::EntryPtr JobManager::find(const std::string& id) const {
  const auto it = jobs_.find(id);
  return it == jobs_.end() ? nullptr : it->second;
}

std::optional<JobInfo> JobManager::get(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto entry = find(id);
  if (!entry) return std::nullopt;
  return entry->info;
}

std::vector<JobInfo> JobManager::list_page(std::size_t limit, const std::string& before, bool& more) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<JobInfo> out;
  auto it = before.empty() ? jobs_.end() : jobs_.lower_bound(before);  // ids sort by age
  while (it != jobs_.begin() && out.size() < limit) out.push_back((--it)->second->info);
  more = it != jobs_.begin();
  return out;
}

std::map<std::string, int> JobManager::counts_by_state() const {
  std::map<std::string, int> counts;
  for (auto s : {JobState::kQueued, JobState::kRunning, JobState::kCompleted, JobState::kFailed,
                 JobState::kCanceled, JobState::kInterrupted})
    counts[job_state_name(s)] = 0;
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [id, entry] : jobs_) ++counts[job_state_name(entry->info.state)];
  return counts;
}

JobManager::DeleteOutcome JobManager::cancel_or_remove(const std::string& id) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto entry = find(id);
  if (!entry) return DeleteOutcome::kNotFound;
  switch (entry->info.state) {
    case JobState::kQueued:
      queue_.erase(std::remove(queue_.begin(), queue_.end(), entry), queue_.end());
      entry->info.state = JobState::kCanceled;
      entry->info.finished_unix_ms = unix_ms();
      persist(entry->info);
      push_event(*entry, "state", state_event_json(entry->info));
      return DeleteOutcome::kCanceled;
    case JobState::kRunning:
      entry->cancel = true;
      return DeleteOutcome::kCancelRequested;
    default:
      break;
  }
  jobs_.erase(id);
  store_.remove(id);
  lock.unlock();
  events_cv_.notify_all();
  std::error_code ec;
  fs::remove_all(job_dir(id), ec);  // id is validated: this stays inside the data dir
  return DeleteOutcome::kRemoved;
}

std::optional<JobInfo> JobManager::resubmit(const std::string& id,
                                            const std::function<JobSpec(const JobSpec&)>& revalidate) {
  const auto info = get(id);
  if (!info) return std::nullopt;
  if (!is_terminal(info->state))
    throw RequestError(409, "", "job " + id + " is " + job_state_name(info->state));
  return submit(revalidate(info->spec));
}

JobManager::VersionedCameraFrame JobManager::camera_frame(const std::string& id, const std::string& camera_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const EntryPtr entry = find(id);
  if (!entry) return {};
  const auto it = entry->camera_frames.find(camera_id);
  return it == entry->camera_frames.end() ? VersionedCameraFrame{} : it->second;
}

JobManager::VersionedSnapshot JobManager::snapshot(const std::string& id) const {
  EntryPtr entry;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    entry = find(id);
    if (!entry) return {};
    if (entry->snapshot || !is_terminal(entry->info.state))
      return {entry->snapshot, entry->info.progress.snapshot_version};
  }
  // A finished job after a restart: its saved final snapshot, read outside the lock.
  const std::string path = job_dir(id) + "/snapshot.bin";
  if (!fs::is_regular_file(path)) return {};
  auto loaded = std::make_shared<const odometry::OdometrySnapshot>(
      decode_snapshot(io::read_file(path), path));
  std::lock_guard<std::mutex> lock(mutex_);
  if (!entry->snapshot) entry->snapshot = loaded;
  return {entry->snapshot, entry->info.progress.snapshot_version};
}

EventBatch JobManager::wait_events(const std::string& id, std::uint64_t after_id,
                                   std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  EventBatch batch;
  EntryPtr entry = find(id);
  if (!entry) return batch;
  batch.found = true;
  const auto ready = [&] {
    return stopping_ || entry->next_event_id - 1 > after_id || is_terminal(entry->info.state) ||
           !find(id);
  };
  events_cv_.wait_for(lock, timeout, ready);
  for (const auto& e : entry->events)
    if (e.id > after_id) batch.events.push_back(e);
  batch.finished = is_terminal(entry->info.state) || !find(id);
  return batch;
}

void JobManager::push_event(Entry& entry, const std::string& type, const std::string& data) {
  entry.events.push_back({entry.next_event_id++, type, data});
  while (static_cast<int>(entry.events.size()) > options_.max_events_per_job) entry.events.pop_front();
  events_cv_.notify_all();
}

// A failed write (SQLite busy past its timeout, disk full, I/O error) is retried, then counted
// and given up: the job's record in memory stays right and is served; only the copy that
// survives a restart lags. Never an exception into a worker thread (issue #15, finding 3).
void JobManager::persist(const JobInfo& info) {
  for (int attempt = 0;; ++attempt) {
    try {
      store_.put(info);
      return;
    } catch (const std::exception&) {
      if (attempt == 2) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100 << attempt));
    }
  }
  metrics_.count_store_error();
}

void JobManager::worker_loop() {
  for (;;) {
    EntryPtr entry;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      queue_cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      entry = queue_.front();
      queue_.pop_front();
      entry->info.state = JobState::kRunning;
      entry->info.started_unix_ms = unix_ms();
      entry->started = Clock::now();
      entry->last_persist = entry->started;
      persist(entry->info);
      push_event(*entry, "state", state_event_json(entry->info));
    }
    run_job(entry);
  }
}

}  // namespace emvlio::server
