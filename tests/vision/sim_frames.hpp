#pragma once
// Simulator frames with their ground truth for the frontend tests: the ci_quad world and walk,
// images rendered at the true camera pose of a time with the scenario's pixel noise (and, on
// request, its faults), and the rendered metric depth.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "estimator/common/measurements.hpp"
#include "estimator/io/config.hpp"
#include "render/mesh_renderer.hpp"
#include "sim/camera_synth.hpp"
#include "sim/scenario.hpp"
#include "sim/simulation.hpp"

namespace emvlio::vision::testing {

inline common::RigParams sim_rig() {
  return io::load_params_file<common::RigParams>(std::string(EMVLIO_SOURCE_DIR) +
                                                 "/config/rigs/sim_default.yaml");
}

struct SimFrame {
  common::CameraImage image;
  render::DepthImage depth;            // metric z, 0 = no surface
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
};

class SimCameras {
 public:
  explicit SimCameras(const std::string& scenario)
      : sim_(sim::load_scenario(scenario), sim_rig()),
        synth_(sim_.world(), sim_.rig().cameras) {
    for (std::size_t i = 0; i < sim_.rig().cameras.size(); ++i)
      degraders_.emplace_back(sim_.scenario().noise.camera_pixel_noise, 1000 + i);
  }
  const sim::Simulation& simulation() const { return sim_; }
  const std::vector<common::CameraParams>& cameras() const { return sim_.rig().cameras; }

  // Camera i at time t (IMU clock), with noise and, when `faults`, the scenario's fault.
  SimFrame frame(std::size_t i, common::Timestamp t, bool faults = false) {
    const common::CameraParams& cam = cameras()[i];
    SimFrame f;
    f.T_world_cam = sim_.state_at(t).T_world_imu * cam.T_imu_cam;
    render::CameraFrame r = synth_.render(i, f.T_world_cam);
    f.image.camera_id = cam.id;
    f.image.stamp = t;
    f.image.width = r.grey.width;
    f.image.height = r.grey.height;
    f.image.pixels = r.grey.pixels;
    const sim::FaultParams* fault = faults ? sim_.fault_at(cam.id, t) : nullptr;
    f.depth = std::move(r.depth);
    if (!degraders_[i].apply(fault, f.image)) f.image.pixels.clear();  // dropped
    return f;
  }

 private:
  sim::Simulation sim_;
  sim::CameraSynthesizer synth_;
  std::vector<sim::CameraDegrader> degraders_;
};

}  // namespace emvlio::vision::testing
