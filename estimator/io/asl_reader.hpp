#pragma once
// The ASL dataset layout (EuRoC MAV, TUM-VI and many lab recordings; issue #21):
//
//   mav0/imu0/data.csv     stamp_ns, w_RS_S_x/y/z [rad/s], a_RS_S_x/y/z [m/s^2]; sensor.yaml
//   mav0/cam<N>/data.csv   stamp_ns, file name of an image in cam<N>/data/; sensor.yaml
//   mav0/state_groundtruth_estimate0/data.csv (or mocap0/data.csv)
//                          stamp_ns, p_RS_R_x/y/z [m], q_RS_w/x/y/z, then optional columns
//
// Each sensor.yaml (OpenCV's "%YAML:1.0" dialect) gives T_BS, the sensor frame S in the body
// frame B; our T_imu_cam = T_BS(imu)^-1 * T_BS(cam). Ground truth is the pose of its own sensor
// frame in the world R, so T_imu_groundtruth = T_BS(imu)^-1 * T_BS(ground truth). A path may
// name the mav0 folder or the folder holding it. The rig has no LiDAR (lidar.present false).
#include <memory>
#include <optional>
#include <string>

#include "estimator/common/nav_state.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/io/sequence_source.hpp"

namespace emvlio::io {

// The mav0 folder of an ASL dataset at `path` (path itself or path/mav0: a folder with
// imu0/data.csv), or nullopt when `path` is not one.
std::optional<std::string> asl_mav_dir(const std::string& path);

// The rig described by the dataset's sensor.yaml files: the IMU (imu0) and every camera
// cam0, cam1, ... (ids and folder names alike), in number order. Throws std::runtime_error
// naming the file and key on anything missing or unsupported.
common::RigParams read_asl_rig(const std::string& path);

// IMU and the rig's cameras (by id: cam<N>), merged in (stamp, stream rank) order. Throws
// std::runtime_error naming the file and line on malformed or non-increasing lines, missing
// or undecodable images, images of another size than the rig's.
std::unique_ptr<SequenceSource> open_asl(const std::string& path, const common::RigParams& rig);

// The dataset's ground-truth csv (state_groundtruth_estimate0, else mocap0), or "" for none.
std::string asl_groundtruth_path(const std::string& path);
// Its poses (p_RS_R, q_RS with w first), in the ground truth's own frame; at least the eight
// pose columns a line (further columns, e.g. velocity and biases, ignored).
common::Trajectory read_asl_groundtruth(const std::string& csv);

}  // namespace emvlio::io
