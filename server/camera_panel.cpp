#include "server/camera_panel.hpp"

#include <algorithm>
#include <cmath>

#include "render/image_resize.hpp"
#include "render/jpeg.hpp"

namespace emvlio::server {

std::string draw_camera_panel(const CameraFrame& frame, int width) {
  // Rings drawn at the frame's resolution, sized so they stay ~4 px wide after the downscale.
  render::FeatureOverlayParams overlay;
  overlay.radius_px = std::clamp(static_cast<int>(std::lround(4.0 * frame.width / width)), 3, 12);
  const render::Image drawn = render::draw_features(frame.grey, frame.width, frame.height, frame.features, overlay);
  const int height = std::max(1, static_cast<int>(std::lround(static_cast<double>(width) * frame.height / frame.width)));
  const auto jpeg = render::encode_jpeg(render::resize_image(drawn, width, height), 85);
  return std::string(jpeg.begin(), jpeg.end());
}

CameraPanel CameraPanels::get(const std::string& job_id, const CameraFrame& frame, std::uint64_t version,
                              int width, double max_age_s) {
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  const Key key{job_id, frame.camera_id, width};
  if (const auto it = cache_.find(key); it != cache_.end()) {
    const double age = std::chrono::duration<double>(now - it->second.drawn).count();
    if (it->second.panel.version == version || age < max_age_s) return it->second.panel;
  }
  CameraPanel panel{std::make_shared<const std::string>(draw_camera_panel(frame, width)), version};
  if (cache_.size() >= capacity_ && !cache_.count(key)) {
    const auto oldest = std::min_element(cache_.begin(), cache_.end(), [](const auto& a, const auto& b) {
      return a.second.drawn < b.second.drawn;
    });
    cache_.erase(oldest);
  }
  cache_[key] = {panel, now};
  return panel;
}

}  // namespace emvlio::server
