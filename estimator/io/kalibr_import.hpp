#pragma once
// Kalibr's camera-IMU calibration (camchain-imucam.yaml) as rig cameras. Kalibr's T_cam_imu
// maps IMU points into the camera, the inverse of our T_imu_cam; its timeshift_cam_imu is our
// time_offset_s (t_imu = t_cam + shift). cam_overlaps has no place in the rig and is ignored.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "estimator/common/rig.hpp"

namespace emvlio::io {

// Cameras cam0, cam1, ... in order. Throws std::runtime_error naming the file, the camera and
// the key on anything missing or unsupported (camera_model other than pinhole, distortion
// models other than radtan / equidistant, a T_cam_imu whose rotation is not orthonormal).
// A 4x4 matrix from a calibration file as a rigid transform: its rotation orthonormal to 1e-6
// (Kalibr and the ASL files print 8-12 significant digits), then re-orthonormalized; nullopt
// for anything else (a reflection, a scale, a projective last row).
std::optional<Eigen::Isometry3d> rigid_transform_from(const Eigen::Matrix4d& m);

std::vector<common::CameraParams> read_kalibr_camchain(const std::string& path);
std::vector<common::CameraParams> parse_kalibr_camchain(const std::string& text,
                                                        const std::string& source_name);

}  // namespace emvlio::io
