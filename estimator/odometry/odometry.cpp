#include "estimator/odometry/odometry.hpp"

#include <utility>

#include "estimator/common/lie.hpp"
#include "estimator/imu/propagation.hpp"
#include "estimator/imu/static_initializer.hpp"

namespace emvlio::odometry {

namespace {
RunRecordParams record_params(const SnapshotParams& p) {
  RunRecordParams r;
  r.max_trajectory_poses = static_cast<std::size_t>(p.max_trajectory_poses);
  r.max_map_points = static_cast<std::size_t>(p.max_map_points);
  r.map_voxel_m = p.map_voxel_m;
  return r;
}

// The report fields of one pipeline result (sizes, search effort, stage times).
ScanReport report_of(const LioScanResult& r) {
  ScanReport report;
  report.stamp = r.stamp;
  report.guess_from_provider = r.guess_from_provider;
  report.keyframe = r.keyframe;
  report.event = r.verdict.trusted ? "" : r.verdict.reason;
  report.points_input = r.frontend.input_points;
  report.points_projected = r.frontend.projected_points;
  report.points_after_noise_removal = r.frontend.noise.kept;
  report.edge_points = r.frontend.edge_points;
  report.planar_points = r.frontend.planar_points;
  report.noise_removal_ms = r.frontend.timings.noise_removal_ms;
  report.features_ms = r.frontend.timings.features_ms;
  report.prehandle_ms = r.times.prehandle_ms;
  report.prehandle_cpu_ms = r.times.prehandle_cpu_ms;
  report.keyframe_extraction_ms = r.times.keyframe_extraction_ms;
  report.optimization_cpu_ms = r.times.optimization_cpu_ms;
  report.smoother_ms = r.times.smoother_ms;
  report.map_update_ms = r.times.map_update_ms;
  report.mapping_cpu_ms = r.times.mapping_cpu_ms;
  if (r.match) {
    const registration::ScanMatchResult& m = *r.match;
    report.optimization_ms = m.optimization_ms;
    report.nns_ms = m.nns_ms;
    report.iterations = m.iterations;
    report.nns_calls = m.nns_calls;
    report.knn_queries = m.knn_queries;
    report.knn_reuses = m.knn_reuses;
    report.correspondences = m.edge_correspondences + m.planar_correspondences;
    report.match_ok = m.ok;
    report.converged = m.converged;
    report.degenerate = m.degenerate;
    report.match_status = registration::scan_match_status_name(m.status);
    report.inlier_fraction = m.inlier_fraction;
    report.min_relative_eigenvalue = m.min_relative_eigenvalue;
  }
  if (r.smoother) report.smoother_iterations = r.smoother->iterations;
  return report;
}
}  // namespace

Odometry::Odometry(const EstimatorParams& params, const common::RigParams& rig,
                   std::vector<common::CameraParams> cameras)
    : params_(params),
      gravity_mps2_(rig.imu.gravity_mps2),
      lidar_present_(rig.lidar.present),
      cameras_(std::move(cameras)),
      lio_(params, rig),
      health_monitor_(params.lio.health),
      record_(record_params(params.lio.snapshot)),
      T_imu_lidar_(rig.lidar.T_imu_lidar) {
  if (!cameras_.empty()) visual_ = std::make_unique<VisualStage>(params.vision, cameras_);
  if (visual_ && params.vio.enabled) {
    vio_ = std::make_unique<VioStage>(params.vio, rig.imu, cameras_, params.lio.init);
    visual_->keep_completed(true);
  }
  vio_guess_provider_.odometry = this;
}

std::vector<ScanReport> Odometry::process(const common::ImuSample& imu) {
  ++record_.counters().imu_samples;
  if (!sync_.push(imu)) ++record_.counters().imu_out_of_order;
  return drain(false);
}

std::vector<ScanReport> Odometry::process(const common::LidarScan& scan) {
  ++record_.counters().scans_received;
  sync_.push(scan);
  return drain(false);
}

std::vector<ScanReport> Odometry::process(const common::CameraImage& image) {
  ++record_.counters().camera_images;  // the visual frontend consumes images; the LIO does not
  if (visual_) record_frontend_times(visual_->add_image(image, [this](common::Timestamp t) { return pose_at(t); }));
  run_vio();
  return {};
}

std::vector<ScanReport> Odometry::finish() {
  std::vector<ScanReport> done = drain(true);
  if (visual_) record_frontend_times(visual_->finish([this](common::Timestamp t) { return pose_at(t); }));
  run_vio();
  return done;
}

void Odometry::record_frontend_times(const std::vector<double>& ms) {
  for (double t : ms) record_.add_stage_time("frontend", t);
}

// The frame sets the frontend completed go through the VIO, in time order (stage "vio").
void Odometry::run_vio() {
  if (!vio_) return;
  for (const vision::FrameSetResult& set : visual_->take_completed()) {
    const common::Timestamp t = visual_->imu_time(set);
    const Stopwatch watch;
    const bool solved = vio_->add(set, t, sync_.imu(), lio_state_at(t), !lidar_present_);
    if (!solved) continue;
    record_.add_stage_time("vio", watch.ms());
    vio_poses_.push_back({t, vio_->estimator().newest().T_world_imu()});
    const auto trajectory_pose = lidar_present_ ? bridge_outage(t) : vio_poses_.back();
    if (trajectory_pose) {
      vio_trajectory_poses_.push_back(*trajectory_pose);
      record_.add_vio_pose(*trajectory_pose);
    }
    if (!lidar_present_)  // no scans to trim the buffer by: keep the VIO's span from its newest keyframe
      sync_.drop_imu_before(t - common::from_seconds(1.0 + params_.vio.keyframe.max_interval_s));
  }
  copy_vio_counters();
}

void Odometry::copy_vio_counters() {
  OdometryCounters& c = record_.counters();
  c.vio_initializations = vio_->counters().initializations;
  c.vio_sfm_initializations = vio_->counters().sfm_initializations;
  c.vio_static_initializations = vio_->counters().static_initializations;
  c.vio_stationary_frame_sets = vio_->counters().stationary_frame_sets;
  c.vio_resets = vio_->counters().resets;
}

// The LIO's state at t for the VIO's (re-)initialization: only while the LIO tracks, and for
// t not before its newest state (the IMU propagates forward only).
std::optional<common::NavState> Odometry::lio_state_at(common::Timestamp t) const {
  if (!initialized_ || (health_ != Health::kOk && health_ != Health::kDegraded) || t < state_.stamp)
    return std::nullopt;
  return propagated_to(t);
}

// The newest state carried forward to t >= its stamp through the buffered IMU.
common::NavState Odometry::propagated_to(common::Timestamp t) const {
  std::vector<imu::ImuInterval> intervals;
  sync_.imu().intervals(state_.stamp, t, intervals);
  common::NavState s = imu::propagate(state_, intervals, Eigen::Vector3d(0.0, 0.0, -gravity_mps2_));
  s.stamp = t;
  return s;
}

// The LIO's initial guess from the VIO: the LIO's previous pose moved by the VIO's increment
// from the previous scan end to this one (LVI-SAM), when the VIO tracked over the whole span.
std::optional<Eigen::Isometry3d> Odometry::vio_guess(common::Timestamp scan_end) const {
  if (!vio_ || !vio_->tracking_since(state_.stamp)) return std::nullopt;
  const auto then = vio_->pose_at(state_.stamp, sync_.imu());
  const auto now = vio_->pose_at(scan_end, sync_.imu());
  if (!then || !now) return std::nullopt;
  return state_.T_world_imu() * then->inverse() * *now;
}

// The IMU pose at t: the newest estimate, propagated through the buffered IMU when t is later
// (images arrive in time order, so the IMU up to t is there). None before initialization.
std::optional<Eigen::Isometry3d> Odometry::pose_at(common::Timestamp t) const {
  if (!initialized_ || health_ == Health::kFailed) return std::nullopt;
  if (t <= state_.stamp) return state_.T_world_imu();
  return propagated_to(t).T_world_imu();
}

// A LiDAR outage (no scan for lidar_outage_s while the LIO had tracked): the VIO's pose at t,
// in the LIO's world aligned where the outage began (the LIO's last state and the VIO's pose
// at its stamp), continues the trajectory. None while scans come, or when the VIO did not
// track where the outage began.
std::optional<common::StampedPose> Odometry::bridge_outage(common::Timestamp t) {
  if (!initialized_ || health_ == Health::kFailed ||
      common::to_seconds(t - state_.stamp) <= params_.lio.health.lidar_outage_s)
    return std::nullopt;
  if (!in_outage_) {
    const auto then = vio_->pose_at(state_.stamp, sync_.imu());
    if (!then) return std::nullopt;
    T_lio_vio_ = state_.T_world_imu() * then->inverse();
    in_outage_ = true;
    ++record_.counters().lidar_outages;
  }
  ++record_.counters().outage_frame_sets;
  return common::StampedPose{t, T_lio_vio_ * vio_->estimator().newest().T_world_imu()};
}

// The first scan after an outage: the LIO goes on from the VIO's state at the scan's start
// (moved into the LIO's world), not from an IMU prediction over the whole outage. If the VIO
// lost track meanwhile, the LIO's own prediction and health decide.
void Odometry::hand_back_from_vio(common::Timestamp scan_start) {
  in_outage_ = false;
  const auto s = vio_ ? vio_->state_at(scan_start, sync_.imu()) : std::nullopt;
  if (!s) return;
  const Eigen::Quaterniond R(T_lio_vio_.linear());
  common::NavState moved = *s;
  moved.q_world_imu = (R * s->q_world_imu).normalized();
  moved.p_world_imu = T_lio_vio_ * s->p_world_imu;
  moved.v_world = R * s->v_world;
  state_ = moved;
  lio_.restart(state_);
  handing_back_ = true;
  ++record_.counters().lio_handbacks_from_vio;
}

Health Odometry::vio_only_health() const {
  if (!vio_) return Health::kInitializing;
  if (vio_->healthy()) return Health::kOk;
  return vio_->counters().resets > 0 ? Health::kReinitializing : Health::kInitializing;
}

std::vector<CameraRunStats> Odometry::camera_stats() const {
  return visual_ ? visual_->stats() : std::vector<CameraRunStats>{};
}

std::vector<ScanReport> Odometry::drain(bool force) {
  std::vector<ScanReport> done;
  while (auto scan = sync_.pop_ready(force)) {
    if (health_ == Health::kFailed) {
      ++record_.counters().scans_after_failure;
    } else if (initialized_ || try_initialize(scan->scan)) {
      if (in_outage_) hand_back_from_vio(scan->scan.stamp);
      done.push_back(process_scan(*scan));
      record_.add(done.back());
      if (visual_) visual_->add_scan(lio_.deskewed(), done.back().T_world_imu * T_imu_lidar_);
    } else {
      ++record_.counters().scans_skipped_initializing;
    }
  }
  return done;
}

bool Odometry::try_initialize(const common::LidarScan& scan) {
  if (start_from_vio(scan.stamp)) return true;
  const auto init = imu::static_initialize(sync_.imu(), params_.lio.init, gravity_mps2_);
  if (!init) return false;
  state_ = common::NavState{};
  state_.stamp = scan.stamp;  // world frame: the IMU at the first scan's start, zero yaw
  state_.q_world_imu = init->q_world_imu;
  state_.bias = init->bias;
  record_.counters().static_initialization = init->was_static;
  initialized_ = true;
  return true;
}

// A VIO that tracks already (started by its own SfM) knows what a static start cannot while
// moving: attitude, velocity and biases. The LIO's world keeps its convention: the IMU at the
// first scan, zero yaw.
bool Odometry::start_from_vio(common::Timestamp stamp) {
  if (!vio_ || !vio_->tracking_since(stamp)) return false;
  const auto s = vio_->state_at(stamp, sync_.imu());
  if (!s) return false;
  const Eigen::Quaterniond unyaw = common::unyaw(s->q_world_imu.toRotationMatrix());
  state_ = common::NavState{};
  state_.stamp = stamp;
  state_.q_world_imu = (unyaw * s->q_world_imu).normalized();
  state_.v_world = unyaw * s->v_world;
  state_.bias = s->bias;
  record_.counters().lio_started_from_vio = true;
  initialized_ = true;
  return true;
}

// The paper's LIO on one scan, then what its outcome means for the run.
ScanReport Odometry::process_scan(const TimedScan& scan) {
  const Stopwatch total;
  const ThreadCpuStopwatch total_cpu;
  InitialGuessProvider* provider = guess_provider_ ? guess_provider_ : vio_ ? &vio_guess_provider_ : nullptr;
  const LioScanResult r = lio_.process(scan.scan, scan.end, sync_.imu(), state_, provider);
  if (r.guess_from_provider && provider == &vio_guess_provider_) ++record_.counters().scans_vio_guess;
  // Keep 1 s for re-initialization, and the VIO's span from its newest keyframe.
  const double keep_s = 1.0 + (vio_ ? params_.vio.keyframe.max_interval_s : 0.0);
  sync_.drop_imu_before(scan.end - common::from_seconds(keep_s));
  ScanReport report = report_of(r);
  if (r.match) count_verdict(r.match->status);
  if (r.first_scan) {
    state_ = r.predicted;
    health_ = Health::kOk;
  } else if (std::exchange(handing_back_, false) && r.verdict.trusted) {
    // The first scan after an outage: its match corrects what the VIO drifted alone. The
    // smoother restarts at the matched pose with the VIO's velocity and biases (carried to the
    // scan end), rather than fusing the correction into a velocity.
    state_ = r.predicted;
    state_.q_world_imu = Eigen::Quaterniond(r.measured.linear()).normalized();
    state_.p_world_imu = r.measured.translation();
    lio_.restart(state_);
    health_ = Health::kOk;
  } else {
    apply(health_monitor_.assess(r.verdict.trusted, r.smoother->diverged, r.smoother->reason), r,
          report);
  }
  report.health = health_;
  report.T_world_imu = state_.T_world_imu();
  if (vio_ && !r.first_scan) {
    const bool well_constrained = health_ == Health::kOk && r.verdict.trusted && r.match &&
                                  r.match->status == registration::ScanMatchStatus::kOk;
    vio_->check_against_lio(r.stamp, report.T_world_imu, well_constrained, sync_.imu());
    copy_vio_counters();
  }
  report.total_ms = total.ms();
  report.total_cpu_ms = total_cpu.ms();
  if (r.keyframe) add_keyframe_to_map_sample(r.first_scan ? r.guess : r.match->T_world_imu);
  last_pose_ = common::StampedPose{report.stamp, report.T_world_imu};
  return report;
}

void Odometry::count_verdict(registration::ScanMatchStatus status) {
  OdometryCounters& c = record_.counters();
  switch (status) {
    case registration::ScanMatchStatus::kOk: ++c.scans_match_ok; return;
    case registration::ScanMatchStatus::kDegenerate: ++c.scans_match_degenerate; return;
    case registration::ScanMatchStatus::kFailed: ++c.scans_match_failed; return;
  }
}

void Odometry::apply(const HealthDecision& decision, const LioScanResult& r, ScanReport& report) {
  switch (decision.action) {
    case HealthAction::kAccept:
      state_ = r.smoother->state;
      health_ = decision.health;
      if (!r.verdict.trusted) ++record_.counters().scans_degraded;
      return;
    case HealthAction::kReinitialize:
      state_ = reinitialized_state(r.measured, r.stamp);
      lio_.restart(state_);
      health_ = Health::kReinitializing;
      ++record_.counters().reinitializations;
      report.event = "reinitialized: " + decision.reason;
      return;
    case HealthAction::kGiveUp:
      state_ = reinitialized_state(r.measured, r.stamp);
      health_ = Health::kFailed;
      failure_ = decision.reason;
      report.event = "failed: " + decision.reason;
      return;
  }
}

// The state a restart begins from: the scan's pose, the velocity of the last two poses (zero
// when implausible) and the last biases when within bounds; the map is kept.
common::NavState Odometry::reinitialized_state(const Eigen::Isometry3d& T_world_imu,
                                               common::Timestamp stamp) const {
  common::NavState s;
  s.stamp = stamp;
  s.q_world_imu = Eigen::Quaterniond(T_world_imu.linear()).normalized();
  s.p_world_imu = T_world_imu.translation();
  if (last_pose_) {
    const double dt = common::to_seconds(stamp - last_pose_->stamp);
    if (dt > 0.0) s.v_world = (s.p_world_imu - last_pose_->T_world_imu.translation()) / dt;
  }
  const backend::StateBounds& sp = params_.lio.smoother.bounds;
  if (!(s.v_world.norm() < sp.max_velocity_mps)) s.v_world.setZero();
  if (state_.bias.acc.norm() < sp.max_acc_bias && state_.bias.gyro.norm() < sp.max_gyro_bias)
    s.bias = state_.bias;
  return s;
}

void Odometry::add_keyframe_to_map_sample(const Eigen::Isometry3d& T_world_imu) {
  const Eigen::Isometry3f T = T_world_imu.cast<float>();
  common::PointVector world;
  const lidar::FeatureCloud& f = lio_.features();
  world.reserve(f.planar.size() + f.edges.size());
  for (const auto& p : f.planar) world.push_back(T * p);
  for (const auto& p : f.edges) world.push_back(T * p);
  record_.add_map_points(world);
}

std::shared_ptr<const OdometrySnapshot> Odometry::snapshot() const {
  auto s = std::make_shared<OdometrySnapshot>();
  s->version = record_.version();
  s->stamp = record_.newest_stamp();
  s->scans_processed = record_.counters().scans_processed;
  s->health = health();  // degraded during a LiDAR outage
  s->state = state_;
  if (params_.lio.snapshot.keep_trajectory) s->trajectory = record_.trajectory().poses();
  s->keyframes = record_.keyframes().poses();
  s->map_points = record_.map().points();  // these copies share all but the open chunk
  s->stage_timings = record_.stage_stats().summaries();
  if (visual_) s->cameras = visual_->health();
  if (vio_) s->vio = vio_->status();
  s->loops = lio_.loop_edges();
  return s;
}

MemoryFootprint Odometry::footprint() const {
  MemoryFootprint f;
  f.map_points = lio_.map_size();
  f.map_bytes = lio_.map_bytes();
  f.keyframes = lio_.keyframe_count();
  f.map_sample_points = record_.map().points().size();
  f.trajectory_sample_poses = record_.trajectory().size();
  return f;
}

}  // namespace emvlio::odometry
