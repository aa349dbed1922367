#pragma once
// Tuning of the multi-camera sliding-window VIO (issue #14; VINS-Mono's estimator with every
// camera's features in one window, each camera with its own extrinsic).
#include "estimator/backend/keyframe_policy.hpp"
#include "estimator/backend/state_params.hpp"
#include "estimator/common/params.hpp"

namespace emvlio::backend {

// Where the VIO's first state comes from (deliver 3): the LIO's state while it tracks, else a
// visual structure from motion aligned with the IMU (auto); the LIO only; or SfM always (to
// test and compare it while the LIO tracks).
enum class VioInitSource { kAuto, kLio, kSfm };
inline const common::ChoiceNames<VioInitSource> kVioInitSourceNames = {
    {"auto", VioInitSource::kAuto}, {"lio", VioInitSource::kLio}, {"sfm", VioInitSource::kSfm}};

// The visual structure from motion that starts the VIO without the LIO (VINS-Mono's
// initialization, on the camera with the best parallax).
struct SfmInitParams {
  int frames = 10;                  // frame sets in the SfM window
  double frame_interval_s = 0.15;   // at least this far apart
  double min_parallax_px = 20.0;    // mean parallax between the pair the five-point solves
  int min_correspondences = 30;     // between that pair, and per frame for its PnP
  double ransac_px = 1.5;           // five-point and PnP inlier distance
  double min_triangulation_angle_deg = 1.0;
  int min_lidar_depths = 5;         // LiDAR depths on the SfM's points that fix its scale
  double max_gravity_error_mps2 = 0.5;
  // The paper's future work: the SfM's window becomes the VIO's first window, every frame a
  // keyframe, solved at once with the features of every camera (each through its extrinsic)
  // and the IMU, instead of starting from the single-camera SfM's newest state alone.
  bool joint_cameras = false;

  template <class V>
  void visit(V& v) {
    v.field("joint_cameras", joint_cameras);
    v.field("frames", frames, common::Limits<int>{3, 50});
    v.field("frame_interval_s", frame_interval_s, common::Limits<double>{0.0, 2.0});
    v.field("min_parallax_px", min_parallax_px, common::Limits<double>{0.0, 1000.0});
    v.field("min_correspondences", min_correspondences, common::Limits<int>{8, 10000});
    v.field("ransac_px", ransac_px, common::Limits<double>{0.01, 100.0});
    v.field("min_triangulation_angle_deg", min_triangulation_angle_deg, common::Limits<double>{0.0, 45.0});
    v.field("min_lidar_depths", min_lidar_depths, common::Limits<int>{1, 10000});
    v.field("max_gravity_error_mps2", max_gravity_error_mps2, common::Limits<double>{0.01, 10.0});
  }
};

// The VIO against the LIO over well-constrained scans (estimator/odometry/vio_lio_check.hpp):
// beyond these the VIO is reset with reason "disagreement".
struct VioLioCheckParams {
  bool enabled = true;
  double window_s = 1.0;  // of consecutive scans whose match is ok
  double max_m = 0.1;     // translation of the motion over the window
  double max_rad = 0.05;  // rotation

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled);
    v.field("window_s", window_s, common::Limits<double>{0.1, 60.0});
    v.field("max_m", max_m, common::Limits<double>{1e-4, 100.0});
    v.field("max_rad", max_rad, common::Limits<double>{1e-5, 3.2});
  }
};

// Zero-velocity updates (OpenVINS's ZUPT): a frame set whose features stand still, taken while
// the gyro is quiet and the VIO's speed is low, holds its state's velocity at zero. At rest the
// features have no parallax, so without it nothing but the IMU holds the position (EuRoC's
// first seconds, on a vibrating MAV); with it, the accelerometer bias is observable there.
enum class ZuptWhen { kNever, kWithoutLidar, kAlways };
inline const common::ChoiceNames<ZuptWhen> kZuptWhenNames = {
    {"never", ZuptWhen::kNever}, {"without_lidar", ZuptWhen::kWithoutLidar}, {"always", ZuptWhen::kAlways}};

struct ZuptParams {
  ZuptWhen when = ZuptWhen::kWithoutLidar;
  double max_median_motion_px = 0.5;  // median feature motion since the previous frame set
  int min_features = 20;              // tracked from the previous frame set, to judge it
  double max_rotation_rate_rad_s = 0.05;  // mean gyro, bias removed, since the previous frame set
  double max_speed_mps = 0.3;         // the VIO's newest estimate
  double velocity_sigma_mps = 0.001;
  // A run of stationary frame sets since a stationary keyframe also holds the pose there.
  double position_sigma_m = 0.001;
  double rotation_sigma_rad = 0.001;

