#pragma once
// One camera's newest image with the visual frontend's features on it, as a job publishes it
// for the status page's camera panels (issue #20). The worker captures one per camera at most
// every snapshot_period_s of sensor time and of wall time (plus the last one of the run); the
// server keeps the newest per camera and draws it only when a client asks (camera_panel.hpp),
// so the estimator never waits on a drawing.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "estimator/common/time.hpp"
#include "render/feature_overlay.hpp"

namespace emvlio::server {

struct CameraFrame {
  std::string camera_id;
  common::Timestamp stamp = 0;
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> grey;  // width * height, top row first
  std::vector<render::DrawnFeature> features;
};

using CameraFramePtr = std::shared_ptr<const CameraFrame>;

// The worker protocol's kCamera payload: little-endian binary, both ends this build.
std::string encode_camera_frame(const CameraFrame& frame);
// Throws std::runtime_error on a payload that is not one (sizes over the caps, short, trailing
// bytes, a camera id that is not plain): a worker's bytes are never trusted.
CameraFrame decode_camera_frame(const std::string& payload);

}  // namespace emvlio::server
