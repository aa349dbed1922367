#include "estimator/odometry/odometry.hpp"

#include <sstream>
#include <utility>

#include "estimator/common/lie.hpp"
#include "estimator/imu/static_initializer.hpp"

namespace emvlio::odometry {

Odometry::Odometry(const EstimatorParams& params, const common::RigParams& rig,
                   std::vector<common::CameraParams> cameras)
    : params_(params),
      rig_(rig),
      cameras_(std::move(cameras)),
      gravity_(0.0, 0.0, -rig.imu.gravity_mps2),
      frontend_(rig.lidar, params.lidar),
      matcher_(params.lio.scan_match, params.lio.nns_skip),
      map_(params.lio.map_structure, params.map, params.lio.keyframes),
      smoother_(params.lio.smoother, rig.imu),
      preintegration_(rig.imu, common::ImuBias{}) {}

Odometry::~Odometry() = default;

int Odometry::process(const common::ImuSample& imu) {
  ++counters_.imu_samples;
  if (!imu_.push(imu)) ++counters_.imu_out_of_order;
  return drain(false);
}

int Odometry::process(const common::LidarScan& scan) {
  ++counters_.scans_received;
  pending_.push_back(scan);
  return drain(false);
}

int Odometry::process(const common::CameraImage& /*image*/) {
  ++counters_.camera_images;  // the VIO issue consumes images; the LIO does not
  return 0;
}

int Odometry::finish() { return drain(true); }

// A scan is processed once the IMU reaches its end, so deskew and prediction never
// extrapolate (unless forced at the end of input).
int Odometry::drain(bool force) {
  int done = 0;
  while (!pending_.empty()) {
    const common::LidarScan& scan = pending_.front();
    const common::Timestamp end = lidar::Deskewer::scan_end(scan);
    if (!force && (imu_.empty() || imu_.newest() < end)) break;
    if (initialized_ || try_initialize(scan)) {
      process_scan(scan);
      ++done;
    } else {
      ++counters_.scans_skipped_initializing;
    }
    pending_.pop_front();
  }
  return done;
}

bool Odometry::try_initialize(const common::LidarScan& scan) {
  const auto init = imu::static_initialize(imu_, params_.lio.init, rig_.imu.gravity_mps2);
  if (!init) return false;
  state_ = common::NavState{};
  state_.stamp = scan.stamp;  // world frame: the IMU at the first scan's start, zero yaw
  state_.q_world_imu = init->q_world_imu;
  state_.bias = init->bias;
  counters_.static_initialization = init->was_static;
  initialized_ = true;
  return true;
}

// The paper's LIO, one line per stage.
void Odometry::process_scan(const common::LidarScan& scan) {
  ScanReport report;
  const Stopwatch total;
  const ThreadCpuStopwatch total_cpu;
  const common::Timestamp end = lidar::Deskewer::scan_end(scan);
  report.stamp = end;

  Stopwatch t;
  const ThreadCpuStopwatch prehandle_cpu;
  predict(scan.stamp, end);  // IMU propagation at IMU rate + preintegration
  const lidar::FrontendResult fe = frontend_.process(  // deskew, range image, noise, features
      scan, [this](common::Timestamp s) { return poses_.at(s); }, features_);
  report.prehandle_ms = t.ms() - fe.timings.features_ms;
  report.prehandle_cpu_ms = prehandle_cpu.ms() - fe.timings.features_cpu_ms;
  report.noise_removal_ms = fe.timings.noise_removal_ms;
  report.features_ms = fe.timings.features_ms;
  report.points_input = fe.input_points;
  report.points_projected = fe.projected_points;
  report.points_after_noise_removal = fe.noise.kept;
  report.edge_points = features_.edges.size();
  report.planar_points = features_.planar.size();

  const Eigen::Isometry3d guess = initial_guess(end);  // IMU prediction, or the VIO's
  if (map_empty_) {  // the first scan makes the map
    map_.prepare(guess);
    map_.add_if_keyframe(end, guess, features_.edges, features_.planar);
    map_empty_ = false;
    smoother_.initialize(predicted_);
    state_ = predicted_;
    report.keyframe = true;
    health_ = Health::kOk;
  } else {
    const ThreadCpuStopwatch mapping_cpu;
    report.keyframe_extraction_ms = map_.prepare(guess);  // kd_tree: maps from nearby keyframes
    const ThreadCpuStopwatch match_cpu;
    const registration::ScanMatchResult match = matcher_.match(  // scan-to-map, NNS condition
        features_.edges, features_.planar, &map_.edge_map(), &map_.planar_map(), guess);
    report.optimization_cpu_ms = match_cpu.ms();
    report.optimization_ms = match.optimization_ms;
    report.nns_ms = match.nns_ms;
    report.iterations = match.iterations;
    report.nns_calls = match.nns_calls;
    report.knn_queries = match.knn_queries;
    report.correspondences = match.edge_correspondences + match.planar_correspondences;
    report.converged = match.converged;
    report.degenerate = match.degenerate;
    const bool trusted = accept_match(match, guess, report);
    t = Stopwatch();
    fuse(trusted ? match.T_world_body : guess, trusted, report);  // IMU smoother
    report.smoother_ms = t.ms();
    t = Stopwatch();
    if (trusted)  // map update (keyframe selection inside)
      report.keyframe =
          map_.add_if_keyframe(end, match.T_world_body, features_.edges, features_.planar);
    report.map_update_ms = t.ms();
    const double worker_ms = map_worker_cpu_ms();
    report.mapping_cpu_ms = mapping_cpu.ms() + (worker_ms - map_worker_cpu_ms_seen_);
    map_worker_cpu_ms_seen_ = worker_ms;
  }
  report.total_ms = total.ms();
  report.total_cpu_ms = total_cpu.ms();
  record(std::move(report));
}

// Propagates the newest state through the IMU to the scan end (the pose table deskew reads)
// and preintegrates the same intervals for the smoother.
void Odometry::predict(common::Timestamp scan_start, common::Timestamp scan_end) {
  const common::Timestamp from = std::min(state_.stamp, scan_start);
  imu_.intervals(state_.stamp, scan_end, intervals_);
  poses_.clear();
  if (from < state_.stamp) poses_.add(from, state_.T_world_imu());  // overlap: hold the pose
  predicted_ = imu::propagate(state_, intervals_, gravity_, &poses_);
  predicted_.stamp = scan_end;
  preintegration_.reset(state_.bias);
  for (const auto& iv : intervals_) preintegration_.integrate(iv.acc, iv.gyro, iv.dt);
  imu_.drop_before(scan_end - common::kNanosPerSecond);  // keep 1 s for re-initialization
}

Eigen::Isometry3d Odometry::initial_guess(common::Timestamp scan_end) const {
  if (guess_provider_)
    if (auto g = guess_provider_->initial_guess(scan_end)) return *g;
  return predicted_.T_world_imu();
}

// Too few correspondences, or a correction far beyond what the IMU allows, is not trusted.
bool Odometry::accept_match(const registration::ScanMatchResult& match,
                            const Eigen::Isometry3d& guess, ScanReport& report) const {
  report.match_ok = match.ok;
  if (!match.ok) {
    report.event = "too few correspondences (" + std::to_string(report.correspondences) + ")";
    return false;
  }
  const Eigen::Isometry3d d = guess.inverse() * match.T_world_body;
  const auto& h = params_.lio.health;
  if (d.translation().norm() > h.max_correction_m ||
      common::rotation_angle(d.linear()) > h.max_correction_rad) {
    std::ostringstream why;
    why << "scan match moved the prediction by " << d.translation().norm() << " m";
    report.event = why.str();
    return false;
  }
  return true;
}

void Odometry::fuse(const Eigen::Isometry3d& T_world_imu, bool trusted, ScanReport& report) {
  backend::PoseMeasurement m;
  m.stamp = report.stamp;
  m.T_world_imu = T_world_imu;
  m.degenerate = !trusted || report.degenerate;
  const backend::SmootherResult r = smoother_.add(preintegration_, m);
  report.smoother_iterations = r.iterations;
  consecutive_bad_ = trusted ? 0 : consecutive_bad_ + 1;
  if (r.diverged) {
    reinitialize(T_world_imu, "smoother diverged: " + r.reason, report);
  } else if (consecutive_bad_ >= params_.lio.health.max_consecutive_bad_scans) {
    reinitialize(T_world_imu, std::to_string(consecutive_bad_) + " bad scans in a row", report);
  } else {
    state_ = r.state;
    health_ = trusted ? Health::kOk : Health::kDegraded;
    if (!trusted) ++counters_.scans_degraded;
  }
}

// Restart the smoother at the current pose, at rest-free velocity from the last two poses and
// the last biases within bounds; the map is kept.
void Odometry::reinitialize(const Eigen::Isometry3d& T_world_imu, const std::string& why,
                            ScanReport& report) {
  common::NavState s;
  s.stamp = report.stamp;
  s.q_world_imu = Eigen::Quaterniond(T_world_imu.linear()).normalized();
  s.p_world_imu = T_world_imu.translation();
  if (!trajectory_.empty()) {
    const auto& last = trajectory_.back();
    const double dt = common::to_seconds(report.stamp - last.stamp);
    if (dt > 0.0) s.v_world = (s.p_world_imu - last.T_world_body.translation()) / dt;
  }
  const auto& sp = params_.lio.smoother;
  if (!(s.v_world.norm() < sp.max_velocity_mps)) s.v_world.setZero();
  if (state_.bias.acc.norm() < sp.max_acc_bias && state_.bias.gyro.norm() < sp.max_gyro_bias)
    s.bias = state_.bias;
  smoother_.initialize(s);
  state_ = s;
  consecutive_bad_ = 0;
  health_ = Health::kReinitializing;
  ++counters_.reinitializations;
  report.event = "reinitialized: " + why;
}

// CPU time of the maps' own threads so far (the ikd-Tree's rebuilds that were swapped in).
double Odometry::map_worker_cpu_ms() const {
  const std::int64_t ns = map_.planar_map().background_cpu_ns() + map_.edge_map().background_cpu_ns();
  return 1e-6 * static_cast<double>(ns);
}

namespace {
// The stages of stats.json and the snapshot, and the ScanReport field each one samples.
constexpr std::pair<const char*, double ScanReport::*> kStageFields[] = {
    {"prehandle", &ScanReport::prehandle_ms},
    {"noise_removal", &ScanReport::noise_removal_ms},
    {"features", &ScanReport::features_ms},
    {"nns", &ScanReport::nns_ms},
    {"optimization", &ScanReport::optimization_ms},
    {"smoother", &ScanReport::smoother_ms},
    {"keyframe_extraction", &ScanReport::keyframe_extraction_ms},
    {"map_update", &ScanReport::map_update_ms},
    {"total", &ScanReport::total_ms},
    {"optimization_cpu", &ScanReport::optimization_cpu_ms},
    {"total_cpu", &ScanReport::total_cpu_ms},
    {"prehandle_cpu", &ScanReport::prehandle_cpu_ms},
    {"mapping_cpu", &ScanReport::mapping_cpu_ms},
};
}  // namespace

void Odometry::record(ScanReport report) {
  report.health = health_;
  trajectory_.push_back({report.stamp, state_.T_world_imu()});
  for (const auto& [stage, field] : kStageFields) stage_stats_.add(stage, report.*field);
  reports_.push_back(std::move(report));
  ++counters_.scans_processed;
  ++version_;
}

map::PointVector Odometry::map_points() const {
  map::PointVector out;
  if (map_.structure() == map::MapStructure::kIkdTree) {
    out = map_.planar_map().points();
    const map::PointVector edges = map_.edge_map().points();
    out.insert(out.end(), edges.begin(), edges.end());
    return out;
  }
  // kd_tree: every stored keyframe in the world frame (the per-scan map is only a local part).
  for (const auto& kf : map_.keyframes()) {
    const Eigen::Matrix3f R = kf.T_world_body.linear().cast<float>();
    const Eigen::Vector3f t = kf.T_world_body.translation().cast<float>();
    for (const auto& p : kf.planar) out.push_back(R * p + t);
    for (const auto& p : kf.edges) out.push_back(R * p + t);
  }
  return out;
}

std::shared_ptr<const OdometrySnapshot> Odometry::snapshot() const {
  auto s = std::make_shared<OdometrySnapshot>();
  s->version = version_;
  s->stamp = reports_.empty() ? 0 : reports_.back().stamp;
  s->scans_processed = counters_.scans_processed;
  s->health = health_;
  s->state = state_;
  if (params_.lio.snapshot.keep_trajectory) s->trajectory = trajectory_;
  for (const auto& kf : map_.keyframes()) s->keyframes.push_back({kf.stamp, kf.T_world_body});
  const map::PointVector pts = map_points();
  const std::size_t max_pts = static_cast<std::size_t>(params_.lio.snapshot.max_map_points);
  const std::size_t stride = max_pts == 0 ? 0 : (pts.size() + max_pts - 1) / std::max<std::size_t>(max_pts, 1);
  if (stride > 0)
    for (std::size_t i = 0; i < pts.size(); i += stride) s->map_points.push_back(pts[i]);
  s->stage_timings = stage_stats_.summaries();
  for (const auto& c : cameras_) s->cameras.push_back({c.id, Health::kInitializing, 0});
  return s;
}

}  // namespace emvlio::odometry
