#pragma once
// The worker's side of the camera panels (issue #20): keeps each camera's last few images and,
// when the visual frontend completes a frame set, pairs its observations with their image and
// publishes one CameraFrame per camera at most every period_s of sensor time and of wall time;
// at the end of the run, the final frame set's images whatever the period (so a finished job
// shows its last frames, the same ones on every run).
#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <string>

#include "estimator/common/measurements.hpp"
#include "estimator/vision/multi_camera_frontend.hpp"
#include "server/camera_frame.hpp"

namespace emvlio::server {

class CameraCapture {
 public:
  CameraCapture(double period_s, std::function<void(CameraFramePtr)> publish)
      : period_s_(period_s), publish_(std::move(publish)) {}

  // Every camera image fed to the estimator (a copy is kept: the frontend answers a few later).
  void on_image(const common::CameraImage& image);
  // After each measurement: the frontend's newest frame set (null without cameras).
  void on_frame_set(const vision::FrameSetResult* set) { capture(set, false); }
  // After the run: the final frame set's images, due or not.
  void flush(const vision::FrameSetResult* set) { capture(set, true); }

 private:
  using Clock = std::chrono::steady_clock;
  struct PerCamera {
    std::deque<common::CameraImage> recent;  // newest last
    common::Timestamp published_stamp = -1;
    Clock::time_point published_wall{};
  };
  void capture(const vision::FrameSetResult* set, bool final_set);
  bool due(const PerCamera& cam, common::Timestamp stamp) const;
  CameraFramePtr frame_of(const vision::CameraObservations& obs, const PerCamera& cam) const;

  double period_s_;
  std::function<void(CameraFramePtr)> publish_;
  std::map<std::string, PerCamera> cameras_;
  common::Timestamp last_set_ = -1;
};

}  // namespace emvlio::server
