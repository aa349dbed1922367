#pragma once
// Opening what a run reads, the same way for `emvlio run`, server jobs and the tests: a
// simulator scenario, a sequence folder or a ROS1 bag, the camera subset, and the ground truth
// (moved from its own frame to the IMU frame with the rig's T_imu_groundtruth).
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "estimator/common/nav_state.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/io/config.hpp"
#include "estimator/io/sequence_source.hpp"
#include "runner/run_config.hpp"

namespace emvlio::runner {

enum class InputKind { kScenario, kFolder, kBag, kAsl };

struct InputSpec {
  InputKind kind = InputKind::kScenario;
  std::string input;            // scenario name or YAML; folder; bag; ASL dataset (mav0 or its parent)
  std::string cameras = "all";  // all | none | id,id,... (ids of the rig)
  // A TUM file in the rig's ground-truth frame; empty: the input's own (scenario truth,
  // a folder's groundtruth.tum, <name>.groundtruth.tum next to a bag).
  std::string groundtruth;
  std::vector<io::ConfigOverride> scenario_overrides;  // scenario keys (duration_s=30, ...)
  std::string scenarios_dir;    // where scenario names are looked up; empty: the shipped ones
  bool prefetch_lidar = true;   // the simulator casts LiDAR scans ahead on a worker thread
};

struct OpenedInput {
  std::unique_ptr<io::SequenceSource> source;  // its rig() holds the selected cameras only
  common::Trajectory ground_truth;             // IMU frame; empty when unknown
  std::string description;
  // [start, end] of the data when known up front (progress), else {0, 0}.
  std::pair<common::Timestamp, common::Timestamp> span{0, 0};
};

// The kind of a recorded input path: a bag by its ".bag" extension, an ASL dataset by its
// imu0/data.csv (in the path or its mav0/), else a sequence folder.
InputKind recorded_input_kind(const std::string& path);

// The rig a run uses unless one is given: a folder's own rig.yaml, else the simulator rig
// (config_dir/rigs/sim_default.yaml).
std::string default_rig_path(const InputSpec& spec, const std::string& config_dir);

// The run's configuration: the rig from `rig_path`, or when that is empty the input's own (an
// ASL dataset's sensor.yaml files, a folder's rig.yaml, else the simulator rig).
RunConfig load_input_run_config(const InputSpec& spec, const std::string& estimator_path,
                                const std::string& rig_path, const std::string& config_dir,
                                const std::vector<std::string>& set_overrides);

// The rig with only the selected cameras (rig order); std::invalid_argument on an unknown id.
common::RigParams with_cameras(const common::RigParams& rig, const std::string& selection);

// Opens the input with config.rig (cameras narrowed to the selection, so a bag or folder
// need not hold the streams of unselected cameras). Throws on an unreadable input.
OpenedInput open_input(const InputSpec& spec, const RunConfig& config);

}  // namespace emvlio::runner
