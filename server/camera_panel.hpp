#pragma once
// The camera endpoint's images (issue #20): a CameraFrame drawn with its features
// (render::draw_features: ring colour by track length, filled centre where a LiDAR depth was
// associated), scaled to the asked width and encoded as JPEG, on the HTTP thread that asked:
// the estimator (another process) never waits on it. Like the snapshots, a running job's
// panel is redrawn at most every max_age_s per camera and width; one lock serializes the
// drawing, which bounds its CPU to one core whatever the number of clients.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>

#include "server/camera_frame.hpp"

namespace emvlio::server {

struct CameraPanel {
  std::shared_ptr<const std::string> jpeg;
  std::uint64_t version = 0;  // of the frame drawn
};

// The frame drawn, width x (width * its aspect) pixels, as JPEG bytes.
std::string draw_camera_panel(const CameraFrame& frame, int width);

class CameraPanels {
 public:
  explicit CameraPanels(std::size_t capacity = 64) : capacity_(capacity) {}
  // `version` is the frame's; a cached panel of the same job, camera and width is returned
  // when it shows that version or is younger than max_age_s.
  CameraPanel get(const std::string& job_id, const CameraFrame& frame, std::uint64_t version, int width,
                  double max_age_s);

 private:
  using Key = std::tuple<std::string, std::string, int>;
  struct Cached {
    CameraPanel panel;
    std::chrono::steady_clock::time_point drawn;
  };
  std::size_t capacity_;
  std::mutex mutex_;
  std::map<Key, Cached> cache_;
};

}  // namespace emvlio::server
