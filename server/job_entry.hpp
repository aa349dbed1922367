#pragma once
// Private to JobManager (job_manager.cpp, job_execution.cpp): the live state of one job.
#include <atomic>
#include <chrono>
#include <deque>

#include "server/job_manager.hpp"

namespace emvlio::server {

struct JobManager::Entry {
  JobInfo info;
  SnapshotPtr snapshot;
  std::atomic<bool> cancel{false};
  bool interrupted_by_shutdown = false;  // canceled by shutdown(): ends interrupted
  std::deque<JobEvent> events;
  std::uint64_t next_event_id = 1;
  std::chrono::steady_clock::time_point started;
  std::chrono::steady_clock::time_point last_persist;
  std::map<std::string, VersionedCameraFrame> camera_frames;  // by camera id
};

inline std::int64_t unix_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace emvlio::server
