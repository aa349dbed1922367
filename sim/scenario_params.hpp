#pragma once
// A simulator scenario: which world, which walk through it, how noisy the sensors are and
// which faults happen when. Loaded from config/scenarios/<name>.yaml by io::load_params_file
// (see sim/scenario.hpp); defaults are the member initializers below.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimator/common/params.hpp"

namespace emvlio::sim {

enum class WorldKind { kQuad, kCorridor, kOpenField, kCampus };

inline const common::ChoiceNames<WorldKind> kWorldKindNames = {
    {"quad", WorldKind::kQuad},
    {"corridor", WorldKind::kCorridor},
    {"open_field", WorldKind::kOpenField},
    {"campus", WorldKind::kCampus}};

// The procedural world. Its layout depends only on these values (and world.seed), never on the
// sensor seed, so one scenario is one world.
struct WorldParams {
  WorldKind kind = WorldKind::kQuad;
  int seed = 1;
  // quad: courtyard x extent; corridor: length; field: x extent; campus: one block's x extent
  double length_m = 40.0;
  double width_m = 30.0;   // the y extents of the same
  double height_m = 12.0;  // quad: façade height; corridor: ceiling; campus: tallest building
  int trees = 6;           // crowns are loose leaf triangles (campus: mean per 100 m of kerb)
  int bushes = 10;
  int pillars = 8;         // an arcade of pillars along the north façade (quad)
  int blocks_x = 3;        // campus: blocks along x and y, and the streets between them
  int blocks_y = 2;
  double street_width_m = 12.0;
  double cars = 4.0;       // campus: mean parked cars per 100 m of kerb
  // campus: share of buildings with flat curtain walls (glass or concrete, no recesses): the
  // LiDAR sees one plane, and a street between two of them constrains nothing along it.
  double flat_facade_fraction = 0.0;
  double kerb_height_m = 0.15;
  double white_wall_fraction = 0.2;  // share of façade panels that are texture-less white
  int texture_size_px = 256;
  double texture_tile_m = 4.0;  // one texture repeat spans this many metres

  template <class V>
  void visit(V& v) {
    v.choice("kind", kind, kWorldKindNames);
    v.field("seed", seed, common::Limits<int>{0, 1 << 30});
    v.field("length_m", length_m, common::Limits<double>{5.0, 2000.0});
    v.field("width_m", width_m, common::Limits<double>{1.5, 2000.0});
    v.field("height_m", height_m, common::Limits<double>{2.0, 100.0});
    v.field("trees", trees, common::Limits<int>{0, 200});
    v.field("bushes", bushes, common::Limits<int>{0, 500});
    v.field("pillars", pillars, common::Limits<int>{0, 100});
    v.field("blocks_x", blocks_x, common::Limits<int>{1, 20});
    v.field("blocks_y", blocks_y, common::Limits<int>{1, 20});
    v.field("street_width_m", street_width_m, common::Limits<double>{4.0, 100.0});
    v.field("cars", cars, common::Limits<double>{0.0, 20.0});
    v.field("flat_facade_fraction", flat_facade_fraction, common::kUnitInterval);
    v.field("kerb_height_m", kerb_height_m, common::Limits<double>{0.0, 1.0});
    v.field("white_wall_fraction", white_wall_fraction, common::kUnitInterval);
    v.field("texture_size_px", texture_size_px, common::Limits<int>{16, 4096});
    v.field("texture_tile_m", texture_tile_m, common::Limits<double>{0.1, 100.0});
  }
};

// A hand-held walk: a uniform cubic B-spline (C², so acceleration is continuous) through the
// waypoints at walking speed, plus a walking bounce, head sway and fast yaw "look-around"
// turns. The bounds are enforced: yaw rates are clamped on the spline's control points (the
// derivative of a B-spline lies in the hull of its control-point differences) and the bounce
// is scaled down until the sampled peak acceleration is within max_acceleration_mps2.
struct TrajectoryParams {
  // x0, y0, x1, y1, ... [m] in the world; the walk goes through them in order.
  std::vector<double> waypoints_xy;
  bool closed_loop = true;   // return to the first waypoint and go round again
  double speed_mps = 1.3;
  double height_m = 1.3;      // IMU height above the ground
  double knot_spacing_s = 0.5;
  double still_start_s = 2.0;  // standing still first (static IMU initialization)
  double step_frequency_hz = 1.8;
  double bounce_amplitude_m = 0.02;
  double bounce_sharpness = 0.0;  // share of the 3rd harmonic: heel strikes, peaky acceleration
  double pitch_amplitude_rad = 0.03;
  double roll_amplitude_rad = 0.03;
  double look_around_interval_s = 0.0;  // 0: no fast turns
  double look_around_angle_rad = 1.2;
  double max_angular_velocity_radps = 1.5;
  double max_acceleration_mps2 = 13.0;

