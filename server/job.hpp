#pragma once
// A job: what was asked for (JobSpec, validated and resolved at submission) and where it
// stands (JobInfo). Plain values, copied freely; the JobManager owns the live ones.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "estimator/odometry/odometry_snapshot.hpp"

namespace emvlio::server {

enum class JobState { kQueued, kRunning, kCompleted, kFailed, kCanceled, kInterrupted };

const char* job_state_name(JobState s);
// Throws std::invalid_argument for an unknown name.
JobState job_state_from_name(const std::string& name);
bool is_terminal(JobState s);  // completed, failed, canceled, interrupted

enum class InputKind { kScenario, kFolder, kBag, kAsl };
const char* input_kind_name(InputKind k);

struct JobSpec {
  std::string name;
  InputKind input_kind = InputKind::kScenario;
  // Scenario: its name (resolved to a file under the config dir's scenarios/ by the runner);
  // folder/bag: the canonical absolute path inside a dataset root.
  std::string input;
  // Rig name (config/rigs/<rig>.yaml); empty: the input's own rig (a folder's rig.yaml), else
  // sim_default, as `emvlio run` chooses.
  std::string rig;
  std::vector<std::string> overrides;    // "key.path=value", exactly as --set
  std::vector<std::string> scenario_overrides;  // "key=value" as --scenario-set (scenarios only)
  std::string cameras = "all";           // all | none | id,id,...
};

// Per-stage timing as the estimator reports it, plus the camera lights.
struct JobProgress {
  double fraction = 0.0;              // 0..1 of the input's time span
  double sensor_time_s = 0.0;         // sensor time processed
  double real_time_factor = 0.0;      // sensor time / wall time
  std::int64_t scans_processed = 0;
  std::string health = "initializing";
  std::int64_t loops = 0;  // accepted loop closures (lio.loop_closure)
  std::map<std::string, odometry::StageTiming> stage_timings;
  std::vector<odometry::CameraHealth> cameras;
  odometry::VioStatus vio;
  std::uint64_t snapshot_version = 0;
};

struct JobInfo {
  std::string id;
  JobSpec spec;
  JobState state = JobState::kQueued;
  std::string error;                  // why it failed / was interrupted
  std::int64_t created_unix_ms = 0;
  std::int64_t started_unix_ms = 0;
  std::int64_t finished_unix_ms = 0;
  JobProgress progress;
  std::optional<std::string> evaluation_json;  // evaluation.json text when ground truth exists
  std::vector<std::string> artifacts;          // file names present in the job directory
};

// Job ids are "j" + 8 digits; anything else is rejected before touching the store or disk.
bool is_valid_job_id(const std::string& id);
std::string make_job_id(std::int64_t sequence);

// The downloadable files of a job and their content types (exports route).
struct ArtifactType {
  const char* name;
  const char* content_type;
};
const std::vector<ArtifactType>& artifact_types();
// nullptr when `name` is not a downloadable artifact.
const ArtifactType* find_artifact_type(const std::string& name);

}  // namespace emvlio::server
