#pragma once
// One camera's feature tracker (VINS-Mono's front end, in our words): pyramidal KLT from the
// previous frame with a forward-backward check, RANSAC on the fundamental matrix of the
// undistorted points, then Shi-Tomasi corners to refill, kept apart by a minimum-distance mask
// and spread by a grid. OpenCV does the image work; it stays inside feature_tracker.cpp.
#include <cstdint>
#include <memory>
#include <vector>

#include "estimator/common/measurements.hpp"
#include "estimator/common/rig.hpp"
#include "estimator/vision/camera_model.hpp"
#include "estimator/vision/feature.hpp"
#include "estimator/vision/feature_tracker_params.hpp"

namespace cv {
class Mat;
template <typename T> class Rect_;
using Rect = Rect_<int>;
}  // namespace cv

namespace emvlio::vision {

struct AffineRefineParams;  // affine_anchor.hpp

struct TrackResult {
  std::vector<Feature> features;  // tracked ones first (oldest first), then the new corners
  int tracked = 0;                // carried over from the previous frame
  int detected = 0;               // new corners of this frame
  int lost_klt = 0;               // KLT failed or left the image
  int lost_forward_backward = 0;
  int lost_ransac = 0;
  int affine_refused = 0;         // tracks whose affine re-alignment failed (KLT position kept)
  int lost_affine = 0;            // dropped: refused affine_max_refusals times in a row
};

class FeatureTracker {
 public:
  // Throws std::invalid_argument when the camera model does.
  FeatureTracker(const common::CameraParams& camera, std::uint32_t camera_index,
                 const FeatureTrackerParams& params);
  ~FeatureTracker();
  FeatureTracker(FeatureTracker&&) noexcept;
  FeatureTracker& operator=(FeatureTracker&&) noexcept;

  // Tracks into `image` (grey, the camera's resolution; throws std::invalid_argument
  // otherwise). Deterministic: the same images give the same features and ids.
  TrackResult track(const common::CameraImage& image);
  // Forgets every track (the camera went blind): the next image starts afresh, ids go on.
  void reset();

  const CameraModel& model() const { return model_; }
  std::uint32_t camera_index() const { return camera_index_; }

 private:
  struct Images;  // OpenCV state (pyramids), kept out of this header

  // KLT + forward-backward + RANSAC from previous_ into this frame: the survivors in `r`.
  void track_previous(common::Timestamp stamp, TrackResult& r);
  // Epipolar outliers among the tracks (true = keep); all kept when too few for RANSAC.
  std::vector<bool> epipolar_inliers(const std::vector<Feature>& before,
                                     const std::vector<Feature>& after) const;
  // Thins the tracks by the minimum-distance mask and refills with grid-equalized corners.
  void detect_new(TrackResult& r);
  void detect_in_cell(const cv::Rect& cell, int wanted, cv::Mat& mask, TrackResult& r);
  AffineRefineParams affine_params() const;
  bool refine(Feature& f, TrackResult& r);
  void update_anchors(const TrackResult& r);

  CameraModel model_;
  std::uint32_t camera_index_;
  FeatureTrackerParams params_;
  std::unique_ptr<Images> images_;
  std::vector<Feature> previous_;
  common::Timestamp previous_stamp_ = 0;
  std::uint64_t next_local_id_ = 0;
};

}  // namespace emvlio::vision