  template <class V>
  void visit(V& v) {
    v.field("waypoints_xy", waypoints_xy, common::Limits<double>{-1e4, 1e4});
    v.field("closed_loop", closed_loop);
    v.field("speed_mps", speed_mps, common::Limits<double>{0.0, 30.0});
    v.field("height_m", height_m, common::Limits<double>{0.1, 50.0});
    v.field("knot_spacing_s", knot_spacing_s, common::Limits<double>{0.05, 10.0});
    v.field("still_start_s", still_start_s, common::Limits<double>{0.0, 60.0});
    v.field("step_frequency_hz", step_frequency_hz, common::Limits<double>{0.1, 5.0});
    v.field("bounce_amplitude_m", bounce_amplitude_m, common::Limits<double>{0.0, 0.5});
    v.field("bounce_sharpness", bounce_sharpness, common::Limits<double>{0.0, 1.0});
    v.degrees("pitch_amplitude_deg", pitch_amplitude_rad, common::Limits<double>{0.0, 30.0});
    v.degrees("roll_amplitude_deg", roll_amplitude_rad, common::Limits<double>{0.0, 30.0});
    v.field("look_around_interval_s", look_around_interval_s, common::Limits<double>{0.0, 1000.0});
    v.degrees("look_around_angle_deg", look_around_angle_rad, common::Limits<double>{0.0, 180.0});
    v.field("max_angular_velocity_radps", max_angular_velocity_radps,
            common::Limits<double>{0.1, 20.0});
    v.field("max_acceleration_mps2", max_acceleration_mps2, common::Limits<double>{0.5, 100.0});
    v.require(waypoints_xy.size() % 2 == 0, "waypoints_xy", "must hold x, y pairs");
  }
};

// Sensor imperfections. The *_scale members multiply the rig's noise (0 = noiseless).
struct SensorNoiseParams {
  double imu_noise_scale = 1.0;
  Eigen::Vector3d imu_initial_acc_bias = Eigen::Vector3d::Zero();   // m/s^2
  Eigen::Vector3d imu_initial_gyro_bias = Eigen::Vector3d::Zero();  // rad/s
  double lidar_range_noise_m = 0.01;       // sigma of the range error
  // Sigma of each ring's fixed elevation error: the beam leaves at its nominal angle plus this
  // ring's error, the point is reported along the nominal angle (an intrinsic calibration
  // error; VLP-16: vertical angles are factory-calibrated to about ±0.1-0.2 deg).
  double lidar_elevation_error_rad = 0.0;
  double lidar_grazing_cos = 0.1;          // returns with |cos(incidence)| below this may drop
  double lidar_spurious_rate = 0.002;      // share of rays with a dust/speckle return
  double lidar_spurious_max_range_m = 8.0;  // spurious returns lie between min range and this
  double camera_pixel_noise = 2.0;         // sigma of additive grey noise [grey levels]