  template <class V>
  void visit(V& v) {
    v.choice("when", when, kZuptWhenNames);
    v.field("max_median_motion_px", max_median_motion_px, common::Limits<double>{0.0, 100.0});
    v.field("min_features", min_features, common::Limits<int>{1, 100000});
    v.field("max_rotation_rate_rad_s", max_rotation_rate_rad_s, common::Limits<double>{0.0, 10.0});
    v.field("max_speed_mps", max_speed_mps, common::Limits<double>{0.0, 100.0});
    v.field("velocity_sigma_mps", velocity_sigma_mps, common::Limits<double>{1e-6, 10.0});
    v.field("position_sigma_m", position_sigma_m, common::Limits<double>{1e-6, 10.0});
    v.field("rotation_sigma_rad", rotation_sigma_rad, common::Limits<double>{1e-6, 10.0});
  }
};

struct VioParams {
  bool enabled = true;          // with cameras; false keeps the frontend but no estimator
  int window_size = 10;         // keyframes kept, plus the newest frame
  int max_iterations = 8;       // Levenberg-Marquardt iterations per frame set
  // Wall-clock budget of one solve [s]; 0 = none. A budget makes the result depend on the
  // machine's speed, so byte-identical runs need 0 (the default).
  double max_solver_time_s = 0.0;
  double pixel_sigma = 1.5;     // reprojection noise [px] (VINS-Mono: 1.5 px at 460 px focal)
  double huber_sigmas = 1.0;    // Huber loss width in pixel sigmas
  double outlier_px = 3.0;      // a feature whose mean reprojection error exceeds this is dropped
  int min_observations = 2;     // keyframes (window nodes) seeing a feature before it is used
  double init_depth_m = 5.0;    // depth of a feature that cannot be triangulated yet
  // Sigma [1/m] of a weak prior holding such a depth's inverse at 1 / init_depth_m (0: none).
  double guessed_inverse_depth_sigma = 1.0;
  double min_depth_m = 0.1;
  double max_depth_m = 200.0;
  double min_triangulation_angle_deg = 0.5;  // below: the triangulated depth is not trusted
  // LiDAR depth as a prior on the inverse depth: sigma = relative * depth.
  double lidar_depth_relative_sigma = 0.05;
  // Prior of the first state when the window starts from the LIO.
  StatePriorSigmas init{0.01, 0.01, 0.1, 0.1, 0.01};
  // Failure detection (deliver 4): beyond these the window is reset.
  StateBounds bounds;
  double max_correction_m = 1.0;      // the solve moved the newest pose this far from the IMU prediction
  // Features over all cameras: used in the solve once the window is full, and seen in every
  // frame set (also the least a frame set must see to start the window).
  int min_features = 10;
  KeyframeParams keyframe;
  VioInitSource init_from = VioInitSource::kAuto;
  SfmInitParams sfm;
  VioLioCheckParams lio_check;
  ZuptParams zupt;

  template <class V>
  void visit(V& v) {
    v.field("enabled", enabled);
    v.field("window_size", window_size, common::Limits<int>{2, 50});
    v.field("max_iterations", max_iterations, common::Limits<int>{1, 100});
    v.field("max_solver_time_s", max_solver_time_s, common::Limits<double>{0.0, 10.0});
    v.field("pixel_sigma", pixel_sigma, common::Limits<double>{0.01, 100.0});
    v.field("huber_sigmas", huber_sigmas, common::Limits<double>{0.01, 100.0});
    v.field("outlier_px", outlier_px, common::Limits<double>{0.1, 1000.0});
    v.field("min_observations", min_observations, common::Limits<int>{2, 50});
    v.field("init_depth_m", init_depth_m, common::Limits<double>{0.01, 1000.0});
    v.field("guessed_inverse_depth_sigma", guessed_inverse_depth_sigma, common::Limits<double>{0.0, 1000.0});
    v.field("min_depth_m", min_depth_m, common::Limits<double>{0.001, 100.0});
    v.field("max_depth_m", max_depth_m, common::Limits<double>{0.1, 10000.0});
    v.field("min_triangulation_angle_deg", min_triangulation_angle_deg, common::Limits<double>{0.0, 45.0});
    v.field("lidar_depth_relative_sigma", lidar_depth_relative_sigma, common::Limits<double>{1e-4, 10.0});
    init.visit(v);    // init_* keys
    bounds.visit(v);  // max_* keys
    v.field("max_correction_m", max_correction_m, common::Limits<double>{1e-3, 1000.0});
    v.field("min_features", min_features, common::Limits<int>{0, 100000});
    v.section("keyframe", keyframe);
    v.choice("init_from", init_from, kVioInitSourceNames);
    v.section("sfm", sfm);
    v.section("lio_check", lio_check);
    v.section("zupt", zupt);
  }
};

}  // namespace emvlio::backend
