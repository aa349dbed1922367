#include "server/job.hpp"

#include <cstdio>
#include <stdexcept>

namespace emvlio::server {

namespace {
struct StateName {
  JobState state;
  const char* name;
};
constexpr StateName kStateNames[] = {
    {JobState::kQueued, "queued"},       {JobState::kRunning, "running"},
    {JobState::kCompleted, "completed"}, {JobState::kFailed, "failed"},
    {JobState::kCanceled, "canceled"},   {JobState::kInterrupted, "interrupted"}};
}  // namespace

const char* job_state_name(JobState s) {
  for (const auto& n : kStateNames)
    if (n.state == s) return n.name;
  return "?";
}

JobState job_state_from_name(const std::string& name) {
  for (const auto& n : kStateNames)
    if (name == n.name) return n.state;
  throw std::invalid_argument("unknown job state '" + name + "'");
}

bool is_terminal(JobState s) { return s != JobState::kQueued && s != JobState::kRunning; }

const char* input_kind_name(InputKind k) {
  switch (k) {
    case InputKind::kScenario: return "scenario";
    case InputKind::kFolder: return "folder";
    case InputKind::kBag: return "bag";
    case InputKind::kAsl: return "asl";
  }
  return "?";
}

bool is_valid_job_id(const std::string& id) {
  if (id.size() != 9 || id[0] != 'j') return false;
  for (std::size_t i = 1; i < id.size(); ++i)
    if (id[i] < '0' || id[i] > '9') return false;
  return true;
}

std::string make_job_id(std::int64_t sequence) {
  if (sequence < 0 || sequence > 99999999) throw std::out_of_range("job sequence exhausted");
  char buf[16];
  std::snprintf(buf, sizeof buf, "j%08lld", static_cast<long long>(sequence));
  return buf;
}

const std::vector<ArtifactType>& artifact_types() {
  static const std::vector<ArtifactType> types = {
      {"trajectory.tum", "text/plain; charset=utf-8"},
      {"trajectory.kitti", "text/plain; charset=utf-8"},
      {"map.pcd", "application/octet-stream"},
      {"map.ply", "application/octet-stream"},
      {"map.glb", "model/gltf-binary"},
      {"map.obj", "model/obj"},
      {"map.mtl", "text/plain; charset=utf-8"},
      {"stats.json", "application/json"},
      {"scans.jsonl", "application/x-ndjson"},
      {"evaluation.json", "application/json"},
      {"config.yaml", "application/yaml"},
      {"rig.yaml", "application/yaml"},
      {"groundtruth.tum", "text/plain; charset=utf-8"},
  };
  return types;
}

const ArtifactType* find_artifact_type(const std::string& name) {
  for (const auto& t : artifact_types())
    if (name == t.name) return &t;
  return nullptr;
}

}  // namespace emvlio::server