  template <class V>
  void visit(V& v) {
    v.field("imu_noise_scale", imu_noise_scale, common::Limits<double>{0.0, 100.0});
    v.field("imu_initial_acc_bias", imu_initial_acc_bias, common::Limits<double>{-5.0, 5.0});
    v.field("imu_initial_gyro_bias", imu_initial_gyro_bias, common::Limits<double>{-1.0, 1.0});
    v.field("lidar_range_noise_m", lidar_range_noise_m, common::Limits<double>{0.0, 1.0});
    v.degrees("lidar_elevation_error_deg", lidar_elevation_error_rad, common::Limits<double>{0.0, 2.0});
    v.field("lidar_grazing_cos", lidar_grazing_cos, common::kUnitInterval);
    v.field("lidar_spurious_rate", lidar_spurious_rate, common::kUnitInterval);
    v.field("lidar_spurious_max_range_m", lidar_spurious_max_range_m,
            common::Limits<double>{0.1, 1000.0});
    v.field("camera_pixel_noise", camera_pixel_noise, common::Limits<double>{0.0, 100.0});
  }
};

enum class FaultKind {
  kSaturated,     // camera: strong light, the image washes out
  kBlack,         // camera: near-uniform dark (occluded by a wall, lens covered)
  kFrozen,        // camera: the last good frame repeats
  kDropped,       // camera: no frames
  kDroppedScans,  // lidar: no scans start in the window
  kGap,           // imu: no samples
};

inline const common::ChoiceNames<FaultKind> kFaultKindNames = {
    {"saturated", FaultKind::kSaturated}, {"black", FaultKind::kBlack},
    {"frozen", FaultKind::kFrozen},       {"dropped", FaultKind::kDropped},
    {"dropped_scans", FaultKind::kDroppedScans}, {"gap", FaultKind::kGap}};

// One fault on one sensor over [start_s, end_s) of scenario time.
struct FaultParams {
  std::string sensor = "front";  // a camera id, "lidar" or "imu"
  FaultKind kind = FaultKind::kSaturated;
  double start_s = 0.0;
  double end_s = 0.0;

  template <class V>
  void visit(V& v) {
    v.field("sensor", sensor);
    v.choice("kind", kind, kFaultKindNames);
    v.field("start_s", start_s, common::Limits<double>{0.0, 1e6});
    v.field("end_s", end_s, common::Limits<double>{0.0, 1e6});
    v.require(start_s <= end_s, "end_s", "must not be before start_s");
  }

  bool active(double t_s) const { return t_s >= start_s && t_s < end_s; }
};

// How the cameras sample minified textures (render::TextureFilter). mipmap_nearest: about a
// third cheaper per frame than trilinear, with a faint step in sharpness where the mip level
// changes on receding surfaces (docs/SIMULATOR.md).
enum class CameraTextureFilter { kTrilinear, kMipmapNearest };

inline const common::ChoiceNames<CameraTextureFilter> kCameraTextureFilterNames = {
    {"trilinear", CameraTextureFilter::kTrilinear},
    {"mipmap_nearest", CameraTextureFilter::kMipmapNearest}};

struct ScenarioParams {
  std::string name = "scenario";
  std::string description;
  double duration_s = 10.0;
  int seed = 1;  // sensor noise seed (the world has its own: world.seed)
  // True camera-IMU clock offset on top of the rig's calibrated one: images are stamped
  // t_true - (rig offset + this), so an estimator trusting the rig sees a misalignment.
  double camera_time_offset_s = 0.0;
  CameraTextureFilter camera_texture_filter = CameraTextureFilter::kMipmapNearest;
  WorldParams world;
  TrajectoryParams trajectory;
  SensorNoiseParams noise;
  std::vector<FaultParams> faults;

  template <class V>
  void visit(V& v) {
    v.field("name", name);
    v.field("description", description);
    v.field("duration_s", duration_s, common::Limits<double>{0.1, 3600.0});
    v.field("seed", seed, common::Limits<int>{0, 1 << 30});
    v.field("camera_time_offset_s", camera_time_offset_s, common::Limits<double>{-0.5, 0.5});
    v.choice("camera_texture_filter", camera_texture_filter, kCameraTextureFilterNames);
    v.section("world", world);
    v.section("trajectory", trajectory);
    v.section("noise", noise);
    v.list("faults", faults);
  }
};

}  // namespace emvlio::sim
