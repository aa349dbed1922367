#include "estimator/odometry/vio_stage.hpp"

#include <algorithm>

#include "estimator/imu/propagation.hpp"

namespace emvlio::odometry {

namespace {

std::vector<backend::VioCamera> vio_cameras(const std::vector<common::CameraParams>& cameras) {
  std::vector<backend::VioCamera> out;
  for (const auto& c : cameras) out.push_back({c.T_imu_cam, c.intrinsics[0]});
  return out;
}

constexpr common::Timestamp kHistoryNs = 3 * common::kNanosPerSecond;

}  // namespace

VioStage::VioStage(const backend::VioParams& params, const common::ImuParams& imu,
                   const std::vector<common::CameraParams>& cameras, const imu::StaticInitParams& static_init)
    : params_(params),
      imu_(imu),
      static_init_(static_init),
      gravity_(0.0, 0.0, -imu.gravity_mps2),
      vio_(params, imu, vio_cameras(cameras)),
      sfm_(params.sfm, imu, vio_cameras(cameras)),
      check_(params.lio_check) {}

backend::VioFrame VioStage::frame_of(const vision::FrameSetResult& set, common::Timestamp t) const {
  backend::VioFrame f;
  f.stamp = t;
  for (const auto& cam : set.cameras)
    for (const auto& feat : cam.features)
      f.observations.push_back({feat.id, cam.camera_index, feat.bearing, feat.depth_m});
  return f;
}

// The LIO's state while it tracks (unless init_from is sfm); else the visual SfM, which keeps
// its window of frame sets until it succeeds.
bool VioStage::try_initialize(backend::VioFrame& frame, const imu::ImuBuffer& imu,
                              const std::optional<common::NavState>& lio_state, bool without_lidar) {
  if (static_cast<int>(frame.observations.size()) < params_.min_features) return false;  // blind: nothing to start on
  if (lio_state && params_.init_from != backend::VioInitSource::kSfm) {
    start(*lio_state, frame);
    return true;
  }
  if (params_.init_from == backend::VioInitSource::kLio) return false;
  if (without_lidar && params_.init_from == backend::VioInitSource::kAuto) {
    if (const auto rest = resting_state(frame.stamp, imu)) {
      frame.stationary = zupt_applies(without_lidar);
      start(*rest, frame);
      ++counters_.static_initializations;
      return true;
    }
  }
  const auto sfm = sfm_.add(frame, imu);
  if (!sfm) return false;
  ++counters_.sfm_initializations;
  if (!params_.sfm.joint_cameras) {
    start(sfm->state(), frame);
    return true;
  }
  begin_track();
  return accept(vio_.initialize_window(sfm->window_states, sfm->window_frames, sfm->window_pre));
}

// The state of a resting IMU at t (imu::static_initialize over its newest window, which must
// really rest: a start forced from a moving window is the SfM's job), or none.
std::optional<common::NavState> VioStage::resting_state(common::Timestamp t, const imu::ImuBuffer& imu) const {
  const auto init = imu::static_initialize(imu, static_init_, imu_.gravity_mps2);
  if (!init || !init->was_static) return std::nullopt;
  common::NavState s;
  s.stamp = t;
  s.q_world_imu = init->q_world_imu;
  s.bias = init->bias;
  return s;
}

bool VioStage::zupt_applies(bool without_lidar) const {
  return params_.zupt.when == backend::ZuptWhen::kAlways ||
         (params_.zupt.when == backend::ZuptWhen::kWithoutLidar && without_lidar);
}

// The ZUPT test (vio.zupt): the features tracked from the previous frame set hardly moved, the
// gyro (bias removed) is quiet since then, and the VIO's newest speed is low. Vibration (a
// MAV's rotors) leaves the mean rate alone, so the gyro's mean is tested, not its spread.
bool VioStage::stationary(const vision::FrameSetResult& set, common::Timestamp t, const imu::ImuBuffer& imu) const {
  const backend::ZuptParams& z = params_.zupt;
  const common::NavState& newest = vio_.newest();
  const double dt = common::to_seconds(t - newest.stamp);
  if (!(dt > 0.0) || newest.v_world.norm() > z.max_speed_mps) return false;
  std::vector<double> motion_px;
  for (const auto& cam : set.cameras)
    for (const auto& f : cam.features)
      if (f.track_length >= 2) motion_px.push_back(f.velocity_px_s.norm() * dt);
  if (static_cast<int>(motion_px.size()) < z.min_features) return false;
  const auto mid = motion_px.begin() + static_cast<std::ptrdiff_t>(motion_px.size() / 2);
  std::nth_element(motion_px.begin(), mid, motion_px.end());
  if (*mid > z.max_median_motion_px) return false;
  std::vector<imu::ImuInterval> intervals;
  imu.intervals(newest.stamp, t, intervals);
  Eigen::Vector3d angle = Eigen::Vector3d::Zero();
  double span = 0.0;
  for (const auto& iv : intervals) {
    angle += (iv.gyro - newest.bias.gyro) * iv.dt;
    span += iv.dt;
  }
  return span > 0.0 && angle.norm() / span <= z.max_rotation_rate_rad_s;
}

// A solved window: tracking on, or reset when it failed.
bool VioStage::accept(const backend::VioResult& r) {
  if (r.failed) {
    fail(r.reason);
    return false;
  }
  solved_since_init_ = true;
  last_features_ = r.features_used;
  history_.push_back(r.state);
  while (!history_.empty() && history_.front().stamp < r.state.stamp - kHistoryNs) history_.pop_front();
  return true;
}

void VioStage::start(const common::NavState& state, const backend::VioFrame& frame) {
  begin_track();
  vio_.initialize(state, frame);
}

// What every (re-)initialization resets.
void VioStage::begin_track() {
  sfm_.reset();
  check_.reset();
  ++counters_.initializations;
  history_.clear();
  solved_since_init_ = false;
}

bool VioStage::add(const vision::FrameSetResult& set, common::Timestamp t, const imu::ImuBuffer& imu,
                   const std::optional<common::NavState>& lio_state, bool without_lidar) {
  if (vio_.initialized() && t <= vio_.newest().stamp) return false;  // not after the newest: skip
  backend::VioFrame frame = frame_of(set, t);
  if (!vio_.initialized()) {
    try_initialize(frame, imu, lio_state, without_lidar);
    return false;
  }
  ++counters_.frame_sets;
  frame.stationary = zupt_applies(without_lidar) && stationary(set, t, imu);
  counters_.stationary_frame_sets += frame.stationary;
  return accept(
      vio_.add_frame(frame, imu::preintegrate(imu, vio_.last_keyframe_stamp(), t, imu_, vio_.last_keyframe_bias())));
}

std::optional<common::NavState> VioStage::state_at(common::Timestamp t, const imu::ImuBuffer& imu) const {
  const common::NavState* base = nullptr;
  for (const auto& s : history_)
    if (s.stamp <= t) base = &s;
  if (!base) return std::nullopt;
  if (base->stamp == t) return *base;
  std::vector<imu::ImuInterval> intervals;
  imu.intervals(base->stamp, t, intervals);
  common::NavState s = imu::propagate(*base, intervals, gravity_);
  s.stamp = t;
  return s;
}

std::optional<Eigen::Isometry3d> VioStage::pose_at(common::Timestamp t, const imu::ImuBuffer& imu) const {
  const auto s = state_at(t, imu);
  if (!s) return std::nullopt;
  return s->T_world_imu();
}

void VioStage::fail(const std::string& reason) {
  ++counters_.resets;
  counters_.last_failure = reason;
  ++counters_.resets_by_reason[reason.substr(0, reason.find(' '))];
  vio_.reset();
  history_.clear();
  check_.reset();
  solved_since_init_ = false;
}

void VioStage::check_against_lio(common::Timestamp t, const Eigen::Isometry3d& T_world_imu, bool well_constrained,
                                 const imu::ImuBuffer& imu) {
  const std::optional<Eigen::Isometry3d> vio = healthy() ? pose_at(t, imu) : std::nullopt;
  const std::string why = check_.add(t, T_world_imu, well_constrained, vio);
  if (!why.empty()) fail(why);
}

VioStatus VioStage::status() const {
  VioStatus s;
  s.state = healthy() ? "tracking" : "starting";
  s.initializations = counters_.initializations;
  s.sfm_initializations = counters_.sfm_initializations;
  s.static_initializations = counters_.static_initializations;
  s.resets = counters_.resets;
  s.features = healthy() ? last_features_ : 0;
  s.last_failure = counters_.last_failure;
  return s;
}

bool VioStage::tracking_since(common::Timestamp t) const {
  return healthy() && !history_.empty() && history_.front().stamp <= t;
}

}  // namespace emvlio::odometry
