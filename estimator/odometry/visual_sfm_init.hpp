#pragma once
// The VIO's start without the LIO (issue #14, deliver 3; VINS-Mono's initialization): a
// window of frame sets a little apart in time; on the camera with the best parallax, the
// five-point relative pose between the window's oldest well-separated frame and the newest,
// triangulation, PnP for the other frames, a bundle adjustment, then the visual-inertial
// alignment (gyroscope bias, velocities, gravity, scale). Where the frontend gave LiDAR
// depths to the SfM's points, their median ratio to the SfM's depths is the scale.
// Deterministic in its input order.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "estimator/backend/sliding_window_vio.hpp"
#include "estimator/backend/visual_inertial_alignment.hpp"
#include "estimator/imu/imu_buffer.hpp"

namespace emvlio::odometry {

// One camera's view of a feature in the SfM window, by frame index.
struct SfmSeen {
  int frame = 0;
  Eigen::Vector3d bearing;
  double depth_m = 0.0;  // LiDAR; 0 = none
};
using SfmTracks = std::map<std::uint64_t, std::vector<SfmSeen>>;  // ordered: results never depend on hashing
using SfmPoses = std::vector<std::optional<Eigen::Isometry3d>>;   // T_ref_cam per frame, once posed
using SfmPoints = std::map<std::uint64_t, Eigen::Vector3d>;       // in the reference camera frame

struct SfmInitResult {
  // The whole window, in a gravity-aligned world: a state per frame set, the frame sets, and
  // the IMU between consecutive ones (all of it for a joint start, vio.sfm.joint_cameras).
  std::vector<common::NavState> window_states;
  std::vector<backend::VioFrame> window_frames;
  std::vector<imu::Preintegration> window_pre;
  int camera = 0;          // whose images gave the structure
  int points = 0;
  double scale = 0.0;
  bool scale_from_lidar = false;
  // The state at the newest frame set: where a single-state start begins.
  const common::NavState& state() const { return window_states.back(); }
};

class VisualSfmInitializer {
 public:
  VisualSfmInitializer(const backend::SfmInitParams& params, const common::ImuParams& imu,
                       std::vector<backend::VioCamera> cameras);

  // Adds a frame set (IMU time frame.stamp; the buffer covers the previous kept frame to it).
  // Returns the aligned state at frame.stamp once the window's SfM and alignment succeed.
  std::optional<SfmInitResult> add(const backend::VioFrame& frame, const imu::ImuBuffer& imu);
  void reset();
  // Why the newest attempt failed ("" when none was made or it succeeded).
  const std::string& last_failure() const { return failure_; }

 private:
  struct Choice {
    int camera = -1;
    int frame = -1;
    double parallax_px = 0.0;
  };
  struct Structure {
    std::vector<Eigen::Isometry3d> T_ref_cam;  // per frame
    std::optional<double> lidar_scale;         // metres per SfM unit, from LiDAR depths
    int points = 0;
  };
  Choice choose_pair() const;
  std::optional<SfmInitResult> try_initialize();
  std::optional<Structure> reconstruct(const Choice& pair);
  std::optional<Structure> refine(const Choice& pair, const SfmTracks& tracks, SfmPoses& poses, SfmPoints& points);
  std::nullopt_t fail(const std::string& why);

  backend::SfmInitParams params_;
  common::ImuParams imu_;
  std::vector<backend::VioCamera> cameras_;
  std::deque<backend::VioFrame> frames_;
  std::deque<imu::Preintegration> pre_;  // pre_[k]: frames_[k] to frames_[k + 1]
  std::string failure_;
};

}  // namespace emvlio::odometry
