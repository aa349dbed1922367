#pragma once
// The sensor rig: what the sensors are and where they sit. Tuning lives elsewhere
// (EstimatorParams); a rig file describes hardware only.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "estimator/common/params.hpp"

namespace emvlio::common {

enum class CameraModel { kPinholeRadtan, kPinholeEquidistant };

inline const ChoiceNames<CameraModel> kCameraModelNames = {
    {"pinhole_radtan", CameraModel::kPinholeRadtan},
    {"pinhole_equidistant", CameraModel::kPinholeEquidistant}};

// A camera id or role names a folder (cameras/<id>/) and appears in topics and URLs: 1 to 64
// characters of A-Z a-z 0-9 _ - ., and not "." or "..".
bool is_plain_name(const std::string& s);

struct CameraParams {
  std::string id = "cam0";
  CameraModel model = CameraModel::kPinholeRadtan;
  // fx, fy, cx, cy [px]
  Eigen::Vector4d intrinsics{400.0, 400.0, 360.0, 270.0};
  // radtan: k1 k2 p1 p2; equidistant: k1 k2 k3 k4
  Eigen::Vector4d distortion = Eigen::Vector4d::Zero();
  int width = 720;
  int height = 540;
  double rate_hz = 20.0;
  Eigen::Isometry3d T_imu_cam = Eigen::Isometry3d::Identity();
  // t_imu = t_cam + time_offset (Kalibr's timeshift_cam_imu).
  double time_offset_s = 0.0;
  std::string topic = "/cam0/image_raw";
  // Where the camera looks on the platform (front, left, right, ...), optional. Scenario faults
  // and camera selections may name a camera by id or by role, so that one scenario runs on
  // every rig that declares the roles it uses.
  std::string role;

  template <class V>
  void visit(V& v) {
    v.field("id", id);
    v.field("role", role);
    v.require(is_plain_name(id), "id", "must be 1-64 characters of A-Z a-z 0-9 _ - . (not . or ..)");
    v.require(role.empty() || is_plain_name(role), "role",
              "must be empty or 1-64 characters of A-Z a-z 0-9 _ - . (not . or ..)");
    v.choice("model", model, kCameraModelNames);
    v.field("intrinsics", intrinsics, Limits<double>{-1e5, 1e5});
    v.field("distortion", distortion, Limits<double>{-10.0, 10.0});
    v.field("width", width, Limits<int>{1, 16384});
    v.field("height", height, Limits<int>{1, 16384});
    v.field("rate_hz", rate_hz, Limits<double>{0.1, 1000.0});
    v.field("T_imu_cam", T_imu_cam);
    v.field("time_offset_s", time_offset_s, Limits<double>{-1.0, 1.0});
    v.field("topic", topic);
  }
};

struct LidarParams {
  // false: the rig has no LiDAR (a camera + IMU dataset such as EuRoC); readers then read no
  // LiDAR stream, and the estimator runs the VIO alone (issue #21).
  bool present = true;
  int rings = 64;
  int columns = 1024;
  double rate_hz = 10.0;
  // Per-ring elevation angles, lowest first. Empty: spread evenly over the vertical FOV.
  std::vector<double> vertical_angles_rad;
  double vertical_fov_min_rad = -0.3926990816987241;  // -22.5 deg
  double vertical_fov_max_rad = 0.3926990816987241;   // +22.5 deg
  double min_range_m = 0.5;
  double max_range_m = 100.0;
  Eigen::Isometry3d T_imu_lidar = Eigen::Isometry3d::Identity();
  std::string topic = "/os_cloud_node/points";
  std::string field_time = "t";
  // Scale from the time field's unit to nanoseconds (1 for Ouster's uint32 ns, 1e9 for float s).
  double time_field_scale_to_ns = 1.0;
  std::string field_ring = "ring";
  std::string field_intensity = "intensity";

