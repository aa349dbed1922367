#pragma once
// A scenario made concrete for one rig: the world, the trajectory and the ray caster, built
// once and shared (read-only) by sources, tests and evaluation. Ground truth is the IMU frame.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "estimator/common/nav_state.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/io/sequence_source.hpp"
#include "sim/ray_caster.hpp"
#include "sim/scenario_params.hpp"
#include "sim/trajectory.hpp"
#include "sim/world.hpp"

namespace emvlio::sim {

class Simulation {
 public:
  // Throws std::invalid_argument on faults naming unknown sensors or kinds that do not fit
  // the sensor, and on trajectories that cannot meet their bounds.
  Simulation(ScenarioParams scenario, common::RigParams rig);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const ScenarioParams& scenario() const { return scenario_; }
  const common::RigParams& rig() const { return rig_; }
  const World& world() const { return world_; }
  const Trajectory& trajectory() const { return trajectory_; }
  const RayCaster& caster() const { return *caster_; }
  common::Timestamp end_time() const { return common::from_seconds(scenario_.duration_s); }

  // Exact IMU-frame pose, velocity, acceleration and angular velocity at t.
  TrajectoryState state_at(common::Timestamp t) const;
  // IMU-frame poses every 1/rate_hz over the whole scenario (groundtruth.tum).
  std::vector<common::StampedPose> ground_truth(double rate_hz = 200.0) const;
  // The fault active on `sensor` (camera id, "lidar", "imu") at t, or nullptr.
  const FaultParams* fault_at(const std::string& sensor, common::Timestamp t) const;

 private:
  ScenarioParams scenario_;
  common::RigParams rig_;
  World world_;
  Trajectory trajectory_;
  std::unique_ptr<RayCaster> caster_;
  std::vector<FaultParams> faults_;  // scenario_.faults, camera faults by camera id
};

struct SimOptions {
  std::string cameras = "all";          // all | none | id,id,...
  std::optional<std::uint64_t> seed;    // default: the scenario's seed
  // Cast LiDAR scans ahead on a worker thread (started by the first scan), overlapping the
  // cameras. The stream is the same either way (SimSource.LidarPrefetch* tests).
  bool prefetch_lidar = true;
};

// The rig cameras a selection names (in rig order); throws std::invalid_argument on an
// unknown id.
std::vector<common::CameraParams> select_cameras(const common::RigParams& rig,
                                                 const std::string& selection);

// A time-ordered in-process stream of the scenario: IMU samples, LiDAR scans (by scan start)
// and camera images (ties: IMU, LiDAR, cameras in rig order). Its rig() holds the selected
// cameras only. Without cameras no GL context is ever created; with cameras the renderer is
// created by the first next() call and lives on that thread.
std::unique_ptr<io::SequenceSource> make_sim_source(const ScenarioParams& scenario,
                                                    const common::RigParams& rig,
                                                    const SimOptions& options = {});
std::unique_ptr<io::SequenceSource> make_sim_source(std::shared_ptr<const Simulation> simulation,
                                                    const SimOptions& options = {});

}  // namespace emvlio::sim
