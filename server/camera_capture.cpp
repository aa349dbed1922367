#include "server/camera_capture.hpp"

#include <algorithm>

namespace emvlio::server {

namespace {

constexpr std::size_t kRecentImages = 8;  // the frontend's lag is a few images

}  // namespace

void CameraCapture::on_image(const common::CameraImage& image) {
  if (!publish_) return;
  auto& recent = cameras_[image.camera_id].recent;
  if (recent.size() < kRecentImages) {
    recent.push_back(image);
    return;
  }
  // Reuse the oldest image's storage: no allocation per image at the cameras' rates.
  common::CameraImage oldest = std::move(recent.front());
  recent.pop_front();
  oldest.camera_id = image.camera_id;
  oldest.stamp = image.stamp;
  oldest.width = image.width;
  oldest.height = image.height;
  oldest.pixels.assign(image.pixels.begin(), image.pixels.end());
  recent.push_back(std::move(oldest));
}

bool CameraCapture::due(const PerCamera& cam, common::Timestamp stamp) const {
  if (cam.published_stamp < 0) return true;
  return common::to_seconds(stamp - cam.published_stamp) >= period_s_ &&
         std::chrono::duration<double>(Clock::now() - cam.published_wall).count() >= period_s_;
}

CameraFramePtr CameraCapture::frame_of(const vision::CameraObservations& obs, const PerCamera& cam) const {
  const auto it = std::find_if(cam.recent.begin(), cam.recent.end(),
                               [&](const common::CameraImage& i) { return i.stamp == obs.stamp; });
  if (it == cam.recent.end() || it->pixels.size() != static_cast<std::size_t>(it->width) * it->height)
    return nullptr;
  // The tail: the feature's motion over the interval to the camera's previous image.
  const double interval_s = it == cam.recent.begin() ? 0.0 : common::to_seconds(it->stamp - std::prev(it)->stamp);
  auto frame = std::make_shared<CameraFrame>();
  frame->camera_id = obs.camera_id;
  frame->stamp = obs.stamp;
  frame->width = it->width;
  frame->height = it->height;
  frame->grey = it->pixels;
  for (const auto& f : obs.features)
    frame->features.push_back({f.pixel.x(), f.pixel.y(), f.velocity_px_s.x() * interval_s,
                               f.velocity_px_s.y() * interval_s, f.track_length, f.depth_m > 0.0});
  return frame;
}

void CameraCapture::capture(const vision::FrameSetResult* set, bool final_set) {
  if (!publish_ || !set || set->cameras.empty()) return;
  if (set->stamp == last_set_ && !final_set) return;
  last_set_ = set->stamp;
  for (const auto& obs : set->cameras) {
    if (!obs.has_image) continue;
    PerCamera& cam = cameras_[obs.camera_id];
    if (obs.stamp == cam.published_stamp || (!final_set && !due(cam, obs.stamp))) continue;
    if (CameraFramePtr frame = frame_of(obs, cam)) {
      cam.published_stamp = obs.stamp;
      cam.published_wall = Clock::now();
      publish_(std::move(frame));
    }
  }
}

}  // namespace emvlio::server