  template <class V>
  void visit(V& v) {
    v.field("present", present);
    v.field("rings", rings, Limits<int>{1, 1024});
    v.field("columns", columns, Limits<int>{16, 8192});
    v.field("rate_hz", rate_hz, Limits<double>{0.1, 100.0});
    v.degrees("vertical_angles_deg", vertical_angles_rad, Limits<double>{-90.0, 90.0});
    v.degrees("vertical_fov_min_deg", vertical_fov_min_rad, Limits<double>{-90.0, 90.0});
    v.degrees("vertical_fov_max_deg", vertical_fov_max_rad, Limits<double>{-90.0, 90.0});
    v.field("min_range_m", min_range_m, Limits<double>{0.0, 1000.0});
    v.field("max_range_m", max_range_m, Limits<double>{0.1, 2000.0});
    v.field("T_imu_lidar", T_imu_lidar);
    v.field("topic", topic);
    v.field("field_time", field_time);
    v.field("time_field_scale_to_ns", time_field_scale_to_ns, Limits<double>{1e-3, 1e12});
    v.field("field_ring", field_ring);
    v.field("field_intensity", field_intensity);
    v.require(min_range_m < max_range_m, "min_range_m", "must be below max_range_m");
    v.require(vertical_fov_min_rad < vertical_fov_max_rad, "vertical_fov_min_deg",
              "must be below vertical_fov_max_deg");
    v.require(vertical_angles_rad.empty() || static_cast<int>(vertical_angles_rad.size()) == rings,
              "vertical_angles_deg", "must list one angle per ring (or be empty)");
  }

  // Elevation of each ring, lowest first (the explicit list or the even spread).
  std::vector<double> ring_elevations_rad() const;
  // The ring whose elevation (in `elevations_rad`, ascending) is nearest to `elevation_rad`.
  static int nearest_ring(const std::vector<double>& elevations_rad, double elevation_rad);
};

struct ImuParams {
  double rate_hz = 200.0;
  // Continuous-time noise densities and bias random walks (Kalibr convention).
  double acc_noise_density = 2.0e-3;   // m/s^2/sqrt(Hz)
  double gyro_noise_density = 1.7e-4;  // rad/s/sqrt(Hz)
  double acc_random_walk = 3.0e-3;     // m/s^3/sqrt(Hz)
  double gyro_random_walk = 2.0e-5;    // rad/s^2/sqrt(Hz)
  double gravity_mps2 = 9.80665;
  std::string topic = "/imu";

  template <class V>
  void visit(V& v) {
    v.field("rate_hz", rate_hz, Limits<double>{1.0, 10000.0});
    v.field("acc_noise_density", acc_noise_density, Limits<double>{0.0, 10.0});
    v.field("gyro_noise_density", gyro_noise_density, Limits<double>{0.0, 10.0});
    v.field("acc_random_walk", acc_random_walk, Limits<double>{0.0, 10.0});
    v.field("gyro_random_walk", gyro_random_walk, Limits<double>{0.0, 10.0});
    v.field("gravity_mps2", gravity_mps2, Limits<double>{9.0, 10.5});
    v.field("topic", topic);
  }
};

struct RigParams {
  std::string name = "rig";
  ImuParams imu;
  LidarParams lidar;
  std::vector<CameraParams> cameras;
  // Fixed offset from the IMU frame to the frame ground truth is given in (e.g. a base link).
  Eigen::Isometry3d T_imu_groundtruth = Eigen::Isometry3d::Identity();

  template <class V>
  void visit(V& v) {
    v.field("name", name);
    v.section("imu", imu);
    v.section("lidar", lidar);
    v.list("cameras", cameras);
    v.field("T_imu_groundtruth", T_imu_groundtruth);
    v.require(cameras_have_unique_ids(), "cameras", "camera ids must be unique");
    v.require(camera_roles_are_unambiguous(), "cameras",
              "camera roles must be unique and must not name another camera's id");
  }

  bool cameras_have_unique_ids() const;
  bool camera_roles_are_unambiguous() const;
  // Index of the camera with this id, or -1.
  int camera_index(const std::string& id) const;
  // Index of the camera with this id or, failing that, this role; -1 if none.
  int camera_index_by_id_or_role(const std::string& id_or_role) const;
};

}  // namespace emvlio::common
