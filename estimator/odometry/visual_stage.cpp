#include "estimator/odometry/visual_stage.hpp"

#include <utility>

namespace emvlio::odometry {

VisualStage::VisualStage(const vision::VisionParams& params, std::vector<common::CameraParams> cameras)
    : params_(params),
      frontend_(std::move(cameras), params),
      assembler_(frontend_.cameras(), params.frame_set_tolerance),
      window_(params.depth) {
  for (const auto& c : frontend_.cameras()) stats_.push_back({c.id});
}

std::vector<double> VisualStage::add_image(const common::CameraImage& image, const PoseAt& pose_at) {
  std::vector<double> times;
  for (const vision::FrameSet& set : assembler_.push(image))
    for (double ms : run(set, pose_at)) times.push_back(ms);
  return times;
}

std::vector<double> VisualStage::finish(const PoseAt& pose_at) {
  if (auto set = assembler_.finish()) return run(*set, pose_at);
  return {};
}

common::Timestamp VisualStage::imu_time(const vision::FrameSetResult& set) const {
  return set.stamp + common::from_seconds(frontend_.cameras().front().time_offset_s);
}

void VisualStage::add_scan(const common::LidarScan& deskewed, const Eigen::Isometry3d& T_world_lidar) {
  if (!params_.depth.enabled) return;
  const Eigen::Isometry3f T = T_world_lidar.cast<float>();
  std::vector<Eigen::Vector3f> world;
  world.reserve(deskewed.points.size());
  for (const auto& p : deskewed.points) world.push_back(T * Eigen::Vector3f(p.x, p.y, p.z));
  window_.add(world);
}

// The set's cameras sit at T_world_imu(stamp + the first camera's clock offset) (t_imu = t_cam
// + time_offset); without a pose yet (before initialization) there is no depth.
std::vector<double> VisualStage::run(const vision::FrameSet& set, const PoseAt& pose_at) {
  vision::DepthInput depth;
  const common::Timestamp t_imu =
      set.stamp + common::from_seconds(frontend_.cameras().front().time_offset_s);
  const std::optional<Eigen::Isometry3d> pose =
      params_.depth.enabled && !window_.empty() ? pose_at(t_imu) : std::nullopt;
  if (pose) {
    depth.window = &window_;
    depth.T_world_imu = *pose;
  }
  last_ = frontend_.process(set, depth);
  if (keep_completed_) completed_.push_back(last_);
  std::vector<double> times;
  for (std::size_t i = 0; i < last_.cameras.size(); ++i) {
    const vision::CameraObservations& obs = last_.cameras[i];
    CameraRunStats& s = stats_[i];
    s.ok_frames += obs.health.status == vision::CameraStatus::kOk;
    s.degraded_frames += obs.health.status == vision::CameraStatus::kDegraded;
    s.blind_frames += obs.health.status == vision::CameraStatus::kBlind;
    if (!obs.has_image) continue;
    ++s.images;
    s.features += static_cast<std::int64_t>(obs.features.size());
    s.with_depth += obs.with_depth;
    times.push_back(obs.track_ms);
  }
  return times;
}

// The snapshot's lights: ok and degraded as they are, a blind camera as failed; with the
// frontend's own status and reason beside them (the status page's tooltip, SSE, job records).
std::vector<CameraHealth> VisualStage::health() const {
  std::vector<CameraHealth> out;
  for (std::size_t i = 0; i < frontend_.cameras().size(); ++i) {
    CameraHealth h;
    h.camera_id = frontend_.cameras()[i].id;
    if (i < last_.cameras.size()) {
      const auto& obs = last_.cameras[i];
      h.health = obs.health.status == vision::CameraStatus::kOk         ? Health::kOk
                 : obs.health.status == vision::CameraStatus::kDegraded ? Health::kDegraded
                                                                        : Health::kFailed;
      h.tracked_features = static_cast<int>(obs.features.size());
      h.status = std::string(vision::status_name(obs.health.status));
      if (obs.health.reason != vision::HealthReason::kNone) h.reason = std::string(vision::reason_name(obs.health.reason));
    }
    out.push_back(h);
  }
  return out;
}

}  // namespace emvlio::odometry
