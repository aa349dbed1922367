#pragma once
// The rig whose topics are the fuzz bags' (/imu, /points, one 8x6 camera on
// /cam0/compressed): the simulator rig with those topics, so a reader gets as far into each
// fuzz input as it can.
#include <string>

#include "estimator/common/rig.hpp"
#include "estimator/io/config.hpp"

namespace emvlio::testing {

inline common::RigParams fuzz_bag_rig() {
  auto rig = io::load_params_file<common::RigParams>(std::string(EMVLIO_SOURCE_DIR) +
                                                     "/config/rigs/sim_default.yaml");
  rig.name = "fuzz";
  rig.imu.topic = "/imu";
  rig.lidar.topic = "/points";
  rig.cameras.resize(1);
  rig.cameras[0].id = "cam0";
  rig.cameras[0].topic = "/cam0/compressed";
  rig.cameras[0].width = 8;
  rig.cameras[0].height = 6;
  rig.cameras[0].intrinsics = Eigen::Vector4d(4.0, 4.0, 4.0, 3.0);
  return rig;
}

}  // namespace emvlio::testing
