#include "sim/simulation.hpp"

#include <sstream>
#include <stdexcept>

namespace emvlio::sim {
namespace {

bool is_camera_fault(FaultKind k) {
  return k == FaultKind::kSaturated || k == FaultKind::kBlack || k == FaultKind::kFrozen ||
         k == FaultKind::kDropped;
}

// Checks every fault against the rig and returns them with camera faults naming the camera's
// id (a scenario may name a camera by its role: front, left, right).
std::vector<FaultParams> resolve_faults(const ScenarioParams& s, const common::RigParams& rig) {
  std::vector<FaultParams> out = s.faults;
  for (std::size_t i = 0; i < out.size(); ++i) {
    FaultParams& f = out[i];
    const std::string where = "scenario " + s.name + ": faults[" + std::to_string(i) + "]: ";
    const std::string kind(common::choice_name(kFaultKindNames, f.kind));
    if (f.sensor == "lidar") {
      if (f.kind != FaultKind::kDroppedScans) throw std::invalid_argument(where + "lidar faults are dropped_scans, not " + kind);
    } else if (f.sensor == "imu") {
      if (f.kind != FaultKind::kGap) throw std::invalid_argument(where + "imu faults are gap, not " + kind);
    } else if (rig.camera_index_by_id_or_role(f.sensor) < 0) {
      throw std::invalid_argument(where + "sensor '" + f.sensor +
                                  "' is neither lidar, imu nor a camera id or role of rig " + rig.name);
    } else if (!is_camera_fault(f.kind)) {
      throw std::invalid_argument(where + "camera faults are saturated, black, frozen or dropped, not " + kind);
    } else {
      f.sensor = rig.cameras[static_cast<std::size_t>(rig.camera_index_by_id_or_role(f.sensor))].id;
    }
  }
  return out;
}

}  // namespace

Simulation::Simulation(ScenarioParams scenario, common::RigParams rig)
    : scenario_(std::move(scenario)), rig_(std::move(rig)) {
  faults_ = resolve_faults(scenario_, rig_);
  world_ = build_world(scenario_.world);
  trajectory_ = Trajectory::generate(scenario_.trajectory, scenario_.duration_s);
  caster_ = std::make_unique<RayCaster>(world_);
}

Simulation::~Simulation() = default;

TrajectoryState Simulation::state_at(common::Timestamp t) const {
  return trajectory_.state(common::to_seconds(t));
}

std::vector<common::StampedPose> Simulation::ground_truth(double rate_hz) const {
  return sample_poses(trajectory_, rate_hz);
}

const FaultParams* Simulation::fault_at(const std::string& sensor, common::Timestamp t) const {
  const double ts = common::to_seconds(t);
  for (const auto& f : faults_)
    if (f.sensor == sensor && f.active(ts)) return &f;
  return nullptr;
}

std::vector<common::CameraParams> select_cameras(const common::RigParams& rig,
                                                 const std::string& selection) {
  if (selection == "all") return rig.cameras;
  std::vector<common::CameraParams> out;
  if (selection == "none" || selection.empty()) return out;
  std::stringstream ss(selection);
  std::string id;
  std::vector<bool> chosen(rig.cameras.size(), false);
  while (std::getline(ss, id, ',')) {
    const int i = rig.camera_index_by_id_or_role(id);
    if (i < 0) throw std::invalid_argument("camera '" + id + "' is neither a camera id nor a role in rig " + rig.name);
    chosen[static_cast<std::size_t>(i)] = true;
  }
  for (std::size_t i = 0; i < rig.cameras.size(); ++i)
    if (chosen[i]) out.push_back(rig.cameras[i]);
  return out;
}

}  // namespace emvlio::sim
