#include "estimator/vision/multi_camera_frontend.hpp"

#include <chrono>
#include <cmath>
#include <functional>
#include <set>
#include <stdexcept>

namespace emvlio::vision {

namespace {

std::vector<common::CameraParams> checked(std::vector<common::CameraParams> cameras) {
  if (cameras.empty()) throw std::invalid_argument("MultiCameraFrontend: no cameras");
  if (cameras.size() > 0xFFFF) throw std::invalid_argument("MultiCameraFrontend: too many cameras");
  std::set<std::string> ids;
  for (const auto& c : cameras)
    if (!ids.insert(c.id).second)
      throw std::invalid_argument("MultiCameraFrontend: camera id '" + c.id + "' repeats");
  return cameras;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

MultiCameraFrontend::MultiCameraFrontend(std::vector<common::CameraParams> cameras,
                                         const VisionParams& params)
    : cameras_(checked(std::move(cameras))),
      params_(params),
      last_pixels_(cameras_.size()),
      pool_(params.workers) {
  for (std::size_t i = 0; i < cameras_.size(); ++i)
    trackers_.emplace_back(cameras_[i], static_cast<std::uint32_t>(i), params_.tracker);
}

// One camera: the image verdict first (a blind image is not tracked, and its tracks are
// dropped: what KLT finds in a washed-out or repeated image is not motion), then tracking and
// the track-count verdict.
CameraObservations MultiCameraFrontend::process_camera(std::size_t i,
                                                       const std::optional<common::CameraImage>& image) {
  CameraObservations obs;
  obs.camera_id = cameras_[i].id;
  obs.camera_index = static_cast<std::uint32_t>(i);
  if (!image) {
    obs.health = {CameraStatus::kBlind, HealthReason::kNoImage};
    return obs;
  }
  const auto t0 = std::chrono::steady_clock::now();
  obs.has_image = true;
  obs.stamp = image->stamp;
  const CameraVerdict seen = judge_image(image_stats(*image, last_pixels_[i], params_.health), params_.health);
  last_pixels_[i] = image->pixels;
  if (seen.status == CameraStatus::kBlind) {
    trackers_[i].reset();
    obs.health = seen;
  } else {
    TrackResult r = trackers_[i].track(*image);
    obs.tracked = r.tracked;
    obs.features = std::move(r.features);
    obs.health = judge_tracks(seen, static_cast<int>(obs.features.size()), params_.health);
  }
  obs.track_ms = ms_since(t0);
  return obs;
}

FrameSetResult MultiCameraFrontend::process(const FrameSet& set, const DepthInput& depth) {
  if (set.images.size() != cameras_.size())
    throw std::invalid_argument("MultiCameraFrontend: a frame set needs one slot per camera");
  FrameSetResult out;
  out.stamp = set.stamp;
  out.cameras.resize(cameras_.size());
  std::vector<std::function<void()>> jobs;
  for (std::size_t i = 0; i < cameras_.size(); ++i)
    jobs.emplace_back([this, i, &set, &out, &depth] {
      CameraObservations& obs = out.cameras[i];
      obs = process_camera(i, set.images[i]);
      if (depth.window && !obs.features.empty()) {
        const Eigen::Isometry3d T_world_cam = depth.T_world_imu * cameras_[i].T_imu_cam;
        obs.with_depth = static_cast<int>(associate_depth(*depth.window, trackers_[i].model(),
                                                          T_world_cam, params_.depth, obs.features));
      }
    });
  pool_.run(jobs);  // each job touches only camera i's tracker and slot
  return out;
}

FrameSetAssembler::FrameSetAssembler(const std::vector<common::CameraParams>& cameras,
                                     double tolerance_fraction) {
  double max_rate = 1.0;
  for (const auto& c : cameras) {
    ids_.push_back(c.id);
    max_rate = std::max(max_rate, c.rate_hz);
  }
  tolerance_ns_ = static_cast<common::Timestamp>(std::llround(tolerance_fraction * 1e9 / max_rate));
}

std::vector<FrameSet> FrameSetAssembler::push(const common::CameraImage& image) {
  std::vector<FrameSet> out;
  std::size_t slot = ids_.size();
  for (std::size_t i = 0; i < ids_.size(); ++i)
    if (ids_[i] == image.camera_id) slot = i;
  if (slot == ids_.size()) {
    ++ignored_;
    return out;
  }
  // A set closes on an image beyond the tolerance, or on a second image of the same camera.
  if (open_ && (std::llabs(image.stamp - open_->stamp) > tolerance_ns_ || open_->images[slot])) {
    out.push_back(std::move(*open_));
    open_.reset();
  }
  if (!open_) {
    open_ = FrameSet{image.stamp, std::vector<std::optional<common::CameraImage>>(ids_.size())};
    filled_ = 0;
  }
  open_->images[slot] = image;
  if (++filled_ == static_cast<int>(ids_.size())) {
    out.push_back(std::move(*open_));
    open_.reset();
  }
  return out;
}

std::optional<FrameSet> FrameSetAssembler::finish() {
  std::optional<FrameSet> out = std::move(open_);
  open_.reset();
  return out;
}

}  // namespace emvlio::vision
