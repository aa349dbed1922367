#pragma once
// The seam between the server and whatever estimates: a JobRunner runs one job to the end on
// the calling (job worker) thread, polls the cancel token, publishes immutable snapshots and
// writes its artifacts into the job directory (atomically, io::write_file_atomically).
// The server's shipped runner is EstimatorJobRunner (estimator_job_runner.hpp); tests use
// small fakes.
#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimator/odometry/odometry_snapshot.hpp"
#include "server/camera_frame.hpp"
#include "server/job.hpp"
#include "server/request_error.hpp"

namespace emvlio::server {

using SnapshotPtr = std::shared_ptr<const odometry::OdometrySnapshot>;

// Thrown by a runner that stopped because the cancel token was set.
class JobCanceled : public std::runtime_error {
 public:
  JobCanceled() : std::runtime_error("canceled") {}
};

struct JobContext {
  std::string job_id;
  std::string job_dir;  // exists; every artifact goes here and only here
  const std::atomic<bool>* cancel = nullptr;
  // Publish at most this often [s of wall time]; the final snapshot is returned instead.
  double snapshot_period_s = 0.5;
  // Sensor-time playback speed (1 = real time, 0 = as fast as possible): a runner paces its
  // input to it so a live job is watchable.
  double playback_rate = 0.0;
  // Every file a job reads must be inside these (io::check_dataset_confined).
  std::vector<std::string> dataset_roots;
  // Publishes the newest snapshot, the fraction (0..1) of the input processed so far and
  // the sensor time processed [s].
  std::function<void(SnapshotPtr, double fraction, double sensor_time_s)> publish;
  // One observation of a stage's wall time [s] (feeds the /metrics histograms).
  std::function<void(const std::string& stage, double seconds)> observe_stage;
  // A camera's newest image with its features (the status page's panels), captured like the
  // snapshots at most every snapshot_period_s (of sensor and of wall time); may be empty.
  std::function<void(CameraFramePtr)> publish_camera;

  bool canceled() const { return cancel != nullptr && cancel->load(); }
  void throw_if_canceled() const {
    if (canceled()) throw JobCanceled();
  }
};

struct JobResult {
  SnapshotPtr final_snapshot;   // rendered for the completed job's snapshot.png
};

class JobRunner {
 public:
  virtual ~JobRunner() = default;
  // Runs the job; throws JobCanceled when canceled, any other exception to fail the job.
  virtual JobResult run(const JobSpec& spec, const JobContext& context) = 0;
  // Checks a resolved spec before it is queued (scenario known, config overrides valid, camera
  // ids in the rig); throws RequestError(400, field, ...). Called on an HTTP thread.
  virtual void validate(const JobSpec& spec) const {}
  // Scenario names a job may ask for (the status page's picker).
  virtual std::vector<std::string> scenarios() const { return {}; }
};

}  // namespace emvlio::server
